// Non-smooth input: the nodes whose local fit does not resolve the surface
// (sharp edges and corners of CAD parts, cone points such as the poles of
// the bumpy sphere r = 1 + 0.3 sin 5t cos 4p), and what restructuring does
// with them when ASM_PARAM_FEATURES = 1 (docs/remesher.md, "Sharp features").
//
// A node is unresolved when its largest fitted principal curvature times its
// mean edge length exceeds 1 (edges longer than the radius of curvature: no
// parabolic or quadric fit through its neighbours represents the surface,
// and eq. 6 would ask for ever smaller edges at every resolution), or when
// its fitted normal stands more than 60 degrees off the area-weighted normal
// of its triangles (a fit turned over by the neighbours across a ridge), or
// when it ends an edge whose two triangles turn by more than 60 degrees (a
// sharp edge: found so on every round's input, whatever the fits say).
//
// With features on, such nodes are kept: they do not move, are not removed,
// and no edge between two of them is flipped; a node added on an edge
// between two of them is kept too and lies on that edge. The frozen surface
// is the polyhedron at their corners (FrozenSurface::set_polyhedral), and
// their length scale L1 is at least their mean edge length, so the mesh
// around them is graded down to the input's own resolution there instead
// of without bound.
#pragma once

#include <cstdint>
#include <vector>

#include "remesh/frozen_surface.hpp"

namespace asmesh {

/// The two triangles with area vectors a and b lie in one plane (to
/// round-off): parts of one flat piece of a polyhedron.
inline bool coplanar(const Vec3& a, const Vec3& b) {
  return a.cross(b).norm() <= 1e-9 * a.norm() * b.norm();
}
/// The two triangles with area vectors a and b turn by more than 60 degrees
/// at their common edge: a sharp edge. (On a smooth surface meshed to
/// kappa h <= 1 adjacent triangles turn by about kappa h radians, at most
/// 57 degrees; a cube's edges turn by 90.) False for a degenerate triangle.
inline bool sharp_between(const Vec3& a, const Vec3& b) {
  const double nn = a.norm() * b.norm();
  return nn > 0 && !(a.dot(b) > 0.5 * nn);
}

/// What unresolved_nodes() found.
struct Unresolved {
  std::vector<std::uint8_t> flag;  ///< per frozen vertex slot: 1 = unresolved
  std::vector<double> mean_edge;   ///< per frozen vertex slot: mean length of its edges
  long count = 0;
  double worst_kh = 0;            ///< largest kappa * mean edge over all nodes
  index_t worst_node = kInvalid;  ///< where it is
};

/// The criterion of the header comment on every live frozen node.
Unresolved unresolved_nodes(const FrozenSurface& frozen);

/// Sharp features are lines and points: where more than kMaxUnresolved of
/// a surface's nodes are unresolved, the input is not a smooth surface with
/// features but one too coarse for its own curvature (the 1:1:4 ellipsoid
/// from 42 nodes: all of them), which keeping would hand back unchanged.
/// Throws Error(ASM_E_INVALID_MESH) saying so ("refine it"), naming the
/// surface and an unresolved input node (`input_id`: frozen vertex -> input
/// vertex).
constexpr double kMaxUnresolved = 0.5;
void refuse_unresolved_surfaces(const SurfaceMesh& mesh, const Unresolved& u,
                                const std::vector<index_t>& input_id);

/// The nodes kept in place: the flagged ones and their neighbours. (With
/// the flagged ones alone, relaxed nodes next to a sharp edge slid over it
/// onto the edge itself: on the other side of a ridge of the polyhedron
/// there is no triangle of their side to hold them. A ring of kept nodes
/// is a barrier the fold guard of the relaxation enforces.)
std::vector<std::uint8_t> kept_band(const SurfaceMesh& mesh, const std::vector<std::uint8_t>& flag);

/// How fast the target edge may grow away from kept nodes: by at most
/// kKeptGrading times the distance (a ratio of about 1.5 between
/// neighbouring edges). Without it the target jumped from the kept band's
/// input spacing to the faces' (3x on a cube of 16 x 16 squares per face at
/// alpha 0.3) within one ring, and the nodes there, pulled towards the band
/// they cannot pass, never came below epsilon (max |xdot| 1.39 for 90 passes).
constexpr double kKeptGrading = 0.5;

/// Limits L (and rho0 with it, eq. 14) on the frozen mesh to
/// L(v) <= L(k) + kKeptGrading / alpha * d(k, v) over the kept nodes k
/// (`band`), d the shortest path along edges.
void grade_from_kept(const SurfaceMesh& mesh, const std::vector<std::uint8_t>& band, double alpha,
                     std::vector<double>& L, std::vector<double>& rho0);

}  // namespace asmesh
