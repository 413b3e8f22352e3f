// The local length scale L (eq. 5-8) and the optimal node density
// rho0 = c0 alpha^-2 L^-2 (eq. 14) at every frozen node.
#pragma once

#include <cmath>
#include <limits>
#include <vector>

#include "remesh/frozen_surface.hpp"

namespace asmesh {

/// Geometric factor of eq. (14) for equilateral triangles: c0 = 2 / sqrt(3).
inline const double kC0 = 2.0 / std::sqrt(3.0);

struct LengthScaleOptions {
  double alpha = 0.2;  ///< resolution, eq. (3)
  double L0 = 0;       ///< global upper bound, eq. (5); 0 = volume-equivalent radius per surface
  double c2 = 0;       ///< gap coefficient, eq. (7); 0 = no gap length scale
  /// Per frozen node user length scales (+inf = none); empty = none. This is
  /// the hook through which host callbacks (red-cell strain, surfactant
  /// gradients, ...) enter eq. (5).
  const std::vector<double>* user_L = nullptr;
};

struct LengthScale {
  std::vector<double> L;     ///< eq. (5), per frozen node
  std::vector<double> L1;    ///< eq. (6)
  std::vector<double> L2;    ///< eq. (7) (+inf where off)
  std::vector<double> gap;   ///< h: distance to the nearest other surface (+inf if none)
  std::vector<double> rho0;  ///< eq. (14)
};

/// L1 of eq. (6) from principal curvatures (+inf on a flat patch).
inline double curvature_length(double kmin, double kmax) {
  const double k2 = 0.5 * (kmin * kmin + kmax * kmax);
  return k2 > 0 ? 1.0 / std::sqrt(k2) : std::numeric_limits<double>::infinity();
}

/// \brief L and rho0 at every node of the frozen surface; OpenMP parallel.
/// The gap h of eq. (7) is the distance to the closest point of any other
/// surface: nearest node there (a kd-tree per surface, nanoflann), refined to
/// the closest point of that node's fit, where L1' of eq. (8) is evaluated.
LengthScale compute_length_scale(const FrozenSurface& frozen, const LengthScaleOptions& options);

/// Integral of rho0 over the frozen surface (node values times node areas):
/// the expected node count N ~ integral rho0 dS (Sec. 2.1).
double integrate_density(const SurfaceMesh& mesh, const std::vector<double>& rho0);

/// Node areas: a third of the adjacent triangle areas (vertex slots).
std::vector<double> node_areas(const SurfaceMesh& mesh);

}  // namespace asmesh
