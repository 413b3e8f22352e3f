// Node addition and subtraction (eq. 12-13, A.1.2, Fig. 10-11).
//
// Batched (docs/remesher.md, "O(N): work lists"): within one pass the
// operations are decided one after the other on live counts (targets are
// refreshed after each), but none is followed by its own local relaxation;
// instead every operation locks its footprint (the nodes whose stars it
// changes) for the rest of the pass, so the operations of a pass act on
// independent neighbourhoods, and the pass's next relaxation (relax_active)
// relaxes all changed regions together. Candidates are only those whose
// region can have changed since they were last counted (activity.scan);
// one skipped for a lock is counted again in the next pass.
//
// Criterion (12), |n - n0| <~ dN, is made precise by two thresholds
// (docs/remesher.md for their choice and measurements): three nodes are
// added in a region when n0 - n > add_threshold, one is subtracted when
// n - n0 > sub_threshold, with n, n0 from eq. (A.6)-(A.7).
#pragma once

#include <cstdint>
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
  index_t max_vertices = 20000000;     ///< never add beyond this
  /// Reconnection (A.1) of the region after each addition, before its local
  /// relaxation; its min_valence also bounds the ring nodes of a subtraction.
  ReconnectOptions reconnect;
};

/// Reused buffers (no allocation per operation once warm).
struct OperationScratch {
  Marks marks;
  std::vector<std::uint32_t> lock;  ///< == lock_stamp: changed by an operation of this pass
  std::uint32_t lock_stamp = 0;
  std::vector<index_t> scan, seeds2;
  std::vector<index_t> seeds, region, refresh, ring;
  std::vector<std::pair<double, index_t>> candidates;
  LocalRelaxScratch relax;
  long relax_iterations = 0;      ///< local relaxation steps taken (accumulates)
  long blocked_subtractions = 0;  ///< region asked for one, but no fill qualified (accumulates)
  long blocked_additions = 0;     ///< region asked for one, but split_face_4 refused
};

/// Starts a pass: clears the locks.
void begin_operations(const SurfaceMesh& mesh, OperationScratch& scratch);

/// Takes activity.scan and returns (sorted) the nodes whose region counts or
/// pre-filters can have changed: three rings about the scanned nodes, or
/// every node when those are more than a quarter of the mesh.
void operation_candidates(const SurfaceMesh& mesh, Activity& activity, OperationScratch& scratch,
                          std::vector<index_t>& nodes);

/// Three-node additions (Fig. 10) on the candidate triangles (those with a
/// corner in `nodes`), most under-resolved first, each followed by the
/// reconnection (A.1) of its neighbourhood. Returns the number of nodes added.
long add_nodes(SurfaceMesh& mesh, const FrozenSurface& frozen, NodeState& state, Targets& targets,
               const TopologyOptions& options, OperationScratch& scratch, Activity& activity,
               const std::vector<index_t>& nodes);

/// One-node subtractions (Fig. 11) of the candidate nodes (in `nodes`) with
/// Nc = 5, 6, 7, most over-resolved first. Returns the number of nodes removed.
long subtract_nodes(SurfaceMesh& mesh, const FrozenSurface& frozen, NodeState& state,
                    Targets& targets, const TopologyOptions& options, OperationScratch& scratch,
                    Activity& activity, const std::vector<index_t>& nodes);

/// The least angle of the plane triangle (a, b, c), or -1 if it is not
/// counter-clockwise (inverted or flat): what a fill of a ring maximises.
double ccw_min_angle(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c);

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
