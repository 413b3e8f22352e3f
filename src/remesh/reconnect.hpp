// Node reconnection (A.1, Fig. 12): edge 3-4 with opposite nodes 1, 2 is
// flipped to 1-2 when l < s1 + s2, l = |x1 - x2|, s_i = |p_i . e|, p_i from
// node i to the centre of the circle through i, 3, 4, e the unit vector from
// 1 to 2 -- the Delaunay criterion for edges short against the curvature
// radius. Flips only where (A.1.2):
//  - l * kappa < curvature_bound (kappa = max |principal curvature| at the
//    four nodes; the bound is 1.0, a chord no longer than the radius, see
//    docs/remesher.md),
//  - the quadrilateral 1, 3, 2, 4 projects convexly onto the planes of
//    (1, 3, 4) and (2, 3, 4),
//  - nodes 3 and 4 keep Nc >= min_valence, and the edge 1-2 does not exist
//    yet. The paper's constraint is Nc >= 5 (its fits need it on the
//    current mesh). Here the surface is frozen (fits on the input only), so
//    during the passes min_valence = 4 is used and raise_valence() restores
//    Nc >= 5 for the output (docs/remesher.md, "Valence constraint").
// Where a flip moves the four nodes' valences towards or away from 6, the
// criterion carries an offset (ReconnectOptions::valence_band; not in the
// paper: docs/remesher.md, "Valence band").
#pragma once

#include <vector>

#include "core/surface_mesh.hpp"
#include "remesh/activity.hpp"
#include "remesh/node_state.hpp"

namespace asmesh {

struct ReconnectOptions {
  double curvature_bound = 1.0;
  int max_sweeps = 20;
  int min_valence = 5;  ///< least Nc an end node (3, 4) may keep after a flip
  /// Where a flip changes the valence deviation sum (Nc - 6)^2 of its four
  /// nodes by -2g (g != 0), it is taken when the antisymmetric margin of
  /// (A.1), (s1 + s2 - l) / l less that of the flip back, halved, exceeds
  /// -valence_band (g > 0: towards Nc = 6) or +valence_band (g < 0); where
  /// g = 0, (A.1) as it stands. 0: (A.1) everywhere, as in the paper
  /// (docs/remesher.md, "Valence band").
  double valence_band = 0.25;
};

/// Flipping edge n3-n4 of the quad n1, n3, n2, n4 into n1-n2, as far as the
/// kept nodes of a non-smooth input allow (remesh/features.hpp): an edge
/// between two kept nodes is flipped, and one made, only where the quad is
/// flat (two coplanar triangles: no sharp edge between them), and one is
/// made only inside a quad of kept nodes, so that every kept edge lies on
/// the input's polyhedron.
bool kept_edges_allow_flip(const SurfaceMesh& mesh, const NodeState& state, index_t n1, index_t n2,
                           index_t n3, index_t n4);

/// True if criterion (A.1) and the limits above favour flipping the edge of h.
bool should_flip(const SurfaceMesh& mesh, const NodeState& state, index_t h,
                 const ReconnectOptions& options);

struct ReconnectResult {
  long flips = 0;
  int sweeps = 0;
};

/// Sweeps over all edges, flipping where should_flip(), until a sweep flips
/// none (or max_sweeps).
ReconnectResult reconnect(SurfaceMesh& mesh, const NodeState& state,
                          const ReconnectOptions& options);

/// As reconnect(), over the edges of `nodes` only (a region after a
/// topological change); sweeps until none flips (or max_sweeps).
ReconnectResult reconnect_local(SurfaceMesh& mesh, const NodeState& state,
                                const std::vector<index_t>& nodes, const ReconnectOptions& options);

/// The work-list form of reconnect() (docs/remesher.md, "O(N): work
/// lists"): tests the edges whose criterion can have changed -- the spokes
/// and link edges of the nodes in activity.flip (taken) -- and sweeps again
/// over those of the quads that flipped, until a sweep flips none (or
/// max_sweeps). The four nodes of every flip are touched for retargeting,
/// relaxation and counting.
ReconnectResult reconnect_active(SurfaceMesh& mesh, const NodeState& state, Activity& activity,
                                 const ReconnectOptions& options);

/// Output clean-up: raises every node with Nc < 5 to Nc >= 5. For such a
/// node v each edge (a, b) of its one-ring polygon is a candidate flip to
/// (v, w) (w across (a, b)); it qualifies if a and b keep Nc >= 5, the quad
/// projects convexly, the new edge is short against the curvature radius;
/// the one with the largest Delaunay margin of (A.1), (s1 + s2 - l) / l, is
/// taken. Repeated until no node qualifies. Returns the flips made; the
/// nodes still below 5 are left in *stuck (may be null).
long raise_valence(SurfaceMesh& mesh, const NodeState& state, const ReconnectOptions& options,
                   std::vector<index_t>* stuck);

}  // namespace asmesh
