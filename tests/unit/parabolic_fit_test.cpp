// Local paraboloid fit (src/geometry/parabolic_fit): exactness on quadrics,
// the sign convention, invariances, degenerate input, and projection.
// Item: VALIDATION.md "Curvature from a one-ring paraboloid ..." (the mesh
// measurements are in vertex_geometry_test.cpp).
#include "geometry/parabolic_fit.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace asmesh {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
constexpr double kPi = 3.14159265358979323846;

// A fixed, non-trivial rotation (columns: the frame e1, e2, e3 of the test).
Matrix3d test_rotation(double angle = 0.7, Vector3d axis = Vector3d(1, 2, 3)) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

// Planar sample positions around the origin: a ring of m at radius h and,
// optionally, a second ring of m2 at radius 2h, each with its own phase.
std::vector<Eigen::Vector2d> sample_uv(int m, double h, double phase, int m2 = 0) {
  std::vector<Eigen::Vector2d> uv;
  for (int k = 0; k < m; ++k) {
    const double t = phase + 2 * kPi * k / m;
    uv.emplace_back(h * std::cos(t), h * std::sin(t));
  }
  for (int k = 0; k < m2; ++k) {
    const double t = 0.3 + phase + 2 * kPi * k / m2;
    uv.emplace_back(2 * h * std::cos(t), 2 * h * std::sin(t));
  }
  return uv;
}

// Points of the graph w = a u^2 + b uv + c v^2 over the frame R, origin x0.
std::vector<Vector3d> paraboloid_points(const Matrix3d& R, const Vector3d& x0, double a, double b,
                                        double c, const std::vector<Eigen::Vector2d>& uv) {
  std::vector<Vector3d> p;
  for (const auto& q : uv) {
    const double w = a * q.x() * q.x() + b * q.x() * q.y() + c * q.y() * q.y();
    p.push_back(x0 + R * Vector3d(q.x(), q.y(), w));
  }
  return p;
}

bool finite_geometry(const FitResult& r) {
  return r.normal.allFinite() && std::abs(r.normal.norm() - 1) < 1e-12 && std::isfinite(r.kmin) &&
         std::isfinite(r.kmax) && r.dir_min.allFinite() && r.dir_max.allFinite() &&
         std::isfinite(r.rcond) && std::isfinite(r.rms_residual);
}

// Angle between two unit directions up to sign.
double axis_angle(const Vector3d& a, const Vector3d& b) {
  const Vector3d ua = a.normalized(), ub = b.normalized();
  return std::atan2(ua.cross(ub).norm(), std::abs(ua.dot(ub)));
}

TEST(ParabolicFit, RecoversParaboloidExactlyWithExactNormal) {
  // Height data of a quadric without linear terms are reproduced exactly:
  // one solve, d = e = 0, curvatures = eigenvalues of -[[2a, b], [b, 2c]].
  const Matrix3d R = test_rotation();
  const Vector3d x0(0.3, -1.2, 2.0);
  const double a = -0.8, b = 0.5, c = -2.1;
  const auto pts = paraboloid_points(R, x0, a, b, c, sample_uv(6, 0.1, 0.2, 6));
  const FitResult r = fit_paraboloid(x0, pts.data(), static_cast<int>(pts.size()), R.col(2));
  ASSERT_EQ(r.status, FitStatus::kOk) << to_string(r.status);
  EXPECT_EQ(r.iterations, 1);
  EXPECT_LT((r.normal - R.col(2)).norm(), 1e-13);
  EXPECT_LT(r.rms_residual, 1e-15);

  Eigen::Matrix2d hess;
  hess << 2 * a, b, b, 2 * c;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(-hess);
  EXPECT_NEAR(r.kmin, eig.eigenvalues()(0), 1e-11);
  EXPECT_NEAR(r.kmax, eig.eigenvalues()(1), 1e-11);
  const Vector3d dmin = R.topLeftCorner<3, 2>() * eig.eigenvectors().col(0);
  const Vector3d dmax = R.topLeftCorner<3, 2>() * eig.eigenvectors().col(1);
  EXPECT_LT(axis_angle(r.dir_min, dmin), 1e-10);
  EXPECT_LT(axis_angle(r.dir_max, dmax), 1e-10);
  EXPECT_NEAR(r.dir_min.dot(r.dir_max), 0, 1e-14);
  EXPECT_GT(r.dir_min.cross(r.dir_max).dot(r.normal), 0.999999);

  // The fit passes through the data.
  for (const auto& p : pts) {
    const Vector3d q = r.fit.to_local(p);
    EXPECT_NEAR(fit_height(r.fit, q.x(), q.y()), q.z(), 1e-14);
    EXPECT_LT((fit_point(r.fit, q.x(), q.y()) - p).norm(), 1e-14);
  }
}

