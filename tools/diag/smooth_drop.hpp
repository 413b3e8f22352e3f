// A closed, star-shaped surface given by a spherical-harmonic radius in an
// inertia-scaled frame, fitted by least squares to a mesh's nodes:
//   x(s) = c + A^-1 (r(s) s),  |s| = 1,  r(s) = sum_lm a_lm Y_lm(s),
// with A the symmetric map that takes the nodes' covariance ellipsoid to a
// sphere (so that r varies little and the series converges fast on
// elongated drops). Normals and the curvature sum come from the implicit
// function F(x) = |A (x - c)| - r(A (x - c) / |A (x - c)|) by central
// differences. Independent of the library's local fits: it is the
// reference geometry of tools/diag/bem_reference.cpp.
#pragma once

#include <Eigen/Dense>
#include <vector>

namespace asmesh_diag {

using Vec3 = Eigen::Vector3d;

class SmoothDrop {
 public:
  /// Fits degree `degree` to the nodes (xyz, 3 per node) of a closed mesh
  /// with triangles `tri` (used for the volume centroid).
  SmoothDrop(const std::vector<double>& xyz, const std::vector<int>& tri, int degree);

  /// The surface point in the direction s (unit vector, scaled frame).
  Vec3 point(const Vec3& s) const;
  /// The direction s whose surface point is nearest x along the scaled ray.
  Vec3 direction(const Vec3& x) const;
  /// Outward unit normal and curvature sum kappa_min + kappa_max at x (on
  /// the surface).
  void geometry(const Vec3& x, Vec3& normal, double& kappa) const;

  double fit_rms() const { return fit_rms_; }
  double fit_max() const { return fit_max_; }
  const Vec3& centroid() const { return c_; }
  /// Unit vector along the nodes' longest principal axis.
  const Vec3& major_axis() const { return major_; }

 private:
  double radius(const Vec3& s) const;
  double implicit(const Vec3& x) const;
  void basis(const Vec3& s, double* out) const;

  int degree_;
  Vec3 c_, major_;
  Eigen::Matrix3d a_, a_inv_;
  Eigen::VectorXd coef_;
  double fit_rms_ = 0, fit_max_ = 0;
};

}  // namespace asmesh_diag
