// The local length scale L (eq. 5-8) and the optimal node density
// rho0 = c0 alpha^-2 L^-2 (eq. 14) at every frozen node.
#pragma once

#include <algorithm>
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
  /// Per frozen node lower bound on L1 (0 = none); empty = none. The
  /// unresolved nodes of a non-smooth input get their mean edge length
  /// (remesh/features.hpp).
  const std::vector<double>* min_L1 = nullptr;
};

struct LengthScale {
  std::vector<double> L;    ///< eq. (5), per frozen node
  std::vector<double> L1;   ///< eq. (6)
  std::vector<double> L2;   ///< eq. (7) as written, before the facing weight (+inf where off)
  std::vector<double> gap;  ///< h: distance to the nearest other surface (+inf if none)
  std::vector<double> gap_weight;  ///< facing weight of that L2 (facing_weight; 0 where off)
  std::vector<double> rho0;        ///< eq. (14)
};

/// rho0 of eq. (14) for resolution alpha and length scale L.
inline double optimal_density(double alpha, double L) { return kC0 / (alpha * alpha * L * L); }

/// L1 of eq. (6) from principal curvatures (+inf on a flat patch).
inline double curvature_length(double kmin, double kmax) {
  const double k2 = 0.5 * (kmin * kmin + kmax * kmax);
  return k2 > 0 ? 1.0 / std::sqrt(k2) : std::numeric_limits<double>::infinity();
}

/// Facing angles of the gap length scale (docs/remesher.md, "Gap length
/// scale"): eq. (7) counts fully where the two surfaces are within
/// kGapFullAngle of antiparallel, not at all from kGapZeroAngle (the other
/// surface's closest point in or behind this node's tangent plane).
inline const double kGapFullAngle = M_PI / 6;  // 30 degrees
inline const double kGapZeroAngle = M_PI / 2;  // 90 degrees

/// \brief Weight in [0, 1] with which the gap length scale of eq. (7) enters
///        at a node x with normal nx, for the closest point q of another
///        surface, whose normal there is nq (both unit, outward).
/// The paper's L2 resolves the gap "between nearly parallel surfaces"
/// (Sec. 2.1.1): with c = -nx . nq the cosine of the angle phi between the
/// surfaces, the weight is 1 for phi <= 30 degrees, 0 for phi >= 90 degrees
/// and the smoothstep 3 t^2 - 2 t^3 of t = (c - cos 90) / (cos 30 - cos 90)
/// between (C1 in c). A node on or inside the other surface
/// (nq . (x - q) <= 0: contact or overlap) gets 1 whatever the angle.
inline double facing_weight(const Vec3& nx, const Vec3& x, const Vec3& nq, const Vec3& q) {
  if (!(nq.dot(x - q) > 0)) return 1.0;
  const double lo = std::cos(kGapZeroAngle), hi = std::cos(kGapFullAngle);
  const double t = std::clamp((-nx.dot(nq) - lo) / (hi - lo), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

/// \brief L with the gap scale: the other scales' L (min of L0, L1 and the
///        user's) blended towards L2 of eq. (7) with weight w,
///        min(L, w L2 + (1 - w) L) = L - w max(0, L - L2).
/// Continuous in w, L and L2; w = 1 is eq. (5) with L2, w = 0 ignores it.
inline double gap_length(double L, double L2, double w) { return L2 < L ? L - w * (L - L2) : L; }

/// \brief L and rho0 at every node of the frozen surface; OpenMP parallel.
/// The gap h of eq. (7) is the distance to the closest point of any other
/// surface: nearest node there (a kd-tree per surface, nanoflann), refined to
/// the closest point of that node's fit, where L1' of eq. (8) and the normal
/// of facing_weight are evaluated. L = gap_length(min(L0, L1, user), L2, w),
/// the smallest over the other surfaces.
LengthScale compute_length_scale(const FrozenSurface& frozen, const LengthScaleOptions& options);

/// Integral of rho0 over the frozen surface (node values times node areas):
/// the expected node count N ~ integral rho0 dS (Sec. 2.1).
double integrate_density(const SurfaceMesh& mesh, const std::vector<double>& rho0);

/// Node areas: a third of the adjacent triangle areas (vertex slots).
std::vector<double> node_areas(const SurfaceMesh& mesh);

}  // namespace asmesh