TEST(ParabolicFit, SphereCurvatureSignAndClosedForm) {
  // A regular ring at polar angle phi on a sphere of radius R, fitted at the
  // pole: by symmetry d = e = b = 0 and a = c = -(1 - cos phi) / (R sin^2 phi),
  // so kmin = kmax = 2 / (R (1 + cos phi)) exactly. Positive with the outward
  // normal (bends away from it), negative with the inward one.
  const double Rad = 2.5, phi = 0.12;
  const Matrix3d Q = test_rotation(1.1, Vector3d(-1, 0.5, 0.2));
  const Vector3d centre(1, 2, 3);
  const Vector3d x0 = centre + Rad * Q.col(2);
  std::vector<Vector3d> pts;
  for (int k = 0; k < 6; ++k) {
    const double t = 0.4 + 2 * kPi * k / 6;
    pts.push_back(centre + Rad * Q *
                               Vector3d(std::sin(phi) * std::cos(t), std::sin(phi) * std::sin(t),
                                        std::cos(phi)));
  }
  const double kexact = 2 / (Rad * (1 + std::cos(phi)));
  // A tilted guess: the iteration finds the pole normal.
  const Vector3d guess = (Q.col(2) + 0.2 * Q.col(0)).normalized();
  const FitResult out = fit_paraboloid(x0, pts.data(), 6, guess);
  ASSERT_EQ(out.status, FitStatus::kOk);
  EXPECT_LE(out.iterations, 5);
  EXPECT_LT((out.normal - Q.col(2)).norm(), 1e-12);
  EXPECT_NEAR(out.kmin, kexact, 1e-12);
  EXPECT_NEAR(out.kmax, kexact, 1e-12);
  EXPECT_NEAR(out.curvature_sum(), 2 * kexact, 1e-12);
  EXPECT_NEAR(out.gaussian_curvature(), kexact * kexact, 1e-12);

  const FitResult in = fit_paraboloid(x0, pts.data(), 6, -guess);
  ASSERT_EQ(in.status, FitStatus::kOk);
  EXPECT_LT((in.normal + Q.col(2)).norm(), 1e-12);
  EXPECT_NEAR(in.kmin, -kexact, 1e-12);
  EXPECT_NEAR(in.kmax, -kexact, 1e-12);
}

