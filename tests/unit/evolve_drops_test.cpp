// Drops in Stokes flow through the evolve module (VALIDATION.md, BEM
// section): the velocity source of eq. (17)-(18) with normals and curvatures
// from the parabolic fits, stepped by Heun (src/evolve).
//
//  - a spherical drop at rest: node speeds O(1/N) from the fits' curvature
//    error alone (bem_solver_test.cpp checks the same with exact or
//    artificially perturbed curvatures; this is the end-to-end pipeline);
//  - relaxation of r = 1 + eps P2(cos theta) (Lamb's mode): the amplitude
//    decays as exp(-t / tau), tau = (2 lambda + 3)(19 lambda + 16) /
//    (40 (lambda + 1)) (Taylor 1932; Rallison 1984), and the volume is
//    conserved up to the discretisation error;
//  - the warm start saves drop-solver iterations.
// No restructuring here (the C API test and docs/evolve.md cover asm_step).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "core/error.hpp"
#include "core/generators.hpp"
#include "evolve/time_step.hpp"
#include "evolve/velocity_source.hpp"

using namespace asmesh;
using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {

double p2(double c) { return 0.5 * (3.0 * c * c - 1.0); }

double relaxation_time(double lam) { return (2 * lam + 3) * (19 * lam + 16) / (40 * (lam + 1)); }

SurfaceMesh p2_drop(int level, double eps) {
  return make_star(level, Vector3d::Zero(), [&](const double* d, std::size_t n, double* r) {
    for (std::size_t i = 0; i < n; ++i) r[i] = 1.0 + eps * p2(d[3 * i + 2]);
  });
}

// Least-squares amplitude a of r = c + a P2(cos theta) about the centroid,
// weighted by the node areas (a third of the adjacent triangles).
double p2_amplitude(const SurfaceMesh& m) {
  std::vector<double> w(static_cast<std::size_t>(m.vertex_slots()), 0.0);
  for (index_t f = 0; f < m.face_slots(); ++f)
    for (int k = 0; k < 3; ++k) w[m.corner(f, k)] += m.face_area(f) / 3.0;
  const Vector3d c = m.centroid(-1);
  double s11 = 0, s12 = 0, s22 = 0, b1 = 0, b2 = 0;
  for (index_t v = 0; v < m.vertex_slots(); ++v) {
    const Vector3d d = m.position(v) - c;
    const double r = d.norm(), q = p2(d.z() / r);
    s11 += w[v];
    s12 += w[v] * q;
    s22 += w[v] * q * q;
    b1 += w[v] * r;
    b2 += w[v] * r * q;
  }
  return (s11 * b2 - s12 * b1) / (s11 * s22 - s12 * s12);
}

struct Relaxation {
  double rate = 0.0;          // fitted decay rate of the P2 amplitude
  double volume_drift = 0.0;  // (V(T) - V(0)) / V(0)
  double a_end = 0.0;
};

Relaxation relax(int level, double eps, double lam, double dt, int steps) {
  SurfaceMesh m = p2_drop(level, eps);
  DropsVelocity src(Matrix3d::Zero(), 0.0, lam);
  StepOptions o;
  o.dt = dt;
  std::vector<double> warm;
  const double v0 = m.volume(-1);
  // Least-squares slope of log a(t).
  double st = 0, sy = 0, stt = 0, sty = 0;
  for (int s = 0; s <= steps; ++s) {
    if (s > 0) heun_step(m, src, (s - 1) * dt, o, &warm);
    const double t = s * dt, y = std::log(p2_amplitude(m));
    st += t;
    sy += y;
    stt += t * t;
    sty += t * y;
  }
  const double n = steps + 1;
  Relaxation r;
  r.rate = -(n * sty - st * sy) / (n * stt - st * st);
  r.volume_drift = m.volume(-1) / v0 - 1.0;
  r.a_end = p2_amplitude(m);
  return r;
}

}  // namespace

