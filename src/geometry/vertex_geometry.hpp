// Normals, principal curvatures and the local surface at every node of a
// SurfaceMesh, from the local paraboloid fit (parabolic_fit.hpp) over each
// node's neighbours: the surface representation of Cristini et al. 2001,
// Sec. 2.3.1 and 4.1.1 (Zinchenko, Rother & Davis 1997).
//
// Which points are fitted (documented in docs/geometry.md):
//  - the one ring, when the node has Nc >= 5 neighbours and that fit
//    converges (status kOk): the normal case, and what the paper requires
//    (Nc >= 5, A.1.2);
//  - otherwise the first and second rings together (unit weights), e.g. at
//    nodes with Nc = 3, 4 or where the one ring lies on a conic through the
//    node. The better of the two outcomes is kept, and `rings` says which.
// The initial normal is the area-weighted normal of the adjacent triangles,
// so the result is outward on a mesh oriented as SurfaceMesh requires.
//
// Sign convention as in parabolic_fit.hpp: a sphere of radius R has
// kmin = kmax = +1/R with the outward normal; curvature_sum = kmin + kmax is
// the factor of eq. (18), f = (kmin + kmax) n.
#pragma once

#include <cstdint>
#include <vector>

#include "core/surface_mesh.hpp"
#include "geometry/parabolic_fit.hpp"

namespace asmesh {

struct GeometryOptions {
  /// With fit.quadric every node is fitted from its first and second rings.
  FitOptions fit;
  /// Fit every node from its first and second rings (default: one ring,
  /// second ring only where needed; see the header comment).
  bool always_two_rings = false;
  /// Add the cubic terms of add_cubic_terms to every converged fit, from the
  /// neighbours' fitted normals (a second pass over the nodes). The normal
  /// and curvatures at each node are unchanged; the local surface between
  /// nodes (fit_height, project_onto_fit) follows a varying curvature
  /// (docs/geometry.md, "Cubic terms"). Off by default: on a sphere (no
  /// cubic part) the terms only pick up noise and the projection error at
  /// edge midpoints grows 1.5x; with_cubic_terms() turns it on.
  bool cubic = false;
  /// Also replace each node's normal by that of its cubic surface at the
  /// node (third order; default off: the normals stay the paraboloid's, so
  /// normals and curvatures do not depend on `cubic`). Measured effect on
  /// normal-velocity stepping: docs/remesher.md, "Tip blunting".
  bool cubic_normal = false;
};

/// `options` with the quadric term on (FitOptions::quadric; two rings).
inline GeometryOptions with_quadric_term(GeometryOptions options) {
  options.fit.quadric = true;
  return options;
}

/// The library's surface representation: the fits behind the solver's
/// normals and curvatures (eq. 18), the remesher's frozen surface and
/// length scales, and asm_mesh_geometry. The quadric fits, exact on spheres
/// and at spheroid tips, the paper's one-ring paraboloid where they do not
/// resolve the surface (docs/geometry.md, "Quadric term"; the measured
/// effect on the drops: docs/validation.md). compute_vertex_geometry's own
/// default stays the one-ring paraboloid.
inline GeometryOptions surface_geometry() { return with_quadric_term(GeometryOptions{}); }

/// `options` with the cubic terms on (GeometryOptions::cubic).
inline GeometryOptions with_cubic_terms(GeometryOptions options) {
  options.cubic = true;
  return options;
}

/// Per-vertex results, indexed by vertex slot (size mesh.vertex_slots());
/// deleted slots hold placeholders with ok = 0 and status kInvalidInput.
struct VertexGeometry {
  std::vector<Vec3> normal;              ///< unit, outward
  std::vector<double> kmin, kmax;        ///< principal curvatures, kmin <= kmax
  std::vector<Vec3> dir_min, dir_max;    ///< unit principal directions
  std::vector<LocalFit> fit;             ///< local surface, for fit_height / project_onto_fit
  std::vector<FitStatus> status;         ///< of the fit that was kept
  std::vector<std::uint8_t> ok;          ///< 1 if status == kOk
  std::vector<std::uint8_t> rings;       ///< 1 or 2: neighbour rings of the kept fit (0: none)
  std::vector<std::uint8_t> iterations;  ///< least-squares solves of the kept fit

  index_t size() const { return static_cast<index_t>(normal.size()); }
  /// kmin + kmax at v: the curvature of eq. (18).
  double curvature_sum(index_t v) const { return kmin[v] + kmax[v]; }
};

/// Sum of the area vectors of the triangles around v (twice the area along
/// their mean normal); zero for a deleted vertex. Not normalised.
Vec3 area_weighted_normal(const SurfaceMesh& mesh, index_t v);

/// Reusable buffers for fit_vertex (one per thread): after its first few
/// uses no call allocates.
struct FitWorkspace {
  std::vector<index_t> ids;
  std::vector<Vec3> points;
};

/// \brief The fit at one vertex, with the choice of rings described above.
/// \param rings_used set to 1 or 2 (0 if the vertex is deleted).
FitResult fit_vertex(const SurfaceMesh& mesh, index_t v, const GeometryOptions& options,
                     FitWorkspace& work, int* rings_used = nullptr);

/// \brief Adds the cubic terms (add_cubic_terms) to every kOk fit of g, from
///        the fit's points and their normals in g. OpenMP parallel.
/// With set_normal, each such node's normal becomes its cubic surface's.
void add_cubic_terms(const SurfaceMesh& mesh, VertexGeometry& g, bool set_normal = false);

/// \brief The normals that move the nodes with the normal velocity
///        n (n . u) (src/evolve): at every kOk node the cubic_graph_normal of
///        its first and second rings in the frame of g.fit, g.normal where
///        that is refused (or the fit is not kOk). OpenMP parallel, the same
///        result for any thread count. docs/evolve.md, "Normal velocity".
std::vector<Vec3> two_ring_cubic_normals(const SurfaceMesh& mesh, const VertexGeometry& g);

/// \brief Fits every vertex; OpenMP parallel over vertices, each independent,
///        so the result does not depend on the number of threads.
VertexGeometry compute_vertex_geometry(const SurfaceMesh& mesh,
                                       const GeometryOptions& options = {});

}  // namespace asmesh