TEST(ParabolicFit, CylinderAndSaddleDirections) {
  // Cylinder of radius R about e1, sampled over a regular 7-ring of radius h
  // in its tangent plane: w = -v^2 / (2R) - v^4 / (8 R^3) - ... On the ring
  // v^4 = h^2 (7 v^2 - u^2) / 8 + (harmonic 4, orthogonal to the basis), so
  // the fit has a = h^2 / (64 R^3): kmin = -2a = -h^2 / (32 R^3) + O(h^4 / R^5),
  // and kmax errs by O(h^2 / R^2) relative. The axis stays a principal
  // direction up to the aliasing of the v^6 term into the slope.
  const double Rad = 0.7, h = 0.05;
  const Matrix3d Q = test_rotation();
  std::vector<Vector3d> pts;
  for (const auto& q : sample_uv(7, h, 0.1))
    pts.push_back(Q * Vector3d(q.x(), q.y(), std::sqrt(Rad * Rad - q.y() * q.y()) - Rad));
  const FitResult cyl = fit_paraboloid(Vector3d::Zero(), pts.data(), 7, Q.col(2));
  ASSERT_EQ(cyl.status, FitStatus::kOk);
  EXPECT_LT(axis_angle(cyl.dir_min, Q.col(0)), 1e-8);
  EXPECT_LT(axis_angle(cyl.dir_max, Q.col(1)), 1e-8);
  const double kmin_exact = -h * h / (32 * Rad * Rad * Rad);
  EXPECT_NEAR(cyl.kmin, kmin_exact, 1e-2 * std::abs(kmin_exact));
  EXPECT_NEAR(cyl.kmax * Rad, 1, 2e-3);

  // Saddle w = (u^2 - v^2) / 2: bends towards n along u (k = -1), away along v.
  const auto sp = paraboloid_points(Q, Vector3d::Zero(), 0.5, 0, -0.5, sample_uv(5, 0.2, 0.0));
  const FitResult sad = fit_paraboloid(Vector3d::Zero(), sp.data(), 5, Q.col(2));
  ASSERT_EQ(sad.status, FitStatus::kOk);
  EXPECT_NEAR(sad.kmin, -1, 1e-12);
  EXPECT_NEAR(sad.kmax, 1, 1e-12);
  EXPECT_NEAR(sad.curvature_sum(), 0, 1e-12);
  EXPECT_LT(axis_angle(sad.dir_min, Q.col(0)), 1e-10);
  EXPECT_LT(axis_angle(sad.dir_max, Q.col(1)), 1e-10);
}

// A generic scattered patch of an ellipsoid-like surface, for invariance tests.
std::vector<Vector3d> scattered_patch(int count, double h, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> U(-1, 1);
  std::vector<Vector3d> p;
  for (int k = 0; k < count; ++k) {
    const double t = 2 * kPi * k / count + 0.3 * U(gen);
    const double r = h * (1 + 0.3 * U(gen));
    const double u = r * std::cos(t), v = r * std::sin(t);
    p.emplace_back(u, v,
                   -0.6 * u * u + 0.2 * u * v - 1.3 * v * v + 0.4 * u * u * v + 0.1 * v * v * v);
  }
  return p;
}

TEST(ParabolicFit, InvariantUnderRotationAndScale) {
  const auto base = scattered_patch(7, 0.15, 7);
  const Vector3d guess = Vector3d(0.1, -0.05, 1).normalized();
  const FitResult ref = fit_paraboloid(Vector3d::Zero(), base.data(), 7, guess);
  ASSERT_EQ(ref.status, FitStatus::kOk);
  EXPECT_GT(ref.rms_residual, 0);

  // The condition estimate is a 1-norm one, so it depends on the tangent
  // frame; but not on the scale.
  const Matrix3d Q = test_rotation(2.0, Vector3d(0.3, -1, 0.4));
  const Vector3d shift(5, -7, 11);
  double rcond_rotated = 0;
  for (double s : {1.0, 1e-6, 1e6}) {
    std::vector<Vector3d> p;
    for (const auto& x : base) p.push_back(shift * s + s * (Q * x));
    const FitResult r = fit_paraboloid(shift * s, p.data(), 7, Q * guess);
    ASSERT_EQ(r.status, FitStatus::kOk) << "scale " << s;
    EXPECT_NEAR(r.kmin * s, ref.kmin, 1e-9 * std::abs(ref.kmin)) << "scale " << s;
    EXPECT_NEAR(r.kmax * s, ref.kmax, 1e-9 * std::abs(ref.kmax)) << "scale " << s;
    EXPECT_LT((r.normal - Q * ref.normal).norm(), 1e-9) << "scale " << s;
    EXPECT_LT(axis_angle(r.dir_min, Q * ref.dir_min), 1e-8);
    if (s == 1.0) rcond_rotated = r.rcond;
    EXPECT_NEAR(r.rcond, rcond_rotated, 1e-9 * rcond_rotated) << "scale " << s;
  }
}