TEST(EvolveDrops, SphereAtRestHasRoundOffSpeeds) {
  // Exact: u = 0 for every lambda. The library's fits (surface_geometry(),
  // the quadric fits) are exact on a sphere, so the traction f = (2/R) n is
  // exactly uniform, and the singularity-subtracted single layer of a
  // uniform normal traction vanishes exactly on the nodes (and the double
  // layer of a rigid motion): max |u| is round-off at every N. (With the
  // paper's one-ring fits, whose curvature is second order, it was O(1/N):
  // 2.8e-4, 5.5e-5, 1.6e-5 at lambda = 1 on 162, 642, 2562 nodes,
  // docs/evolve.md.)
  for (double lam : {0.1, 1.0, 10.0}) {
    DropsVelocity src(Matrix3d::Zero(), 0.0, lam);
    for (int level = 2; level <= 4; ++level) {
      const SurfaceMesh m = make_sphere(level, 1.0, Vector3d(0.3, 0.0, -0.2));
      std::vector<double> u;
      StepOptions o;
      evaluate_velocity(m, src, 0.0, o, nullptr, u);
      double s = 0.0;
      for (std::size_t i = 0; i < u.size() / 3; ++i)
        s = std::max(s, Vector3d(u[3 * i], u[3 * i + 1], u[3 * i + 2]).norm());
      std::printf("lambda %g, %d nodes: max |u| %.2e\n", lam, m.vertex_count(), s);
      EXPECT_LT(s, 1e-12) << "lambda " << lam << " level " << level;
    }
  }
}

TEST(EvolveDrops, P2DropRelaxesAtTheSmallDeformationRate) {
  // lambda = 1: tau = 35/16; t in [0, 1], dt = 0.1, no restructuring. The
  // small-deformation rate is the eps -> 0 limit: at eps = 0.02 the decay is
  // 1.4 % slower (the O(eps) coupling of P2 with itself; static P2
  // velocities on 10242 nodes: -1.25 % at eps = 0.02, -0.57 % at 0.01), so
  // the rate is extrapolated from eps = 0.02 and 0.01 to eps = 0 before it
  // is compared. What remains is the discretisation error: with the
  // one-ring fits 6 % on 162 nodes and 1.5 % on 642 (first order in 1/N);
  // with the quadric fits +1.8e-3 and -3.2e-5 (2026-12-18).
  const double lam = 1.0, tau = relaxation_time(lam);
  double err[2];
  for (int level = 2; level <= 3; ++level) {
    const Relaxation r2 = relax(level, 0.02, lam, 0.1, 10);
    const Relaxation r1 = relax(level, 0.01, lam, 0.1, 10);
    const double rate0 = 2.0 * r1.rate - r2.rate;
    err[level - 2] = rate0 * tau - 1.0;
    std::printf(
        "level %d: decay rate %.5f (eps 0.02), %.5f (0.01), %.5f (eps -> 0; exact %.5f, "
        "rel. error %+.2e), volume drift %.1e\n",
        level, r2.rate, r1.rate, rate0, 1.0 / tau, err[level - 2], r2.volume_drift);
    EXPECT_LT(std::abs(r2.volume_drift), 2e-5);
  }
  EXPECT_LT(std::abs(err[0]), 3e-3);
  EXPECT_LT(std::abs(err[1]), 3e-4);
}

TEST(EvolveDrops, WarmStartSavesIterations) {
  // lambda = 10 (iterative): the second step started from the first's
  // velocities needs fewer operator applications than a cold start.
  SurfaceMesh m = p2_drop(2, 0.05);
  DropsVelocity src(Matrix3d::Zero(), 0.0, 10.0);
  StepOptions o;
  o.dt = 0.1;
  std::vector<double> warm;
  heun_step(m, src, 0.0, o, &warm);
  SurfaceMesh cold = m;
  const StepResult w = heun_step(m, src, o.dt, o, &warm);
  const StepResult c = heun_step(cold, src, o.dt, o, nullptr);
  std::printf("lambda 10, second step: %ld iterations warm, %ld cold\n", w.iterations,
              c.iterations);
  EXPECT_LT(w.iterations, c.iterations);
  EXPECT_LE(w.residual, o.bem_tolerance);
}

