// What each current node of the mesh being restructured knows about the
// frozen surface (frozen_surface.hpp): its hint for the next query, and the
// values sampled there. Indexed by vertex slot of the working mesh; grown as
// nodes are added.
#pragma once

#include <cstdint>
#include <vector>

#include "core/surface_mesh.hpp"
#include "remesh/frozen_surface.hpp"

namespace asmesh {

/// Loops over fewer nodes than this run on one thread: below it the cost of
/// an OpenMP region (and of waiting for a descheduled thread on a busy
/// machine) exceeds the work.
constexpr index_t kParallelMin = 4096;

struct NodeState {
  std::vector<index_t> hint;  ///< frozen vertex near the node
  std::vector<index_t> face;  ///< frozen face of its last location (kInvalid: none)
  std::vector<double> rho0;   ///< optimal density at the node, eq. (14)
  std::vector<double> kappa;  ///< max |principal curvature| at the node
  std::vector<Vec3> normal;   ///< smooth-surface normal at the node (for P, eq. 9)
  /// Kept where it is (remesh/features.hpp: an unresolved node of a
  /// non-smooth input, with ASM_PARAM_FEATURES): never moved or removed,
  /// and no edge between two kept nodes is flipped.
  std::vector<std::uint8_t> pinned;

  void resize(index_t n) {
    const std::size_t m = static_cast<std::size_t>(n);
    hint.resize(m, 0);
    face.resize(m, kInvalid);
    rho0.resize(m, 0.0);
    kappa.resize(m, 0.0);
    normal.resize(m, Vec3::UnitZ());
    pinned.resize(m, 0);
  }
  bool is_pinned(index_t v) const { return pinned[static_cast<std::size_t>(v)] != 0; }
  /// The frozen surface's point near x, searched from node v's hints.
  SurfacePoint project(const FrozenSurface& frozen, index_t v, const Vec3& x) const {
    return frozen.project(x, hint[v], face[v]);
  }
  /// Stores a query result for node v (and moves nothing).
  void sample(index_t v, const SurfacePoint& s) {
    hint[v] = s.loc.vertex;
    face[v] = s.loc.face;
    rho0[v] = s.rho0;
    kappa[v] = s.kappa;
    normal[v] = s.normal;
  }
};

/// Projects every live node of `mesh` onto the frozen surface (moving it
/// there) and samples it; OpenMP parallel over nodes.
void project_all(SurfaceMesh& mesh, const FrozenSurface& frozen, NodeState& state);

}  // namespace asmesh