TEST(ParabolicFit, IteratedNormalIndependentOfGuess) {
  // The converged normal is a property of the points, not of the guess.
  const auto pts = scattered_patch(8, 0.2, 3);
  const FitResult ref = fit_paraboloid(Vector3d::Zero(), pts.data(), 8, Vector3d::UnitZ());
  ASSERT_EQ(ref.status, FitStatus::kOk);
  for (double tilt : {0.1, 0.4, 0.8}) {
    const Vector3d guess(std::sin(tilt), 0.3 * std::sin(tilt), std::cos(tilt));
    const FitResult r = fit_paraboloid(Vector3d::Zero(), pts.data(), 8, guess);
    ASSERT_EQ(r.status, FitStatus::kOk) << tilt;
    EXPECT_LE(r.iterations, 8) << tilt;
    EXPECT_LT((r.normal - ref.normal).norm(), 1e-9) << tilt;
    EXPECT_NEAR(r.kmin, ref.kmin, 1e-8) << tilt;
    EXPECT_NEAR(r.kmax, ref.kmax, 1e-8) << tilt;
    EXPECT_LT(std::max(std::abs(r.fit.d), std::abs(r.fit.e)), FitOptions{}.slope_tol);
  }
}

TEST(ParabolicFit, Weights) {
  const auto pts = scattered_patch(9, 0.15, 11);
  const Vector3d guess = Vector3d::UnitZ();
  const FitResult ref = fit_paraboloid(Vector3d::Zero(), pts.data(), 9, guess);
  ASSERT_EQ(ref.status, FitStatus::kOk);

  // A zero-weight outlier is ignored exactly.
  auto with_outlier = pts;
  with_outlier.emplace_back(0.1, 0.1, 5.0);
  std::vector<double> w(with_outlier.size(), 1.0);
  w.back() = 0;
  const FitResult r0 =
      fit_paraboloid(Vector3d::Zero(), with_outlier.data(), 10, guess, {}, w.data());
  ASSERT_EQ(r0.status, FitStatus::kOk);
  EXPECT_EQ(r0.kmin, ref.kmin);
  EXPECT_EQ(r0.kmax, ref.kmax);
  EXPECT_EQ(r0.normal, ref.normal);

  // Uniform weights change nothing; non-uniform ones change the fit of
  // non-quadric data but still reproduce quadric data exactly.
  std::vector<double> w3(9, 3.0), wr(9);
  for (int k = 0; k < 9; ++k) wr[k] = 0.2 + 0.1 * k;
  const FitResult r3 = fit_paraboloid(Vector3d::Zero(), pts.data(), 9, guess, {}, w3.data());
  EXPECT_NEAR(r3.kmin, ref.kmin, 1e-12);
  EXPECT_NEAR(r3.kmax, ref.kmax, 1e-12);
  const FitResult rr = fit_paraboloid(Vector3d::Zero(), pts.data(), 9, guess, {}, wr.data());
  ASSERT_EQ(rr.status, FitStatus::kOk);
  EXPECT_GT(std::abs(rr.kmax - ref.kmax), 1e-8);

  const Matrix3d R = test_rotation();
  const auto quad = paraboloid_points(R, Vector3d::Zero(), -0.4, 0.3, -1.0, sample_uv(9, 0.2, 0.5));
  const FitResult rq = fit_paraboloid(Vector3d::Zero(), quad.data(), 9, R.col(2), {}, wr.data());
  ASSERT_EQ(rq.status, FitStatus::kOk);
  EXPECT_EQ(rq.iterations, 1);
  Eigen::Matrix2d hess;
  hess << -0.8, 0.3, 0.3, -2.0;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(-hess);
  EXPECT_NEAR(rq.kmin, eig.eigenvalues()(0), 1e-11);
  EXPECT_NEAR(rq.kmax, eig.eigenvalues()(1), 1e-11);
}

