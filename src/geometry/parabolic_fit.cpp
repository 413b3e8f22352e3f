// Local paraboloid fit (Zinchenko, Rother & Davis 1997; Cristini et al. 2001,
// Sec. 2.3.1 and 4.1.1). See parabolic_fit.hpp for the conventions.
#include "geometry/parabolic_fit.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>

namespace asmesh {

namespace {

using Vec3 = Eigen::Vector3d;
using Vec2 = Eigen::Vector2d;
using Mat2 = Eigen::Matrix2d;
using Vec5 = Eigen::Matrix<double, 5, 1>;
using Mat5 = Eigen::Matrix<double, 5, 5>;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;
// The quadric fit's columns: the paraboloid's 5, the 4 cubic, the quadric term.
constexpr int kQ = 10;

// Right-handed orthonormal tangent pair (t1, t2) for a unit n, from the axis
// least aligned with n. Any choice gives the same fit up to rounding: the
// basis {u^2, uv, v^2, u, v} is closed under rotations about n, so the
// least-squares surface, its normal and curvatures do not depend on it.
void tangent_frame(const Vec3& n, Vec3& t1, Vec3& t2) {
  int k = 0;
  n.cwiseAbs().minCoeff(&k);
  const Vec3 axis = Vec3::Unit(k);
  t1 = (axis - axis.dot(n) * n).normalized();
  t2 = n.cross(t1);
}

// Placeholder geometry for a failed fit: finite, oriented like the guess.
void set_placeholder(FitResult& r, const Vec3& x0, const Vec3& normal_guess) {
  const double len = normal_guess.allFinite() ? normal_guess.norm() : 0.0;
  const Vec3 n = len > 0 ? Vec3(normal_guess / len) : Vec3::UnitZ();
  r.fit = LocalFit{};
  r.fit.origin = x0.allFinite() ? x0 : Vec3::Zero();
  r.fit.n = n;
  tangent_frame(n, r.fit.t1, r.fit.t2);
  r.normal = n;
  r.kmin = r.kmax = 0;
  r.dir_min = r.fit.t1;
  r.dir_max = r.fit.t2;
}

constexpr int kMaxK = 10;

// Equilibrates the K x K symmetric M (row-major, kMaxK columns, the lower
// triangle read) to a unit diagonal and factors it in place, M = L L^T (L
// in the lower triangle). sc: the equilibration, pmin / pmax: the least and
// largest pivot. False on a non-positive diagonal or pivot.
template <int K>
bool equilibrated_cholesky(double (*M)[kMaxK], double* sc, double& pmin, double& pmax) {
  for (int i = 0; i < K; ++i) {
    if (!(M[i][i] > 0) || !std::isfinite(M[i][i])) return false;
    sc[i] = 1 / std::sqrt(M[i][i]);
  }
  for (int i = 0; i < K; ++i)
    for (int k = 0; k <= i; ++k) M[i][k] *= sc[i] * sc[k];
  pmin = std::numeric_limits<double>::infinity();
  pmax = 0;
  for (int j = 0; j < K; ++j) {  // lower Cholesky factor in place
    double d = M[j][j];
    for (int k = 0; k < j; ++k) d -= M[j][k] * M[j][k];
    if (!(d > 0)) return false;
    pmin = std::min(pmin, d);
    pmax = std::max(pmax, d);
    M[j][j] = std::sqrt(d);
    for (int i = j + 1; i < K; ++i) {
      double t = M[i][j];
      for (int k = 0; k < j; ++k) t -= M[i][k] * M[j][k];
      M[i][j] = t / M[j][j];
    }
  }
  return true;
}

// y = (L L^T)^-1 rhs for the factor of equilibrated_cholesky.
template <int K>
void cholesky_solve(const double (*L)[kMaxK], const double* rhs, double* y) {
  for (int i = 0; i < K; ++i) {
    double t = rhs[i];
    for (int k = 0; k < i; ++k) t -= L[i][k] * y[k];
    y[i] = t / L[i][i];
  }
  for (int i = K - 1; i >= 0; --i) {
    double t = y[i];
    for (int k = i + 1; k < K; ++k) t -= L[k][i] * y[k];
    y[i] = t / L[i][i];
  }
}

// y = M^-1 rhs from the factor of equilibrated_cholesky and its
// equilibration sc; false if y is not finite.
template <int K>
bool equilibrated_solve(const double (*L)[kMaxK], const double* sc, const double* rhs, double* y) {
  double b[kMaxK];
  for (int i = 0; i < K; ++i) b[i] = rhs[i] * sc[i];
  cholesky_solve<K>(L, b, y);
  bool finite = true;
  for (int i = 0; i < K; ++i) {
    y[i] *= sc[i];
    finite = finite && std::isfinite(y[i]);
  }
  return finite;
}

// Solves the K x K symmetric system M y = rhs (row-major, kMaxK columns,
// the lower triangle read; M is overwritten) after equilibration to a unit
// diagonal, by Cholesky by hand (a fixed-size Eigen LDLT of 9 or more trips
// GCC 12's maybe-uninitialized). pivot_ratio: smallest over largest
// Cholesky pivot of the equilibrated matrix, about its reciprocal condition
// number. False on a non-positive diagonal or pivot, or a non-finite y.
template <int K>
bool solve_spd(double (*M)[kMaxK], const double* rhs, double* y, double& pivot_ratio) {
  double sc[kMaxK], pmin = 0, pmax = 0;
  pivot_ratio = 0;
  if (!equilibrated_cholesky<K>(M, sc, pmin, pmax)) return false;
  pivot_ratio = pmin / pmax;
  return equilibrated_solve<K>(M, sc, rhs, y);
}

// As solve_spd, with the 1-norm reciprocal condition number of the
// equilibrated matrix, 1 / (|A|_1 |A^-1|_1), computed exactly from the
// inverse L^-T L^-1 (Eigen's LDLT::rcond() estimates the same quantity; for
// K = 5 the inverse costs less than its estimator). rcond = 0 where the
// factorisation fails.
template <int K>
bool solve_spd_rcond(double (*M)[kMaxK], const double* rhs, double* y, double& rcond) {
  double sc[kMaxK], pmin = 0, pmax = 0;
  rcond = 0;
  // The equilibrated matrix's 1-norm (symmetric: from the lower triangle).
  double col[kMaxK] = {};
  for (int i = 0; i < K; ++i) {
    if (!(M[i][i] > 0) || !std::isfinite(M[i][i])) return false;
    sc[i] = 1 / std::sqrt(M[i][i]);
  }
  for (int i = 0; i < K; ++i)
    for (int k = 0; k <= i; ++k) {
      const double a = std::abs(M[i][k] * sc[i] * sc[k]);
      col[k] += a;
      if (k != i) col[i] += a;
    }
  const double norm = *std::max_element(col, col + K);
  if (!equilibrated_cholesky<K>(M, sc, pmin, pmax)) return false;
  // A^-1 = L^-T L^-1, with L^-1 (lower) by forward substitution.
  double Li[kMaxK][kMaxK] = {};
  for (int j = 0; j < K; ++j) {
    Li[j][j] = 1 / M[j][j];
    for (int i = j + 1; i < K; ++i) {
      double t = 0;
      for (int k = j; k < i; ++k) t -= M[i][k] * Li[k][j];
      Li[i][j] = t / M[i][i];
    }
  }
  double inv_norm = 0;
  for (int j = 0; j < K; ++j) {
    double s = 0;
    for (int i = 0; i < K; ++i) {
      double a = 0;  // (A^-1)_ij = sum over k >= max(i, j) of Li[k][i] Li[k][j]
      for (int k = std::max(i, j); k < K; ++k) a += Li[k][i] * Li[k][j];
      s += std::abs(a);
    }
    inv_norm = std::max(inv_norm, s);
  }
  rcond = norm > 0 && inv_norm > 0 ? 1 / (norm * inv_norm) : 0.0;
  if (!std::isfinite(rcond)) rcond = 0;
  return equilibrated_solve<K>(M, sc, rhs, y);
}

}  // namespace

const char* to_string(FitStatus status) {
  switch (status) {
    case FitStatus::kOk:
      return "ok";
    case FitStatus::kNotConverged:
      return "not converged";
    case FitStatus::kTooFewPoints:
      return "too few points";
    case FitStatus::kIllConditioned:
      return "ill-conditioned";
    case FitStatus::kInvalidInput:
      return "invalid input";
  }
  return "unknown";
}

Vec3 LocalFit::to_local(const Vec3& p) const {
  const Vec3 q = p - origin;
  return Vec3(q.dot(t1), q.dot(t2), q.dot(n));
}

Vec3 LocalFit::to_global(double u, double v, double w) const {
  return origin + u * t1 + v * t2 + w * n;
}

namespace {

// The paraboloid part F (with the cubic terms) and its derivatives.
struct Jet {
  double w = 0, wu = 0, wv = 0, wuu = 0, wuv = 0, wvv = 0;
};

inline Jet paraboloid_jet(const LocalFit& f, double u, double v) {
  Jet j;
  j.w = (f.a * u + f.b * v + f.d) * u + (f.c * v + f.e) * v +
        ((f.c30 * u + f.c21 * v) * u + f.c12 * v * v) * u + f.c03 * v * v * v;
  j.wu = 2 * f.a * u + f.b * v + f.d + 3 * f.c30 * u * u + 2 * f.c21 * u * v + f.c12 * v * v;
  j.wv = f.b * u + 2 * f.c * v + f.e + f.c21 * u * u + 2 * f.c12 * u * v + 3 * f.c03 * v * v;
  j.wuu = 2 * f.a + 6 * f.c30 * u + 2 * f.c21 * v;
  j.wuv = f.b + 2 * f.c21 * u + 2 * f.c12 * v;
  j.wvv = 2 * f.c + 2 * f.c12 * u + 6 * f.c03 * v;
  return j;
}

// The height w = G(F) of the quadric term (parabolic_fit.hpp, LocalFit):
// G = 2F / (1 + sqrt(s)), s = 1 - 4 m F, G' = 1 / sqrt(s), G'' = 2 m / s^1.5;
// below s = 1/4 the tangent line of G at s = 1/4.
constexpr double kQuadricMinDisc = 0.25;

inline void quadric_map(double m, double F, double& G, double& G1, double& G2) {
  const double s = 1 - 4 * m * F;
  if (s >= kQuadricMinDisc) {
    const double r = std::sqrt(s);
    G = 2 * F / (1 + r);
    G1 = 1 / r;
    G2 = 2 * m / (s * r);
    return;
  }
  const double Fs = (1 - kQuadricMinDisc) / (4 * m);  // where s = 1/4 (m != 0 here)
  G1 = 2;                                             // 1 / sqrt(1/4)
  G = 2 * Fs / 1.5 + G1 * (F - Fs);
  G2 = 0;
}

inline Jet height_jet(const LocalFit& f, double u, double v) {
  Jet j = paraboloid_jet(f, u, v);
  if (f.m == 0) return j;
  double G, G1, G2;
  quadric_map(f.m, j.w, G, G1, G2);
  Jet h;
  h.w = G;
  h.wu = G1 * j.wu;
  h.wv = G1 * j.wv;
  h.wuu = G1 * j.wuu + G2 * j.wu * j.wu;
  h.wuv = G1 * j.wuv + G2 * j.wu * j.wv;
  h.wvv = G1 * j.wvv + G2 * j.wv * j.wv;
  return h;
}

}  // namespace

double fit_height(const LocalFit& f, double u, double v) { return height_jet(f, u, v).w; }

bool add_cubic_terms(LocalFit& f, const Vec3* pts, const Vec3* normals, int n) {
  if (n <= 0 || !pts || !normals) return false;
  double sum_d2 = 0;
  for (int j = 0; j < n; ++j) sum_d2 += (pts[j] - f.origin).squaredNorm();
  const double h = std::sqrt(sum_d2 / n);
  if (!(h > 0) || !std::isfinite(h)) return false;
  // Unknowns y = (d, e, c30 h^2, c21 h^2, c12 h^2, c03 h^2); equations in
  // scaled coordinates U = u / h, V = v / h, all of order one: the height
  // residual / h, and the two slope residuals of each neighbour's normal.
  // With a quadric term the targets are those of F, the inverse of
  // w = G(F): F = z - m z^2 and F_u = w_u (1 - 2 m z).
  Mat6 M = Mat6::Zero();
  Vec6 rhs = Vec6::Zero();
  int slopes = 0;
  for (int j = 0; j < n; ++j) {
    const Vec3 l = f.to_local(pts[j]);
    const double u = l.x(), v = l.y();
    const double U = u / h, V = v / h;
    const double quad = (f.a * u + f.b * v) * u + f.c * v * v;
    Vec6 row;
    row << U, V, U * U * U, U * U * V, U * V * V, V * V * V;
    M.noalias() += row * row.transpose();
    const double z = l.z(), g1inv = 1 - 2 * f.m * z;
    rhs.noalias() += ((z - f.m * z * z - quad) / h) * row;
    const double nu = normals[j].dot(f.t1), nv = normals[j].dot(f.t2), nn = normals[j].dot(f.n);
    if (!(nn > 0.34)) continue;  // more than 70 degrees off: no slope equation
    ++slopes;
    const double su = -g1inv * nu / nn - (2 * f.a * u + f.b * v);
    const double sv = -g1inv * nv / nn - (f.b * u + 2 * f.c * v);
    Vec6 ru, rv;
    ru << 1, 0, 3 * U * U, 2 * U * V, V * V, 0;
    rv << 0, 1, 0, U * U, 2 * U * V, 3 * V * V;
    M.noalias() += ru * ru.transpose() + rv * rv.transpose();
    rhs.noalias() += su * ru + sv * rv;
  }
  if (slopes < 3) return false;
  const Vec6 diag = M.diagonal();
  if (!(diag.minCoeff() > 0)) return false;
  const Vec6 sc = diag.cwiseSqrt().cwiseInverse();
  const Mat6 Ms = sc.asDiagonal() * M * sc.asDiagonal();
  const Eigen::LDLT<Mat6> ldlt(Ms);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive() || !(ldlt.rcond() >= 1e-6)) return false;
  const Vec6 y = sc.cwiseProduct(ldlt.solve(sc.cwiseProduct(rhs)));
  if (!y.allFinite()) return false;
  // A correction, not a new surface: the refitted tangent plane may tilt by
  // at most 0.1 rad, and the cubic part at the points may reach at most half
  // of the quadratic part there. Beyond that the points and normals do not
  // describe a smooth surface at this scale (fans, creases: the paraboloid
  // is kept; measured on the fan-triangulated cube of remesh_repair_test).
  if (std::abs(y(0)) > 0.1 || std::abs(y(1)) > 0.1) return false;
  double cubic_max = 0, quad_max = 0;
  for (int j = 0; j < n; ++j) {
    const Vec3 l = f.to_local(pts[j]);
    const double U = l.x() / h, V = l.y() / h;
    cubic_max = std::max(cubic_max, std::abs(y(2) * U * U * U + y(3) * U * U * V +
                                             y(4) * U * V * V + y(5) * V * V * V));
    quad_max =
        std::max(quad_max, std::abs((f.a * l.x() + f.b * l.y()) * l.x() + f.c * l.y() * l.y()) / h);
  }
  if (cubic_max > 0.5 * quad_max) return false;
  const double h2 = h * h;
  f.d = y(0);
  f.e = y(1);
  f.c30 = y(2) / h2;
  f.c21 = y(3) / h2;
  f.c12 = y(4) / h2;
  f.c03 = y(5) / h2;
  return true;
}

