// Node data of the boundary-integral solver in structure-of-arrays form.
//
// The boundary integrals of eq. (17) are evaluated by the trapezoid rule on
// the mesh nodes (Sec. 4.1.1; Zinchenko, Rother & Davis, Phys. Fluids 9
// (1997) 1493): every node carries its position, its unit outward normal, a
// quadrature weight (its share of the surface area) and the curvature sum
// kmin + kmax of the traction jump f = (kmin + kmax) n, eq. (18).
//
// Nodes are stored sorted by surface, so that the nodes of surface s are the
// contiguous range [surface_begin[s], surface_begin[s+1]). The kernels rely
// on that to apply the singularity subtraction over the target's own surface
// only, without a branch in the inner loop. `vertex` maps a node back to its
// mesh vertex (the mesh may interleave surfaces and have deleted slots).
//
// Units: lengths in drop radii a, curvatures in 1/a.
#pragma once

#include <cstdint>
#include <vector>

#include "core/surface_mesh.hpp"

namespace asmesh {

/// Per-node data of all drop surfaces, sorted by surface.
struct BemSurfaceData {
  std::vector<double> x, y, z;              ///< node positions
  std::vector<double> nx, ny, nz;           ///< unit outward normals
  std::vector<double> w;                    ///< trapezoid weights (area per node)
  std::vector<double> kappa;                ///< curvature sum kmin + kmax (eq. 18)
  std::vector<std::int32_t> surface;        ///< surface of each node, non-decreasing
  std::vector<std::int32_t> surface_begin;  ///< surface_count() + 1 offsets
  std::vector<std::int32_t> vertex;         ///< mesh vertex of each node (or -1)

  std::size_t size() const { return x.size(); }
  int surface_count() const { return static_cast<int>(surface_begin.size()) - 1; }
  /// Resizes every per-node array to n (values unspecified).
  void resize(std::size_t n);
  /// Recomputes surface_begin from `surface`. Throws Error(ASM_E_INVALID_ARGUMENT)
  /// unless `surface` is non-decreasing from 0 without gaps and every array
  /// has size() entries.
  void index_surfaces();
};

/// A vector per node, structure of arrays (velocities, densities).
struct NodeVectors {
  std::vector<double> x, y, z;
  NodeVectors() = default;
  explicit NodeVectors(std::size_t n) : x(n, 0.0), y(n, 0.0), z(n, 0.0) {}
  std::size_t size() const { return x.size(); }
  void assign(std::size_t n, double value) {
    x.assign(n, value);
    y.assign(n, value);
    z.assign(n, value);
  }
};

/// How the node weights are obtained.
enum class BemWeightRule {
  /// w_i = 1/3 of the areas of the triangles around node i (sum: the area of
  /// the polyhedron, which underestimates the surface by O(h^2)).
  kThirdArea,
  /// The same, rescaled per surface so that the weights sum to a better area
  /// estimate: the caller's `surface_area[s]` where given (> 0), else the
  /// curvature-corrected area of estimate_surface_areas(). With these weights
  /// the velocities are about 4x more accurate (docs/bem.md).
  kRescaled,
};

struct BemDataOptions {
  BemWeightRule weights = BemWeightRule::kRescaled;
  /// Optional per-surface areas for kRescaled, indexed by mesh surface id;
  /// empty or entries <= 0: use the curvature-corrected estimate.
  std::vector<double> surface_area;
};

/// Builds the node data of a mesh.
/// \param mesh      one or more closed surfaces (deleted slots are skipped)
/// \param normals   3 per vertex slot (x, y, z), unit outward normals
/// \param kappa     1 per vertex slot, curvature sum kmin + kmax (a sphere of
///                  radius R with the outward normal has 2/R)
/// Throws Error(ASM_E_INVALID_ARGUMENT) for a non-finite or non-unit normal
/// or a non-finite curvature, naming the vertex.
BemSurfaceData make_bem_surface_data(const SurfaceMesh& mesh, const double* normals,
                                     const double* kappa, const BemDataOptions& options = {});

/// Area of each surface (indexed by mesh surface id) corrected for the
/// curvature of the surface between the nodes: each flat triangle T counts
/// |T| (1 + H^2 ((l1^2 + l2^2 + l3^2)/8 - R_T^2/2)), with l_k its edges, R_T
/// its circumradius and H = kappa/2 averaged over its corners. On a sphere
/// that is the area of the triangle's central projection to O(h^4), so the
/// sum is the exact area to second order; where the principal curvatures
/// differ it is an isotropic approximation (docs/bem.md has its errors).
std::vector<double> estimate_surface_areas(const SurfaceMesh& mesh, const double* kappa);

/// Copies node vectors back to 3 doubles per mesh vertex slot (slots that
/// are not nodes are left untouched).
void scatter_to_vertices(const BemSurfaceData& data, const NodeVectors& u, double* xyz);
/// Gathers 3 doubles per mesh vertex slot into node order.
NodeVectors gather_from_vertices(const BemSurfaceData& data, const double* xyz);

}  // namespace asmesh