TEST(ParabolicFit, DegenerateInputGivesStatusNeverNaN) {
  const Vector3d x0 = Vector3d::Zero();
  const Vector3d nz = Vector3d::UnitZ();
  auto pts = scattered_patch(6, 0.1, 5);
  const double nan = std::numeric_limits<double>::quiet_NaN();

  auto expect = [&](const FitResult& r, FitStatus s, const char* what) {
    EXPECT_EQ(r.status, s) << what << ": " << to_string(r.status);
    EXPECT_TRUE(finite_geometry(r)) << what;
    EXPECT_FALSE(r.ok()) << what;
  };

  expect(fit_paraboloid(x0, pts.data(), 4, nz), FitStatus::kTooFewPoints, "4 points");
  expect(fit_paraboloid(x0, nullptr, 0, nz), FitStatus::kTooFewPoints, "no points");
  std::vector<double> w(6, 1.0);
  w[2] = 0;
  w[4] = 0;
  expect(fit_paraboloid(x0, pts.data(), 6, nz, {}, w.data()), FitStatus::kTooFewPoints,
         "4 positive weights");
  w[2] = -1;
  expect(fit_paraboloid(x0, pts.data(), 6, nz, {}, w.data()), FitStatus::kInvalidInput,
         "negative weight");
  expect(fit_paraboloid(x0, pts.data(), 6, Vector3d::Zero()), FitStatus::kInvalidInput,
         "zero guess");
  expect(fit_paraboloid(x0, pts.data(), 6, Vector3d(nan, 0, 1)), FitStatus::kInvalidInput,
         "NaN guess");
  expect(fit_paraboloid(Vector3d(nan, 0, 0), pts.data(), 6, nz), FitStatus::kInvalidInput,
         "NaN node");
  auto bad = pts;
  bad[3].y() = std::numeric_limits<double>::infinity();
  expect(fit_paraboloid(x0, bad.data(), 6, nz), FitStatus::kInvalidInput, "inf point");
  std::vector<Vector3d> same(6, x0);
  expect(fit_paraboloid(x0, same.data(), 6, nz), FitStatus::kInvalidInput, "points at x0");

  // Collinear neighbours (a ridge line seen from one side).
  std::vector<Vector3d> line;
  for (int k = -3; k <= 3; ++k)
    if (k != 0) line.emplace_back(0.1 * k, 0.05 * k, 0.01 * k * k);
  expect(fit_paraboloid(x0, line.data(), 6, nz), FitStatus::kIllConditioned, "collinear");

  // Six points on a circle through the node: u^2 + v^2 - 2 r u vanishes on
  // all of them, so the 5 coefficients are not determined.
  std::vector<Vector3d> conic;
  for (int k = 1; k <= 6; ++k) {
    const double t = 2 * kPi * k / 7;
    conic.emplace_back(0.1 + 0.1 * std::cos(t + kPi), 0.1 * std::sin(t + kPi), 0.0);
  }
  expect(fit_paraboloid(x0, conic.data(), 6, nz), FitStatus::kIllConditioned, "conic");

  // Nearly on that conic: a status set by FitOptions::min_rcond.
  auto near_conic = conic;
  for (int k = 0; k < 6; ++k)
    near_conic[k] += 1e-3 * (k % 2 ? 0.1 : -0.1) * (near_conic[k] - Vector3d(0.1, 0, 0));
  const FitResult nc = fit_paraboloid(x0, near_conic.data(), 6, nz);
  expect(nc, FitStatus::kIllConditioned, "near conic");
  EXPECT_GT(nc.rcond, 0);
  FitOptions lax;
  lax.min_rcond = 0.1 * nc.rcond;
  EXPECT_EQ(fit_paraboloid(x0, near_conic.data(), 6, nz, lax).status, FitStatus::kOk);

  // A guess in the tangent plane: the points project onto a line.
  const auto sph = paraboloid_points(Matrix3d::Identity(), x0, -0.5, 0, -0.5, sample_uv(6, 0.1, 0));
  expect(fit_paraboloid(x0, sph.data(), 6, Vector3d::UnitX()), FitStatus::kIllConditioned,
         "tangent guess");
}

