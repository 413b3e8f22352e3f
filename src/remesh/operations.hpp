// Node addition and subtraction (eq. 12-13, A.1.2, Fig. 10-11), each
// followed by local relaxation of its region S_loc (A.1.1).
//
// Criterion (12), |n - n0| <~ dN, is made precise by two thresholds
// (docs/remesher.md for their choice and measurements): three nodes are
// added in a region when n0 - n > add_threshold, one is subtracted when
// n - n0 > sub_threshold, with n, n0 from eq. (A.6)-(A.7).
#pragma once

#include <vector>

#include "core/surface_mesh.hpp"
#include "remesh/frozen_surface.hpp"
#include "remesh/node_state.hpp"
#include "remesh/reconnect.hpp"
#include "remesh/relax.hpp"
#include "remesh/targets.hpp"

namespace asmesh {

struct TopologyOptions {
  double add_threshold = 1.5;  ///< add 3 nodes when n0 - n exceeds it (dN = 3)
  double sub_threshold = 1.0;  ///< subtract 1 node when n - n0 exceeds it (dN = 1)
  /// Pre-filters (cheap, local): triangles with area / A0 above add_prefilter
  /// and nodes with area / (sum of adjacent A0 / 3) below sub_prefilter are
  /// the candidates whose regions are counted.
  double add_prefilter = 1.05;
  double sub_prefilter = 0.95;
  RelaxOptions local{0.25, 0.05, 10};  ///< local relaxation after each operation
  index_t max_vertices = 20000000;    ///< never add beyond this
  /// Reconnection (A.1) of the region after each addition, before its local
  /// relaxation; its min_valence also bounds the ring nodes of a subtraction.
  ReconnectOptions reconnect;
};

/// Reused buffers (no allocation per operation once warm).
struct OperationScratch {
  Marks marks;
  std::vector<index_t> seeds, region, refresh, ring;
  std::vector<std::pair<double, index_t>> candidates;
  LocalRelaxScratch relax;
  long relax_iterations = 0;  ///< local relaxation steps taken (accumulates)
  long blocked_subtractions = 0;  ///< region asked for one, but no fill qualified (accumulates)
  long blocked_additions = 0;     ///< region asked for one, but split_face_4 refused
};

/// Three-node additions (Fig. 10) over all candidate triangles, most
/// under-resolved first. Returns the number of nodes added.
long add_nodes(SurfaceMesh& mesh, const FrozenSurface& frozen, NodeState& state, Targets& targets,
               const TopologyOptions& options, OperationScratch& scratch);

/// One-node subtractions (Fig. 11) of candidate nodes with Nc = 5, 6, 7, most
/// over-resolved first. Returns the number of nodes removed.
long subtract_nodes(SurfaceMesh& mesh, const FrozenSurface& frozen, NodeState& state,
                    Targets& targets, const TopologyOptions& options, OperationScratch& scratch);

/// The triangulation of the hole left by removing v (its one ring `ring`,
/// counter-clockwise) that maximises the minimum angle in v's tangent plane,
/// subject to every ring node keeping Nc >= min_valence and no edge being
/// duplicated. Returns false if no triangulation qualifies.
bool best_fill(const SurfaceMesh& mesh, index_t v, const Vec3& normal,
               const std::vector<index_t>& ring, std::vector<std::array<index_t, 3>>& fill,
               int min_valence = 5);

/// Output clean-up after raise_valence(): removes the nodes of `low`
/// (Nc < 5) whose hole has a fill keeping every ring node at Nc >= 5, then
/// relaxes and reconnects the region. Returns the nodes removed.
long subtract_low_valence(SurfaceMesh& mesh, const FrozenSurface& frozen, NodeState& state,
                          Targets& targets, const TopologyOptions& options,
                          OperationScratch& scratch, const std::vector<index_t>& low);

}  // namespace asmesh