bool cubic_graph_normal(const LocalFit& f, const Vec3* pts, int n, Vec3& normal) {
  constexpr int K = 9;
  if (n < 12 || !pts) return false;
  double sum_d2 = 0;
  for (int j = 0; j < n; ++j) sum_d2 += (pts[j] - f.origin).squaredNorm();
  const double h = std::sqrt(sum_d2 / n);
  if (!(h > 0) || !std::isfinite(h)) return false;
  // Normal equations in the scaled coordinates U = u / h, V = v / h (all
  // entries of order one).
  double M[K][kMaxK] = {}, rhs[K] = {}, y[K];
  for (int j = 0; j < n; ++j) {
    const Vec3 l = f.to_local(pts[j]);
    const double U = l.x() / h, V = l.y() / h;
    const double r[K] = {U, V, U * U, U * V, V * V, U * U * U, U * U * V, U * V * V, V * V * V};
    for (int i = 0; i < K; ++i) {
      rhs[i] += (l.z() / h) * r[i];
      for (int k = 0; k < K; ++k) M[i][k] += r[i] * r[k];
    }
  }
  double pivot_ratio = 0;
  if (!solve_spd<K>(M, rhs, y, pivot_ratio) || !(pivot_ratio >= 1e-8)) return false;
  const double d = y[0], e = y[1];  // slopes (dimensionless)
  if (std::abs(d) > 0.1 || std::abs(e) > 0.1) return false;
  normal = (f.n - d * f.t1 - e * f.t2).normalized();
  return true;
}