TEST(ParabolicFit, IterationCapReportsNotConverged) {
  const auto pts = scattered_patch(7, 0.2, 9);
  FitOptions opt;
  opt.max_iterations = 1;
  const FitResult r =
      fit_paraboloid(Vector3d::Zero(), pts.data(), 7, Vector3d(0.3, 0.1, 1).normalized(), opt);
  EXPECT_EQ(r.status, FitStatus::kNotConverged);
  EXPECT_EQ(r.iterations, 1);
  EXPECT_TRUE(finite_geometry(r));
  EXPECT_GT(std::abs(r.fit.d) + std::abs(r.fit.e), 1e-3);
  // The geometry is that of the (untilted) fit: its normal is the fit's.
  EXPECT_LT((r.normal - fit_curvature(r.fit, 0, 0).normal).norm(), 1e-15);
  opt.max_iterations = 0;
  EXPECT_EQ(fit_paraboloid(Vector3d::Zero(), pts.data(), 7, Vector3d::UnitZ(), opt).status,
            FitStatus::kInvalidInput);
}

TEST(ParabolicFit, CurvatureAwayFromOriginIncludesMetric) {
  // fit_curvature at (u, v) is the exact curvature of the paraboloid there.
  // Check against the circular paraboloid w = -u^2 / (2 R) - v^2 / (2 R),
  // whose principal curvatures at radius r are k_meridian = (1/R) / s^3 and
  // k_parallel = (1/R) / s with s = sqrt(1 + r^2 / R^2).
  LocalFit f;
  const double Rad = 1.5;
  f.a = f.c = -1 / (2 * Rad);
  for (double r : {0.0, 0.3, 1.0, 2.0}) {
    const SurfaceCurvature k = fit_curvature(f, r * std::cos(0.3), r * std::sin(0.3));
    const double s = std::sqrt(1 + r * r / (Rad * Rad));
    EXPECT_NEAR(k.kmin, 1 / (Rad * s * s * s), 1e-14) << r;
    EXPECT_NEAR(k.kmax, 1 / (Rad * s), 1e-14) << r;
    EXPECT_NEAR(k.normal.norm(), 1, 1e-15);
    if (r > 0) {
      EXPECT_LT(axis_angle(k.dir_min, Vector3d(std::cos(0.3), std::sin(0.3), -r / Rad)), 1e-12);
    }
  }
}

// ---------------------------------------------------------------- projection

TEST(ProjectOntoFit, RecoversFootOfNormal) {
  const Matrix3d R = test_rotation();
  LocalFit f;
  f.origin = Vector3d(1, -2, 0.5);
  f.t1 = R.col(0);
  f.t2 = R.col(1);
  f.n = R.col(2);
  f.a = -0.7;
  f.b = 0.4;
  f.c = -1.6;
  f.d = 0.05;
  f.e = -0.02;
  for (double u0 : {-0.3, 0.0, 0.2}) {
    for (double v0 : {-0.25, 0.1}) {
      const SurfaceCurvature k = fit_curvature(f, u0, v0);
      const Vector3d foot = fit_point(f, u0, v0);
      // Within the focal distance on either side the foot is the closest point.
      for (double s : {-0.2, -0.01, 0.0, 0.05, 1.0}) {
        const Projection pr = project_onto_fit(f, foot + s * k.normal);
        EXPECT_TRUE(pr.closest) << u0 << " " << v0 << " " << s;
        EXPECT_LT((pr.point - foot).norm(), 1e-12) << u0 << " " << v0 << " " << s;
        EXPECT_LT((pr.normal - k.normal).norm(), 1e-11);
        EXPECT_NEAR(pr.u, u0, 1e-12);
        EXPECT_NEAR(pr.v, v0, 1e-12);
        EXPECT_LE(pr.iterations, 10);
      }
    }
  }
}

