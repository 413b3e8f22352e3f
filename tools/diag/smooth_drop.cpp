#include "smooth_drop.hpp"

#include <algorithm>
#include <cmath>

namespace asmesh_diag {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

// Real, orthonormal spherical harmonics up to degree_ (fully normalised
// associated Legendre recursion), ordered l = 0..L, then m = 0, (cos, sin)
// for m = 1..l.
void SmoothDrop::basis(const Vec3& s, double* out) const {
  const int L = degree_;
  const double ct = std::clamp(s.z(), -1.0, 1.0);
  const double st = std::sqrt(std::max(0.0, 1.0 - ct * ct));
  const double ph = std::atan2(s.y(), s.x());
  const std::size_t stride = static_cast<std::size_t>(L) + 1;
  std::vector<double> p(stride * stride);
  auto at = [&](int l, int m) -> double& {
    return p[static_cast<std::size_t>(l) * stride + static_cast<std::size_t>(m)];
  };
  double pmm = std::sqrt(1.0 / (4.0 * kPi));
  for (int m = 0; m <= L; ++m) {
    if (m > 0) pmm *= std::sqrt((2.0 * m + 1.0) / (2.0 * m)) * st;
    at(m, m) = pmm;
    if (m + 1 <= L) at(m + 1, m) = std::sqrt(2.0 * m + 3.0) * ct * pmm;
    for (int l = m + 2; l <= L; ++l) {
      const double dl = l, dm = m;
      const double a = std::sqrt((4.0 * dl * dl - 1.0) / (dl * dl - dm * dm));
      const double b =
          std::sqrt(((dl - 1) * (dl - 1) - dm * dm) / (4.0 * (dl - 1) * (dl - 1) - 1.0));
      at(l, m) = a * (ct * at(l - 1, m) - b * at(l - 2, m));
    }
  }
  int k = 0;
  for (int l = 0; l <= L; ++l) {
    out[k++] = at(l, 0);
    for (int m = 1; m <= l; ++m) {
      out[k++] = std::sqrt(2.0) * at(l, m) * std::cos(m * ph);
      out[k++] = std::sqrt(2.0) * at(l, m) * std::sin(m * ph);
    }
  }
}

SmoothDrop::SmoothDrop(const std::vector<double>& xyz, const std::vector<int>& tri, int degree)
    : degree_(degree) {
  const std::size_t n = xyz.size() / 3;
  auto node = [&](std::size_t i) { return Vec3(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]); };
  double vol = 0;
  c_.setZero();
  for (std::size_t t = 0; t + 2 < tri.size(); t += 3) {
    const Vec3 a = node(static_cast<std::size_t>(tri[t])),
               b = node(static_cast<std::size_t>(tri[t + 1]));
    const Vec3 c = node(static_cast<std::size_t>(tri[t + 2]));
    const double v = a.dot(b.cross(c)) / 6.0;
    vol += v;
    c_ += v * (a + b + c) / 4.0;
  }
  c_ /= vol;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < n; ++i) cov += (node(i) - c_) * (node(i) - c_).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov / double(n));
  const Eigen::Matrix3d& r = es.eigenvectors();
  const Vec3 sd = es.eigenvalues().cwiseSqrt();
  major_ = r.col(2);
  a_ = r * (sd.mean() * sd.cwiseInverse()).asDiagonal() * r.transpose();
  a_inv_ = a_.inverse();

  const int nb = (degree_ + 1) * (degree_ + 1);
  Eigen::MatrixXd m(static_cast<Eigen::Index>(n), nb);
  Eigen::VectorXd rhs(static_cast<Eigen::Index>(n));
  std::vector<double> row(static_cast<std::size_t>(nb));
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 q = a_ * (node(i) - c_);
    basis(q.normalized(), row.data());
    for (int k = 0; k < nb; ++k)
      m(static_cast<Eigen::Index>(i), k) = row[static_cast<std::size_t>(k)];
    rhs[static_cast<Eigen::Index>(i)] = q.norm();
  }
  coef_ = m.colPivHouseholderQr().solve(rhs);
  double s2 = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double e = (point(direction(node(i))) - node(i)).norm();
    s2 += e * e;
    fit_max_ = std::max(fit_max_, e);
  }
  fit_rms_ = std::sqrt(s2 / double(n));
}

double SmoothDrop::radius(const Vec3& s) const {
  std::vector<double> row(static_cast<std::size_t>(coef_.size()));
  basis(s, row.data());
  double r = 0;
  for (Eigen::Index k = 0; k < coef_.size(); ++k) r += coef_[k] * row[static_cast<std::size_t>(k)];
  return r;
}

Vec3 SmoothDrop::point(const Vec3& s) const { return c_ + a_inv_ * (radius(s) * s); }

Vec3 SmoothDrop::direction(const Vec3& x) const { return (a_ * (x - c_)).normalized(); }

double SmoothDrop::implicit(const Vec3& x) const {
  const Vec3 q = a_ * (x - c_);
  const double qn = q.norm();
  return qn - radius(q / qn);
}

// kappa = div(grad F / |grad F|) = (|g|^2 tr H - g.H.g) / |g|^3; central
// differences of step 1e-3 (truncation ~1e-7 relative here, round-off 1e-10).
void SmoothDrop::geometry(const Vec3& x, Vec3& normal, double& kappa) const {
  constexpr double h = 1e-3;
  Vec3 g;
  Eigen::Matrix3d hess;
  const double f0 = implicit(x);
  for (int i = 0; i < 3; ++i) {
    const Vec3 e = h * Vec3::Unit(i);
    const double fp = implicit(x + e), fm = implicit(x - e);
    g[i] = (fp - fm) / (2 * h);
    hess(i, i) = (fp - 2 * f0 + fm) / (h * h);
  }
  for (int i = 0; i < 3; ++i)
    for (int j = i + 1; j < 3; ++j) {
      const Vec3 ei = h * Vec3::Unit(i), ej = h * Vec3::Unit(j);
      hess(i, j) = hess(j, i) = (implicit(x + ei + ej) - implicit(x + ei - ej) -
                                 implicit(x - ei + ej) + implicit(x - ei - ej)) /
                                (4 * h * h);
    }
  const double gn = g.norm();
  normal = g / gn;
  kappa = (hess.trace() * gn * gn - g.dot(hess * g)) / (gn * gn * gn);
}

}  // namespace asmesh_diag