Vec3 fit_point(const LocalFit& f, double u, double v) {
  return f.to_global(u, v, fit_height(f, u, v));
}

SurfaceCurvature fit_curvature(const LocalFit& f, double u, double v) {
  // Graph r(u, v) = origin + u t1 + v t2 + w(u, v) n. With the first
  // fundamental form I = [[1 + wu^2, wu wv], [wu wv, 1 + wv^2]] and the second
  // II = -Hess(w) / W (sign: positive where the surface bends away from the
  // normal N = (n - wu t1 - wv t2) / W), the principal curvatures solve
  // II x = k I x. With I = L L^T this is the symmetric problem
  // (L^-1 II L^-T) y = k y, x = L^-T y. At a converged node wu, wv ~ 0 and
  // this reduces to the eigenvalues of -[[2a, b], [b, 2c]].
  const Jet jet = height_jet(f, u, v);
  const double wu = jet.wu, wv = jet.wv, wuu = jet.wuu, wuv = jet.wuv, wvv = jet.wvv;
  const double W = std::sqrt(1 + wu * wu + wv * wv);

  SurfaceCurvature s;
  s.normal = (f.n - wu * f.t1 - wv * f.t2) / W;
  const Vec3 ru = f.t1 + wu * f.n;
  const Vec3 rv = f.t2 + wv * f.n;

  Mat2 second;
  second << -wuu / W, -wuv / W, -wuv / W, -wvv / W;
  const double l11 = std::sqrt(1 + wu * wu);
  const double l21 = wu * wv / l11;
  const double l22 = std::sqrt(1 + wv * wv - l21 * l21);  // = W / l11 > 0
  Mat2 linv;
  linv << 1 / l11, 0, -l21 / (l11 * l22), 1 / l22;
  const Mat2 sym = linv * second * linv.transpose();

  Eigen::SelfAdjointEigenSolver<Mat2> eig;
  eig.computeDirect(sym);
  const Vec2 k = eig.eigenvalues();  // ascending
  const Mat2 x = linv.transpose() * eig.eigenvectors();
  s.kmin = k(0);
  s.kmax = k(1);
  s.dir_min = (x(0, 0) * ru + x(1, 0) * rv).normalized();
  s.dir_max = (x(0, 1) * ru + x(1, 1) * rv).normalized();
  // Deterministic orientation: (dir_min, dir_max, normal) right-handed.
  if (s.dir_min.cross(s.dir_max).dot(s.normal) < 0) s.dir_max = -s.dir_max;
  return s;
}

