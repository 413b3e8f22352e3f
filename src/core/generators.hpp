// Initial meshes: the icosahedral sphere of subdivision level k projected
// onto a sphere, an ellipsoid or a star-shaped surface r(d) (the paper's
// construction, Sec. 3).
#pragma once

#include <functional>

#include "core/surface_mesh.hpp"

namespace asmesh {

constexpr int kMaxSubdivisions = 9;  // 2,621,442 vertices

/// Unit icosphere arrays: 10 * 4^level + 2 vertices on the unit sphere.
MeshData icosphere_data(int level);

/// Sphere of radius r about c.
SurfaceMesh make_sphere(int level, double radius, const Vec3& center);

/// Ellipsoid with semi-axes (a, b, c) about center: the unit icosphere scaled.
SurfaceMesh make_ellipsoid(int level, const Vec3& semi_axes, const Vec3& center);

/// Star-shaped surface center + r(d) d. `radii` gets all unit directions at
/// once (n x 3, row-major) and fills n radii; it may throw Error.
SurfaceMesh make_star(
    int level, const Vec3& center,
    const std::function<void(const double* dirs, std::size_t n, double* r)>& radii);

}  // namespace asmesh