TEST(ProjectOntoFit, FarPointIsStationaryAndFallbackIsVertical) {
  LocalFit f;
  f.a = 0.3;
  f.b = -0.2;
  f.c = 0.1;
  // Far on the convex side: Newton with backtracking reaches a stationary
  // point of the distance (p - point parallel to the normal).
  const Vector3d p(5, -3, -2);
  const Projection pr = project_onto_fit(f, p);
  ASSERT_TRUE(pr.closest);
  EXPECT_LT((p - pr.point).normalized().cross(pr.normal).norm(), 1e-10);
  EXPECT_NEAR(pr.point.z(), fit_height(f, pr.u, pr.v), 1e-14);
  // And it is closer than the vertical projection.
  EXPECT_LT((p - pr.point).norm(), (p - fit_point(f, p.x(), p.y())).norm());

  // Beyond the focal point of a cup w = u^2 + v^2 the closest points form a
  // circle and the Hessian at the start is indefinite: vertical fallback.
  LocalFit cup;
  cup.a = cup.c = 1;
  const Projection fb = project_onto_fit(cup, Vector3d(0, 0, 10));
  EXPECT_FALSE(fb.closest);
  EXPECT_LT(fb.point.norm(), 1e-15);
  EXPECT_EQ(fb.normal, Vector3d::UnitZ());

  // The origin projects onto itself.
  const Projection o = project_onto_fit(f, Vector3d::Zero());
  EXPECT_TRUE(o.closest);
  EXPECT_EQ(o.point, Vector3d::Zero());
}

TEST(ProjectOntoFit, DisplacedPointOffSphere) {
  // Fit at the pole of a sphere from a 6-ring (spacing h), then project
  // points displaced radially off the sphere at angular distance psi ~ h/2:
  // the radius of the projection errs by O(h^2 psi^2 / R) (fit truncation),
  // far below the displacement itself.
  const double Rad = 1.0, phi = 0.15;
  std::vector<Vector3d> pts;
  for (int k = 0; k < 6; ++k) {
    const double t = 2 * kPi * k / 6;
    pts.emplace_back(std::sin(phi) * std::cos(t), std::sin(phi) * std::sin(t), std::cos(phi));
  }
  const Vector3d x0 = Vector3d::UnitZ();
  const FitResult r = fit_paraboloid(x0, pts.data(), 6, Vector3d(0.05, 0, 1));
  ASSERT_EQ(r.status, FitStatus::kOk);
  double worst = 0;
  for (double psi : {0.02, 0.05, 0.075}) {
    for (double delta : {-0.01, 0.01}) {
      const Vector3d dirn(std::sin(psi) * std::cos(1.0), std::sin(psi) * std::sin(1.0),
                          std::cos(psi));
      const Projection pr = project_onto_fit(r.fit, (Rad + delta) * dirn);
      ASSERT_TRUE(pr.closest);
      worst = std::max(worst, std::abs(pr.point.norm() - Rad));
      // The projection is (nearly) radial.
      EXPECT_LT(pr.point.normalized().cross(dirn).norm(), 1e-4);
    }
  }
  EXPECT_LT(worst, 2e-5);
}

}  // namespace
}  // namespace asmesh