FitResult fit_paraboloid(const Vec3& x0, const Vec3* pts, int n, const Vec3& normal_guess,
                         const FitOptions& options, const double* weights) {
  FitResult r;
  set_placeholder(r, x0, normal_guess);

  // ---- validate, count usable points, length scale --------------------
  const double guess_len = normal_guess.allFinite() ? normal_guess.norm() : 0.0;
  if (!x0.allFinite() || !(guess_len > 0) || n < 0 || (n > 0 && pts == nullptr) ||
      !(options.max_iterations >= 1)) {
    r.status = FitStatus::kInvalidInput;
    return r;
  }
  int used = 0;
  double sum_d2 = 0;
  for (int j = 0; j < n; ++j) {
    const double w = weights ? weights[j] : 1.0;
    if (!std::isfinite(w) || w < 0 || !pts[j].allFinite()) {
      r.status = FitStatus::kInvalidInput;
      return r;
    }
    if (w > 0) {
      ++used;
      sum_d2 += (pts[j] - x0).squaredNorm();
    }
  }
  if (used < 5) {
    r.status = FitStatus::kTooFewPoints;
    return r;
  }
  // Coordinates are divided by the RMS distance h of the points, so that the
  // normal matrix and its conditioning test are independent of the mesh
  // size; the coefficients are scaled back below.
  const double h = std::sqrt(sum_d2 / used);
  if (!(h > 0) || !std::isfinite(h)) {
    r.status = FitStatus::kInvalidInput;
    return r;
  }
  const double inv_h = 1 / h;

  // ---- iterate: fit in frame (t1, t2, nrm), tilt nrm to the fit --------
  // The normal is parametrised by its tilt tau over the guess's frame,
  // nrm = normalise(n0 + tau_1 a0 + tau_2 b0), so it always stays on the
  // guess's side. The ZRD update (nrm <- nrm - d t1 - e t2, the fitted
  // surface's normal at the node) is a fixed-point map tau <- G(tau) that
  // contracts by a factor of about (h kappa)^2 / 2; Anderson mixing of depth
  // one on it cuts the iterations from ~7 to ~3 on coarse meshes.
  const Vec3 n0 = normal_guess / guess_len;
  Vec3 a0, b0;
  tangent_frame(n0, a0, b0);
  Eigen::Vector2d tau = Eigen::Vector2d::Zero();
  Eigen::Vector2d prev_res = tau, prev_g = tau;
  Vec3 nrm = n0, t1, t2;
  LocalFit fit;
  fit.origin = x0;
  bool converged = false;
  bool use_quadric = options.quadric;
  int it = 0;
  while (it < options.max_iterations) {
    ++it;
    tangent_frame(nrm, t1, t2);

    // Weighted normal equations M c = rhs of the scaled design matrix: the
    // paraboloid's five columns, and for the quadric fit the four cubic
    // ones and Z^2 (Z = the scaled height; the quadric term w = F + m w^2).
    double MQ[kQ][kMaxK] = {}, rhsQ[kQ] = {};
    double zmax = 0;
    // (K a compile-time constant: the loops unroll.)
    const auto accumulate = [&](auto columns) {
      constexpr int K = decltype(columns)::value;
      for (int j = 0; j < n; ++j) {
        const double w = weights ? weights[j] : 1.0;
        if (w <= 0) continue;
        const Vec3 q = (pts[j] - x0) * inv_h;
        const double Z = q.dot(nrm), X = q.dot(t1), Y = q.dot(t2);
        const double phi[kQ] = {X * X,     X * Y,     Y * Y,     X,         Y,
                                X * X * X, X * X * Y, X * Y * Y, Y * Y * Y, Z * Z};
        // The lower triangle only: the solvers read no other.
        for (int i = 0; i < K; ++i) {
          rhsQ[i] += w * Z * phi[i];
          for (int k = 0; k <= i; ++k) MQ[i][k] += w * phi[i] * phi[k];
        }
        zmax = std::max(zmax, std::abs(Z));
      }
    };
    if (use_quadric)
      accumulate(std::integral_constant<int, kQ>{});
    else
      accumulate(std::integral_constant<int, 5>{});
    // The quadric fit, where the points determine it and the term stays a
    // correction (|m z| <= 1/2 at every point); else the paraboloid, for
    // this and all later iterations.
    Vec5 coef;
    double m_scaled = 0;
    Eigen::Vector4d cubic_scaled = Eigen::Vector4d::Zero();
    bool quadric_solved = false;
    if (use_quadric) {
      double Mc[kQ][kMaxK], rc[kQ], y[kQ], ratio = 0;
      std::memcpy(Mc, MQ, sizeof Mc);
      std::copy(rhsQ, rhsQ + kQ, rc);
      // kappa h of the fit: the largest |eigenvalue| of [[2a, b], [b, 2c]] h.
      const auto kappa_h = [&] {
        return std::abs(y[0] + y[2]) + std::sqrt((y[0] - y[2]) * (y[0] - y[2]) + y[1] * y[1]);
      };
      if (solve_spd<kQ>(Mc, rc, y, ratio) && ratio >= options.min_rcond &&
          std::abs(y[kQ - 1]) * zmax <= 0.5 && kappa_h() <= options.quadric_max_kappa_h) {
        quadric_solved = true;
        coef << y[0], y[1], y[2], y[3], y[4];
        cubic_scaled << y[5], y[6], y[7], y[8];
        m_scaled = y[kQ - 1];
        r.rcond = ratio;
      } else {
        use_quadric = false;
      }
    }
    if (!quadric_solved) {
      // Column equilibration (unit diagonal) before the solve and the
      // condition estimate, so that the estimate measures how well the
      // points determine the surface, not the relative size of the u^2 and
      // u columns.
      double M5[kQ][kMaxK], y[5], rcond = 0;
      std::memcpy(M5, MQ, sizeof M5);
      const bool solved = solve_spd_rcond<5>(M5, rhsQ, y, rcond);
      r.rcond = rcond;
      if (!solved || !(r.rcond >= options.min_rcond)) {
        r.status = FitStatus::kIllConditioned;
        r.iterations = it;
        return r;
      }
      coef << y[0], y[1], y[2], y[3], y[4];
    }

    fit.t1 = t1;
    fit.t2 = t2;
    fit.n = nrm;
    fit.a = coef(0) * inv_h;
    fit.b = coef(1) * inv_h;
    fit.c = coef(2) * inv_h;
    fit.d = coef(3);
    fit.e = coef(4);
    fit.m = m_scaled * inv_h;
    fit.c30 = cubic_scaled(0) * inv_h * inv_h;
    fit.c21 = cubic_scaled(1) * inv_h * inv_h;
    fit.c12 = cubic_scaled(2) * inv_h * inv_h;
    fit.c03 = cubic_scaled(3) * inv_h * inv_h;
    if (std::max(std::abs(fit.d), std::abs(fit.e)) < options.slope_tol) {
      converged = true;
      break;
    }
    // ZRD update: the fitted surface's normal at the node is
    // (nrm - d t1 - e t2) / W. In tilt coordinates that is G(tau).
    const Vec3 m = nrm - fit.d * t1 - fit.e * t2;
    const double m0 = m.dot(n0);
    if (!(m0 > 0)) break;  // turned away from the guess by 90 degrees or more
    const Eigen::Vector2d g(m.dot(a0) / m0, m.dot(b0) / m0);
    const Eigen::Vector2d res = g - tau;
    Eigen::Vector2d next = g;
    if (it > 1) {
      // For a contraction by rho the mixing weight is rho / (rho - 1);
      // |weight| > 1 means rho > 1/2 or a nonlinear step: plain update.
      const Eigen::Vector2d dres = res - prev_res;
      const double dd = dres.squaredNorm();
      const double weight = dd > 0 ? res.dot(dres) / dd : 0.0;
      if (std::abs(weight) <= 1) next = g - weight * (g - prev_g);
    }
    prev_res = res;
    prev_g = g;
    tau = next;
    nrm = (n0 + tau(0) * a0 + tau(1) * b0).normalized();
  }

  // ---- geometry of the final fit at the node ---------------------------
  double sum_w = 0, sum_wr2 = 0;
  for (int j = 0; j < n; ++j) {
    const double w = weights ? weights[j] : 1.0;
    if (w <= 0) continue;
    const Vec3 q = fit.to_local(pts[j]);
    const double res = q.z() - fit_height(fit, q.x(), q.y());
    sum_w += w;
    sum_wr2 += w * res * res;
  }
  r.fit = fit;
  r.rms_residual = std::sqrt(sum_wr2 / sum_w);
  static_cast<SurfaceCurvature&>(r) = fit_curvature(fit, 0, 0);
  r.iterations = it;
  r.status = converged ? FitStatus::kOk : FitStatus::kNotConverged;
  r.quadric = use_quadric;
  return r;
}

