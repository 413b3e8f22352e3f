// The frozen surface: the representation of the configuration being
// restructured, fixed at the start of one restructuring call
// (ARCHITECTURE.md, "freeze the representation").
//
// It is a copy of the input mesh (positions, connectivity, fields) plus the
// local parabolic fit at every node (Sec. 2.3.1; geometry/vertex_geometry.hpp).
// Every query answers for the smooth surface, never for the polyhedron:
// project() blends the projections of p onto the fits of the three vertices
// of the frozen triangle that contains p, with p's barycentric coordinates
// as weights. The blend is C0 across triangles and reproduces each fit at its
// own node, so nodes that move over the surface (relaxation, eq. 9) or are
// created on it (addition, Fig. 10) stay on the input's smooth surface and
// do not inherit its chordal error.
//
// Queries are walks from a hint (a frozen vertex near p, e.g. the one the
// node was last found at), so they cost O(1) per node when nodes move a
// little between queries. All queries are const and thread-safe.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "core/surface_mesh.hpp"
#include "geometry/vertex_geometry.hpp"

namespace asmesh {

/// Where a point lies on the frozen mesh.
struct SurfaceLocation {
  index_t face = kInvalid;    ///< frozen triangle
  Vec3 bary = Vec3::Zero();   ///< barycentric weights (>= 0, sum 1) of its corners 0, 1, 2
  index_t vertex = kInvalid;  ///< nearest frozen vertex (the next hint)
};

/// A point of the smooth surface with what is interpolated there.
struct SurfacePoint {
  Vec3 point = Vec3::Zero();
  Vec3 normal = Vec3::UnitZ();  ///< unit, outward (blend of the fits' normals)
  SurfaceLocation loc;
  double rho0 = 0;   ///< optimal node density, eq. (14), interpolated
  double kappa = 0;  ///< max |principal curvature|, interpolated
};

/// The fits of the frozen surface by default: the library's
/// surface_geometry() (the quadric fits: two rings, exact on spheres and at
/// spheroid tips, third-order normals and placement; the one-ring
/// paraboloid where the rings do not resolve the surface), kept only up to
/// kappa h = 0.5 here. With the paper's one-ring paraboloids restructuring
/// was not history independent (sphere levels 2 and 4 at alpha 0.2: 382 /
/// 364 nodes) to the 3 %, from their 2.4 % curvature bias at 162
/// nodes (371 / 366 with these; a second call still changes a coarse mesh
/// by more than 1 % in some round-off realizations); with
/// the solver's limit kappa h = 1 the strain cycle of soak.short lost
/// 0.26 % of its volume in the first period, against 0.02-0.07 % at 0.5
/// (docs/remesher.md, "Quadric fits").
inline GeometryOptions frozen_surface_geometry() {
  GeometryOptions o = surface_geometry();
  o.fit.quadric_max_kappa_h = 0.5;
  return o;
}

class FrozenSurface {
 public:
  /// Copies `mesh` (which must be compact) and fits every node. Throws
  /// Error(ASM_E_INVALID_MESH) naming the first node whose fit fails.
  explicit FrozenSurface(const SurfaceMesh& mesh,
                         const GeometryOptions& options = frozen_surface_geometry());

  const SurfaceMesh& mesh() const { return mesh_; }
  const VertexGeometry& geometry() const { return geo_; }
  index_t size() const { return mesh_.vertex_slots(); }

  /// Per-frozen-node optimal density rho0 (eq. 14); interpolated by project().
  void set_density(std::vector<double> rho0) { rho0_ = std::move(rho0); }
  const std::vector<double>& density() const { return rho0_; }
  /// max(|kmin|, |kmax|) at frozen node v.
  double kappa(index_t v) const { return kappa_[v]; }

  /// Nodes whose fit does not resolve the surface (remesh/features.hpp):
  /// at the corners flagged here project() uses the frozen triangle itself
  /// (its point under p and its normal) instead of the node's fit, and the
  /// node's curvature is taken as at most 1 / mean_edge[v].
  void set_polyhedral(std::vector<std::uint8_t> flat, const std::vector<double>& mean_edge);
  bool polyhedral(index_t v) const { return !flat_.empty() && flat_[v]; }

  /// Greedy walk from `hint` to the frozen vertex nearest p, then the incident
  /// triangle (or, if p falls outside all of them, one of the next ring) whose
  /// plane holds p's projection with the best barycentric coordinates.
  /// Always names a frozen triangle: where no triangle scores (p not finite,
  /// or so large that the weights overflow) the location is the nearest
  /// vertex found (the hint for non-finite p) itself, weight 1 at its corner.
  /// With a valid `face_hint` (the face of the node's last location) whose
  /// plane holds p's projection inside the triangle, that face is the
  /// location at once (its corner of largest weight the nearest vertex):
  /// nodes that move a little stay in their triangle, and a refined mesh's
  /// nodes are several to a frozen triangle.
  SurfaceLocation locate(const Vec3& p, index_t hint, index_t face_hint = kInvalid) const;

  /// The point of the smooth surface near p (see the header comment). A fit
  /// whose projection lies farther from the frozen triangle than its longest
  /// edge (a steep fit on a coarse star) contributes the triangle's own
  /// point instead, so the result is always within an edge of the frozen
  /// mesh; a non-finite p gives the hint vertex's surface point.
  SurfacePoint project(const Vec3& p, index_t hint, index_t face_hint = kInvalid) const;

  /// Barycentric interpolation of component c of a frozen vertex field
  /// (values[v * components + c]) at a location.
  double interpolate(const std::vector<double>& values, int components, int c,
                     const SurfaceLocation& loc) const;

 private:
  void best_face_around(index_t v, const Vec3& p, SurfaceLocation& best, double& score) const;
  /// best_face_around where some corners are polyhedral (set_polyhedral).
  void best_face_near_ridges(index_t v, const Vec3& p, SurfaceLocation& best,
                             double& score) const;
  /// loc = vertex v (weight 1 at its corner of one of its triangles).
  void at_vertex(index_t v, SurfaceLocation& loc) const;
  /// The blend of the corners' fit projections of p at `loc` (weights
  /// loc.bary), with the blended (unnormalised) normal in *normal.
  Vec3 blend(const Vec3& p, const SurfaceLocation& loc, Vec3* normal) const;

  SurfaceMesh mesh_;
  VertexGeometry geo_;
  std::vector<double> rho0_;
  std::vector<double> kappa_;
  std::vector<std::uint8_t> flat_;  ///< set_polyhedral(); empty = none
};

}  // namespace asmesh