TEST(EvolveDrops, DropsSourceArguments) {
  const auto status = [](auto&& f) {
    try {
      f();
    } catch (const Error& e) {
      return e.status();
    }
    return ASM_OK;
  };
  const Matrix3d none = Matrix3d::Zero();
  EXPECT_EQ(status([&] { DropsVelocity(none, 0.0, 0.0); }), ASM_E_INVALID_ARGUMENT);
  EXPECT_EQ(status([&] { DropsVelocity(none, 0.0, -1.0); }), ASM_E_INVALID_ARGUMENT);
  EXPECT_EQ(status([&] { DropsVelocity(none, std::nan(""), 1.0); }), ASM_E_INVALID_ARGUMENT);
  EXPECT_EQ(status([&] { DropsVelocity(Matrix3d::Identity(), 0.1, 1.0); }),
            ASM_E_INVALID_ARGUMENT);  // compressible imposed flow
  Matrix3d shear = Matrix3d::Zero();
  shear(0, 1) = 1.0;
  EXPECT_EQ(status([&] { DropsVelocity(shear, 0.1, 1.0); }), ASM_OK);
  // The drop solver's cap surfaces as ASM_E_NOT_CONVERGED.
  SurfaceMesh m = p2_drop(2, 0.05);
  const SurfaceMesh m0 = m;
  DropsVelocity src(none, 0.0, 10.0);
  StepOptions o;
  o.dt = 0.1;
  o.bem_max_iterations = 1;
  o.bem_tolerance = 1e-12;
  EXPECT_EQ(status([&] { heun_step(m, src, 0.0, o); }), ASM_E_NOT_CONVERGED);
  EXPECT_EQ(m.positions(), m0.positions());
}

TEST(EvolveDrops, FluxCorrectionConservesVolume) {
  // The exact equations conserve the volume (VALIDATION.md). A 1.25 : 0.8 : 1
  // ellipsoid relaxing (162 nodes, no restructuring, t in [0, 1]): at
  // lambda = 0.01 the double layer's O(1/N) net flux changes the volume,
  // and the flux correction removes it, leaving the lambda-independent part
  // (the polyhedron against the quadrature, also O(1/N)), which is what
  // lambda = 1 shows (there the single layer's flux vanishes exactly and the
  // correction changes nothing). Measured with the one-ring fits: 1.58e-3
  // uncorrected, 4.7e-4 corrected, 4.2e-4 at lambda = 1; with the quadric
  // fits 8.5e-4, 4.7e-4, and the lambda = 1 value printed.
  auto drift = [](double lam, bool corrected) {
    SurfaceMesh m = make_ellipsoid(2, Vector3d(1.25, 0.8, 1.0), Vector3d::Zero());
    const double v0 = m.volume(-1);
    DropsVelocity src(Matrix3d::Zero(), 0.0, lam, corrected);
    StepOptions o;
    o.dt = 0.1;
    std::vector<double> warm;
    for (int s = 0; s < 10; ++s) heun_step(m, src, s * o.dt, o, &warm);
    return m.volume(-1) / v0 - 1.0;
  };
  const double raw = drift(0.01, false), fixed = drift(0.01, true), base = drift(1.0, true);
  std::printf(
      "ellipsoid relaxation, volume drift over t = 1: lambda 0.01 %.2e uncorrected, %.2e "
      "corrected; lambda 1 %.2e\n",
      raw, fixed, base);
  // The correction removes (nearly all of) what lambda adds to the drift.
  EXPECT_GT(std::abs(raw - base), 2e-4);
  EXPECT_LT(std::abs(fixed - base), 0.2 * std::abs(raw - base));
  EXPECT_LT(std::abs(fixed), 6e-4);
}