Projection project_onto_fit(const LocalFit& f, const Vec3& p, const ProjectOptions& options) {
  // Closest point: minimise phi(u, v) = |(u, v, w(u, v)) - q|^2 / 2 over the
  // parameters, q = p in local coordinates, by Newton from (qu, qv). One
  // height jet per point tried: the jet of an accepted trial point is the
  // next iteration's (and, at the end, the point's and normal's).
  const Vec3 q = f.to_local(p);
  const double scale = q.norm();
  auto objective = [&](double u, double v, double w) {
    const double dw = w - q.z();
    return 0.5 * ((u - q.x()) * (u - q.x()) + (v - q.y()) * (v - q.y()) + dw * dw);
  };

  Projection out;
  double u = q.x(), v = q.y();
  Jet jet = height_jet(f, u, v);
  bool jet_at_uv = true;          // jet belongs to (u, v)
  bool converged = !(scale > 0);  // p at the origin: the origin itself
  int it = 0;
  while (!converged && it < options.max_iterations && std::isfinite(u) && std::isfinite(v)) {
    ++it;
    const double dw = jet.w - q.z();
    const double wu = jet.wu, wv = jet.wv, wuu = jet.wuu, wuv = jet.wuv, wvv = jet.wvv;
    const Vec2 g(u - q.x() + dw * wu, v - q.y() + dw * wv);
    Mat2 H;
    H << 1 + wu * wu + dw * wuu, wu * wv + dw * wuv,  //
        wu * wv + dw * wuv, 1 + wv * wv + dw * wvv;
    const double det = H(0, 0) * H(1, 1) - H(0, 1) * H(1, 0);
    // Not a minimum (beyond a focal point): fall back.
    if (!(H(0, 0) > 0) || !(det > 0)) break;
    // Stationary to rounding (g is computed to about eps * scale).
    if (g.norm() <= options.tol * scale) {
      converged = true;
      break;
    }
    const Vec2 step = -Vec2(H(1, 1) * g(0) - H(0, 1) * g(1), H(0, 0) * g(1) - H(1, 0) * g(0)) / det;
    if (step.norm() <= options.tol * scale) {
      u += step(0);
      v += step(1);
      jet_at_uv = false;
      converged = true;
      break;
    }
    // Backtracking (Armijo) keeps far starts from overshooting; the slack of
    // a few ulps of phi0 lets the last, tiny Newton steps through.
    const double phi0 = objective(u, v, jet.w);
    const double slope = g.dot(step);  // < 0
    const double slack = 8 * std::numeric_limits<double>::epsilon() * phi0;
    double t = 1;
    int halvings = 0;
    Jet trial = height_jet(f, u + t * step(0), v + t * step(1));
    while (objective(u + t * step(0), v + t * step(1), trial.w) > phi0 + 1e-4 * t * slope + slack &&
           halvings < 40) {
      t *= 0.5;
      ++halvings;
      trial = height_jet(f, u + t * step(0), v + t * step(1));
    }
    if (halvings == 40) break;
    u += t * step(0);
    v += t * step(1);
    jet = trial;
    if (t * step.norm() <= options.tol * scale) converged = true;
  }
  out.iterations = it;
  out.closest = converged && std::isfinite(u) && std::isfinite(v);
  if (!out.closest) {
    u = q.x();
    v = q.y();
    jet_at_uv = false;
  }
  if (!jet_at_uv) jet = height_jet(f, u, v);
  out.u = u;
  out.v = v;
  out.point = f.to_global(u, v, jet.w);
  out.normal = (f.n - jet.wu * f.t1 - jet.wv * f.t2).normalized();
  return out;
}

}  // namespace asmesh