namespace asmesh {
namespace {

// FitOptions::quadric. At the pole of a spheroid x^2/A^2 + y^2/A^2 +
// (z + C)^2/C^2 = 1 the surface is exactly w = F - w^2 / (2C) with F =
// -(C / 2A^2)(u^2 + v^2): the fit recovers kappa = C / A^2 and m = -1/(2C)
// to round-off from two rings, in a rotated frame and from a tilted guess,
// where the paraboloid's curvature is off by O((kappa r)^2).
TEST(QuadricFit, ExactAtTheTipOfAProlateSpheroid) {
  const double A = 0.5, C = 2.0, kappa = C / (A * A);  // the tip of a 1:1:4 drop
  const Matrix3d R = test_rotation();
  const Vector3d x0(0.3, -0.2, 0.1);
  std::vector<Vector3d> pts;
  for (const Eigen::Vector2d& uv : sample_uv(6, 0.02, 0.2, 12)) {
    const double r2 = uv.squaredNorm();
    // The cap at the origin of the spheroid centred at -C n (outward normal +n).
    const double z = -(C - C * std::sqrt(1 - r2 / (A * A)));
    pts.push_back(x0 + R * Vector3d(uv.x(), uv.y(), z));
  }
  const Vector3d n = R.col(2);
  FitOptions o;
  o.quadric = true;
  const FitResult q =
      fit_paraboloid(x0, pts.data(), static_cast<int>(pts.size()), n + 0.05 * R.col(0), o);
  ASSERT_TRUE(q.ok()) << to_string(q.status);
  EXPECT_TRUE(q.quadric);
  EXPECT_NEAR(q.kmin, kappa, 1e-9 * kappa);
  EXPECT_NEAR(q.kmax, kappa, 1e-9 * kappa);
  EXPECT_NEAR(q.fit.m, -1 / (2 * C), 1e-8);
  EXPECT_LT((q.normal - n).norm(), 1e-10);
  const FitResult p = fit_paraboloid(x0, pts.data(), static_cast<int>(pts.size()), n);
  ASSERT_TRUE(p.ok());
  EXPECT_FALSE(p.quadric);
  EXPECT_GT(std::abs(p.kmax - kappa), 1e-3 * kappa);  // what the term corrects
  // The fitted surface is the spheroid: a point off it projects onto it.
  const Vector3d off = x0 + R * Vector3d(0.02, -0.01, 0.01);
  const Projection pr = project_onto_fit(q.fit, off);
  ASSERT_TRUE(pr.closest);
  const Vector3d l = R.transpose() * (pr.point - x0);
  EXPECT_NEAR((l.x() * l.x() + l.y() * l.y()) / (A * A) + (l.z() + C) * (l.z() + C) / (C * C), 1,
              1e-12);
}

// Where the points do not determine m the fit is the paraboloid: a plane
// (the z^2 column vanishes) and a single ring on a sphere (z^2 is a
// multiple of u^2 + v^2 there).
TEST(QuadricFit, FallsBackToTheParaboloid) {
  FitOptions o;
  o.quadric = true;
  std::vector<Vector3d> plane;
  for (const Eigen::Vector2d& uv : sample_uv(6, 0.1, 0.1, 12))
    plane.emplace_back(uv.x(), uv.y(), 0);
  const FitResult f = fit_paraboloid(Vector3d::Zero(), plane.data(), 18, Vector3d::UnitZ(), o);
  ASSERT_TRUE(f.ok());
  EXPECT_FALSE(f.quadric);
  EXPECT_EQ(f.fit.m, 0.0);
  EXPECT_NEAR(f.kmax, 0, 1e-12);
  std::vector<Vector3d> ring;
  for (const Eigen::Vector2d& uv : sample_uv(6, 0.2, 0.3))
    ring.emplace_back(uv.x(), uv.y(), 1 - std::sqrt(1 - uv.squaredNorm()));
  const FitResult s = fit_paraboloid(Vector3d::Zero(), ring.data(), 6, Vector3d::UnitZ(), o);
  ASSERT_TRUE(s.ok());
  EXPECT_FALSE(s.quadric);
  EXPECT_EQ(s.fit.m, 0.0);
}

}  // namespace
}  // namespace asmesh
