// Tests of the velocity solve of eq. (17) (src/bem/velocity_solver): the
// exact P2 solution for several viscosity ratios, a drop at rest, linear
// flows, the deflated iteration at extreme lambda, several drops, warm
// starts, thread-count independence. VALIDATION.md, BEM section.
#include <gtest/gtest.h>
#include <omp.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstring>
#include <random>

#include "bem/stokes_operator.hpp"
#include "bem/surface_data.hpp"
#include "bem/velocity_solver.hpp"
#include "core/error.hpp"
#include "core/generators.hpp"

using namespace asmesh;
using Eigen::Vector3d;

namespace {

// Node data of a sphere mesh with the exact outward normals, weights
// rescaled to the exact area, and a curvature field kappa(unit direction).
template <class Kappa>
BemSurfaceData sphere_data(int level, double r, const Vector3d& c, Kappa kappa) {
  SurfaceMesh m = make_sphere(level, r, c);
  const std::size_t nv = static_cast<std::size_t>(m.vertex_slots());
  std::vector<double> nrm(3 * nv), k(nv);
  for (std::size_t v = 0; v < nv; ++v) {
    const Vector3d d = (m.position(static_cast<index_t>(v)) - c).normalized();
    for (int a = 0; a < 3; ++a) nrm[3 * v + a] = d[a];
    k[v] = kappa(d);
  }
  BemDataOptions o;
  o.surface_area = {4.0 * M_PI * r * r};
  return make_bem_surface_data(m, nrm.data(), k.data(), o);
}

// Ellipsoid with semi-axes (a, b, c) at the origin, exact normals and
// curvature sums (kmin + kmax = h^3 (a^2 + b^2 + c^2 - |x|^2) / (a b c)^2,
// h = 1/|(x/a^2, y/b^2, z/c^2)|), weights rescaled by the area estimate.
BemSurfaceData ellipsoid_data(int level, const Vector3d& ax) {
  SurfaceMesh m = make_ellipsoid(level, ax, Vector3d::Zero());
  const std::size_t nv = static_cast<std::size_t>(m.vertex_slots());
  std::vector<double> nrm(3 * nv), k(nv);
  const Vector3d ax2 = ax.cwiseProduct(ax);
  for (std::size_t v = 0; v < nv; ++v) {
    const Vector3d& p = m.position(static_cast<index_t>(v));
    const Vector3d g = p.cwiseQuotient(ax2);
    const double h = 1.0 / g.norm();
    for (int q = 0; q < 3; ++q) nrm[3 * v + q] = g[q] * h;
    k[v] = h * h * h * (ax2.sum() - p.squaredNorm()) / ax2.prod();
  }
  return make_bem_surface_data(m, nrm.data(), k.data());
}

BemSurfaceData concat(const BemSurfaceData& a, const BemSurfaceData& b) {
  BemSurfaceData d = a;
  const std::int32_t off = a.surface_count();
  auto app = [](std::vector<double>& x, const std::vector<double>& y) {
    x.insert(x.end(), y.begin(), y.end());
  };
  app(d.x, b.x), app(d.y, b.y), app(d.z, b.z), app(d.nx, b.nx), app(d.ny, b.ny), app(d.nz, b.nz),
      app(d.w, b.w), app(d.kappa, b.kappa);
  for (std::int32_t s : b.surface) d.surface.push_back(s + off);
  d.vertex.insert(d.vertex.end(), b.size(), -1);
  d.index_surfaces();
  return d;
}

double p2(double c) { return 0.5 * (3 * c * c - 1); }

// Exact surface velocity of a unit sphere (centre c) with traction jump
// P2(cos theta) n, theta from the z axis (VALIDATION.md).
Vector3d p2_exact(const Vector3d& x, const Vector3d& c, double lam) {
  const Vector3d e = (x - c).normalized();
  const double ct = e.z(), st = std::sqrt(std::max(0.0, 1 - ct * ct));
  const double den = (2 * lam + 3) * (19 * lam + 16);
  const double ur = -10 * (lam + 1) / den * p2(ct);
  const double uth = -(3 * lam + 2) / den * (-3 * ct * st);  // dP2/dtheta = -3 c s
  const Vector3d eth =
      st > 1e-12 ? Vector3d(ct * e.x() / st, ct * e.y() / st, -st) : Vector3d::Zero();
  return ur * e + uth * eth;
}

Vector3d at(const NodeVectors& u, std::size_t i) { return Vector3d(u.x[i], u.y[i], u.z[i]); }
Vector3d pos(const BemSurfaceData& d, std::size_t i) { return Vector3d(d.x[i], d.y[i], d.z[i]); }

// max_i |u_i - exact(x_i)| / max_i |exact(x_i)| over nodes [b, e)
template <class Exact>
double max_rel_error(const BemSurfaceData& d, const NodeVectors& u, Exact exact, std::size_t b = 0,
                     std::size_t e = SIZE_MAX) {
  double err = 0, s = 0;
  for (std::size_t i = b; i < std::min(e, d.size()); ++i) {
    const Vector3d ue = exact(pos(d, i));
    err = std::max(err, (at(u, i) - ue).norm());
    s = std::max(s, ue.norm());
  }
  return err / s;
}

double max_norm(const NodeVectors& u) {
  double m = 0;
  for (std::size_t i = 0; i < u.size(); ++i) m = std::max(m, at(u, i).norm());
  return m;
}

BemSolveParams params(double lam, BemIteration it = BemIteration::kGmres) {
  BemSolveParams p;
  p.lambda = lam;
  p.iteration = it;
  return p;
}

const auto kP2 = [](const Vector3d& x) { return p2(x.z()); };

}  // namespace

// VALIDATION.md: exact P2 surface velocity, lambda = 1 (single layer only)
// and lambda = 0.1, 3, 10 (second-kind solve), 162 / 642 / 2562 nodes.
// Measured (rescaled weights): lambda 1: 3.93e-3 1.22e-3 3.71e-4; 0.1:
// 4.35e-3 1.35e-3 3.96e-4; 3: 3.62e-3 1.12e-3 3.49e-4; 10: 3.45e-3 1.07e-3
// 3.37e-4 -- order 0.85 in 1/N (h^1.7) over this range.
TEST(BemSolver, P2ExactSolutionAtFirstOrderInOneOverN) {
  for (double lam : {1.0, 0.1, 3.0, 10.0}) {
    double e[3], n[3];
    for (int l = 2; l <= 4; ++l) {
      DirectStokesOperator op(sphere_data(l, 1.0, Vector3d::Zero(), kP2));
      NodeVectors u;
      const BemSolveResult r = solve_bem_velocity(op, params(lam), u);
      EXPECT_LE(r.residual, 1e-10);
      if (lam == 1.0) {
        EXPECT_EQ(r.iterations, 0);
      }
      e[l - 2] = max_rel_error(
          op.data(), u, [&](const Vector3d& x) { return p2_exact(x, Vector3d::Zero(), lam); });
      n[l - 2] = static_cast<double>(op.data().size());
    }
    EXPECT_LT(e[0], 4.6e-3) << "lambda " << lam;
    EXPECT_LT(e[1], 1.45e-3) << "lambda " << lam;
    EXPECT_LT(e[2], 4.3e-4) << "lambda " << lam;
    const double order = std::log(e[0] / e[2]) / std::log(n[2] / n[0]);
    EXPECT_GT(order, 0.8) << "lambda " << lam;
    EXPECT_LT(order, 1.2) << "lambda " << lam;
  }
}

// Sec. 4.1.1: with the rigid-body and expansion modes purged the iteration
// converges for extreme viscosity ratios, both Picard (the paper's) and
// GMRES, to the exact answer.
TEST(BemSolver, DeflatedIterationConvergesForExtremeLambda) {
  for (double lam : {0.01, 100.0}) {
    for (BemIteration it : {BemIteration::kPicard, BemIteration::kGmres}) {
      DirectStokesOperator op(sphere_data(3, 1.0, Vector3d::Zero(), kP2));
      NodeVectors u;
      const BemSolveResult r = solve_bem_velocity(op, params(lam, it), u);
      EXPECT_LE(r.iterations, it == BemIteration::kPicard ? 20 : 12) << lam;
      const double e = max_rel_error(
          op.data(), u, [&](const Vector3d& x) { return p2_exact(x, Vector3d::Zero(), lam); });
      EXPECT_LT(e, 1.45e-3) << "lambda " << lam;
    }
  }
}

// Why the modes are purged: on an ellipsoid in a flow with rotation, with a
// traction field that excites every mode, the plain Picard iteration
// converges like |k|^n with |k| = 0.98 and hits the cap; the deflated one
// converges quickly, and GMRES agrees with it.
TEST(BemSolver, UndeflatedPicardStallsAtExtremeLambda) {
  DirectStokesOperator op(ellipsoid_data(2, Vector3d(1.3, 1.0, 0.8)));
  for (double lam : {0.01, 100.0}) {
    BemSolveParams p = params(lam, BemIteration::kPicard);
    p.ca = 0.2;
    p.flow = LinearFlow::shear();
    p.flow.u0 = Vector3d(0.1, 0.0, -0.2);
    NodeVectors u, ug;
    const BemSolveResult r = solve_bem_velocity(op, p, u);
    EXPECT_LE(r.iterations, 60) << lam;
    p.iteration = BemIteration::kGmres;
    const BemSolveResult rg = solve_bem_velocity(op, p, ug);
    EXPECT_LE(rg.iterations, 30) << lam;
    double diff = 0;
    for (std::size_t i = 0; i < u.size(); ++i) diff = std::max(diff, (at(u, i) - at(ug, i)).norm());
    EXPECT_LT(diff, 1e-8 * max_norm(u)) << lam;
    p.iteration = BemIteration::kPicard;
    p.deflate = false;
    p.max_iterations = 60;
    try {
      solve_bem_velocity(op, p, u);
      ADD_FAILURE() << "undeflated Picard converged at lambda " << lam;
    } catch (const Error& e) {
      EXPECT_EQ(e.status(), ASM_E_NOT_CONVERGED) << e.what();
    }
  }
}

// VALIDATION.md: a spherical drop at rest (f = 2n) has zero velocity for
// every lambda: round-off with exact normals and curvatures.
TEST(BemSolver, SphereAtRestHasZeroVelocity) {
  for (double lam : {0.1, 1.0, 5.0}) {
    DirectStokesOperator op(
        sphere_data(3, 1.0, Vector3d(0.2, 0, 0), [](const Vector3d&) { return 2.0; }));
    NodeVectors u;
    solve_bem_velocity(op, params(lam), u);
    EXPECT_LT(max_norm(u), 1e-14) << "lambda " << lam;
  }
}

// ... and O(1/N) with curvatures that carry an O(h^2) error: kappa = 2 +
// h^2 g(x) with a smooth g, h the local mean edge length.
TEST(BemSolver, SphereAtRestWithPerturbedCurvatureIsFirstOrder) {
  for (double lam : {0.3, 1.0, 4.0}) {
    double e[3];
    for (int l = 2; l <= 4; ++l) {
      SurfaceMesh m = make_sphere(l, 1.0, Vector3d::Zero());
      const std::size_t nv = static_cast<std::size_t>(m.vertex_slots());
      std::vector<double> nrm(3 * nv), k(nv);
      for (index_t v = 0; v < m.vertex_slots(); ++v) {
        const Vector3d x = m.position(v);
        double h = 0;
        int cnt = 0;
        m.for_each_outgoing(v, [&](index_t he) {
          h += (m.position(m.to(he)) - x).norm();
          ++cnt;
        });
        h /= cnt;
        for (int q = 0; q < 3; ++q) nrm[3 * v + q] = x[q];
        k[v] = 2.0 + h * h * (std::sin(3 * x.x()) * std::cos(2 * x.y()) + x.z() * x.z());
      }
      BemDataOptions o;
      o.surface_area = {4 * M_PI};
      DirectStokesOperator op(make_bem_surface_data(m, nrm.data(), k.data(), o));
      NodeVectors u;
      solve_bem_velocity(op, params(lam), u);
      e[l - 2] = max_norm(u);
    }
    // measured at lambda = 0.3: 2.2e-2, 5.6e-3, 1.4e-3
    EXPECT_LT(e[0], 3e-2) << lam;
    EXPECT_GT(e[0] / e[1], 3.0) << lam;
    EXPECT_GT(e[1] / e[2], 3.0) << lam;
  }
}

// lambda = 1, zero traction: the velocity is Ca u_inf exactly (eq. 17 has
// no double layer).
TEST(BemSolver, LinearFlowsAtLambdaOne) {
  DirectStokesOperator op(
      sphere_data(2, 1.0, Vector3d(0.5, -0.3, 0.2), [](const Vector3d&) { return 0.0; }));
  for (const LinearFlow& f :
       {LinearFlow::shear(), LinearFlow::axisymmetric_strain(), LinearFlow::planar_extension()}) {
    BemSolveParams p = params(1.0);
    p.ca = 0.3;
    p.flow = f;
    NodeVectors u;
    solve_bem_velocity(op, p, u);
    for (std::size_t i = 0; i < u.size(); ++i)
      EXPECT_LT((at(u, i) - 0.3 * f(pos(op.data(), i))).norm(), 1e-15);
  }
  BemSolveParams p = params(1.0);
  NodeVectors u;
  solve_bem_velocity(op, p, u);  // no flow, no traction
  EXPECT_EQ(max_norm(u), 0.0);
}

// Any lambda: a drop in a rigid-body flow (translation + rotation) moves
// with it, u = Ca u_inf (the rigid-body part restored after deflation, here
// amplified by (lambda + 1)/2 from the explicit part).
TEST(BemSolver, RigidBodyFlowIsFollowedForAnyLambda) {
  DirectStokesOperator op(
      sphere_data(3, 1.0, Vector3d(0.3, 0, -0.2), [](const Vector3d&) { return 2.0; }));
  LinearFlow f;
  f.u0 = Vector3d(0.2, -0.1, 0.4);
  f.grad << 0, -0.5, 0.3, 0.5, 0, -0.1, -0.3, 0.1, 0;  // antisymmetric: rotation
  for (double lam : {0.05, 3.0, 100.0}) {
    BemSolveParams p = params(lam);
    p.ca = 0.7;
    p.flow = f;
    NodeVectors u;
    solve_bem_velocity(op, p, u);
    const double e =
        max_rel_error(op.data(), u, [&](const Vector3d& x) -> Vector3d { return 0.7 * f(x); });
    // Rigid motions are exact eigenvectors of the discrete double layer (the
    // subtracted integrand has r.(omega x r) = 0), so this is round-off.
    EXPECT_LT(e, 1e-12) << "lambda " << lam;
  }
}

// Taylor (1932) small-deformation theory: on a spherical drop in a linear
// strain E x, u.n = 5 Ca/(2 lambda + 3) x.E.x (the forcing that balances
// the relaxation rate omega_2 at the steady shape of VALIDATION.md).
TEST(BemSolver, NormalVelocityInStrainMatchesTaylor) {
  DirectStokesOperator op(
      sphere_data(3, 1.0, Vector3d::Zero(), [](const Vector3d&) { return 2.0; }));
  for (const LinearFlow& f :
       {LinearFlow::axisymmetric_strain(), LinearFlow::planar_extension(), LinearFlow::shear()}) {
    const Eigen::Matrix3d e = 0.5 * (f.grad + f.grad.transpose());
    for (double lam : {0.1, 1.0, 6.0}) {
      BemSolveParams p = params(lam);
      p.ca = 0.25;
      p.flow = f;
      NodeVectors u;
      solve_bem_velocity(op, p, u);
      double err = 0, scale = 0;
      for (std::size_t i = 0; i < u.size(); ++i) {
        const Vector3d x = pos(op.data(), i);
        const double exact = 5 * 0.25 / (2 * lam + 3) * x.dot(e * x);
        err = std::max(err, std::abs(at(u, i).dot(x) - exact));
        scale = std::max(scale, std::abs(exact));
      }
      EXPECT_LT(err / scale, 2e-3) << "lambda " << lam;
    }
  }
}

// Two drops far apart behave like isolated ones up to their interaction,
// which decays like the stresslet of the P2 traction, 1/d^2; the solution is
// mirror-symmetric for a symmetric pair, and independent of node order.
TEST(BemSolver, TwoSeparatedDropsAndTheOwnSurfaceSubtraction) {
  const double lam = 3.0;
  const int level = 3;
  DirectStokesOperator iso(sphere_data(level, 1.0, Vector3d::Zero(), kP2));
  NodeVectors ui;
  solve_bem_velocity(iso, params(lam), ui);
  const std::size_t n = iso.data().size();
  double dev[2];
  const double dist[2] = {8.0, 16.0};
  for (int t = 0; t < 2; ++t) {
    const double h = dist[t] / 2;
    BemSurfaceData a = sphere_data(level, 1.0, Vector3d(0, 0, -h), kP2);
    BemSurfaceData b = sphere_data(level, 1.0, Vector3d(0, 0, h), kP2);
    DirectStokesOperator op(concat(a, b));
    NodeVectors u;
    solve_bem_velocity(op, params(lam), u);
    dev[t] = 0;
    for (std::size_t i = 0; i < n; ++i) {
      // isolated node i sits at node i of a (shifted) and node n + i of b.
      dev[t] = std::max({dev[t], (at(u, i) - at(ui, i)).norm(), (at(u, n + i) - at(ui, i)).norm()});
      // mirror symmetry z -> -z: the icosphere is symmetric, node i of b at
      // (x, y, h + z) mirrors the node of a at (x, y, -h - z).
    }
    double sym = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const Vector3d xb = pos(op.data(), n + i);
      const Vector3d mirror(xb.x(), xb.y(), -xb.z());
      std::size_t j = 0;
      double best = 1e300;
      for (std::size_t k = 0; k < n; ++k) {
        const double dd = (pos(op.data(), k) - mirror).squaredNorm();
        if (dd < best) best = dd, j = k;
      }
      ASSERT_LT(best, 1e-20);
      sym = std::max(sym, (at(u, n + i) - Vector3d(u.x[j], u.y[j], -u.z[j])).norm());
    }
    EXPECT_LT(sym, 1e-12);
    // Order independence: b first, then a.
    DirectStokesOperator op2(concat(b, a));
    NodeVectors u2;
    solve_bem_velocity(op2, params(lam), u2);
    double perm = 0;
    for (std::size_t i = 0; i < n; ++i)
      perm = std::max({perm, (at(u2, i) - at(u, n + i)).norm(), (at(u2, n + i) - at(u, i)).norm()});
    EXPECT_LT(perm, 1e-12);
  }
  const double umax = max_norm(ui);
  EXPECT_LT(dev[0], 0.05 * umax);
  EXPECT_GT(dev[0] / dev[1], 3.0);  // 1/d^2: 4
  EXPECT_LT(dev[0] / dev[1], 5.0);
}

// Warm start from the converged velocity: done in one or two applications;
// a tight cap gives ASM_E_NOT_CONVERGED; bad parameters are rejected.
TEST(BemSolver, WarmStartCapsAndErrors) {
  DirectStokesOperator op(ellipsoid_data(2, Vector3d(1.2, 1.0, 0.9)));
  BemSolveParams p = params(5.0);
  p.ca = 0.1;
  p.flow = LinearFlow::shear();
  NodeVectors u;
  const BemSolveResult cold = solve_bem_velocity(op, p, u);
  EXPECT_GT(cold.iterations, 3);
  for (BemIteration it : {BemIteration::kGmres, BemIteration::kPicard}) {
    p.iteration = it;
    p.warm_start = true;
    p.tolerance = 1e-9;
    NodeVectors w = u;
    const BemSolveResult warm = solve_bem_velocity(op, p, w);
    EXPECT_LE(warm.iterations, 2);
    for (std::size_t i = 0; i < u.size(); ++i) EXPECT_LT((at(w, i) - at(u, i)).norm(), 1e-8);
  }
  p = params(5.0);
  p.ca = 0.1;
  p.flow = LinearFlow::shear();
  p.tolerance = 1e-14;
  p.max_iterations = 3;
  try {
    solve_bem_velocity(op, p, u);
    ADD_FAILURE() << "no ASM_E_NOT_CONVERGED";
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), ASM_E_NOT_CONVERGED);
  }
  for (double bad : {0.0, -1.0, std::nan(""), HUGE_VAL}) {
    p = params(bad);
    try {
      solve_bem_velocity(op, p, u);
      ADD_FAILURE() << "accepted lambda " << bad;
    } catch (const Error& e) {
      EXPECT_EQ(e.status(), ASM_E_INVALID_ARGUMENT);
    }
  }
  p = params(2.0);
  p.tolerance = 0;
  EXPECT_THROW(solve_bem_velocity(op, p, u), Error);
  p = params(2.0);
  p.warm_start = true;
  NodeVectors wrong(3);
  EXPECT_THROW(solve_bem_velocity(op, p, wrong), Error);
}

// The whole solve is bit-identical for 1, 2 and 3 threads.
TEST(BemSolver, ThreadCountDoesNotChangeABit) {
  DirectStokesOperator op(
      concat(sphere_data(3, 1.0, Vector3d::Zero(), kP2),
             sphere_data(2, 0.8, Vector3d(2.5, 0.3, 0), [](const Vector3d&) { return 2.5; })));
  const int saved = omp_get_max_threads();
  NodeVectors u[3];
  for (int k = 0; k < 3; ++k) {
    omp_set_num_threads(k + 1);
    BemSolveParams p = params(3.0);
    p.ca = 0.2;
    p.flow = LinearFlow::shear();
    solve_bem_velocity(op, p, u[k]);
  }
  omp_set_num_threads(saved);
  const std::size_t bytes = u[0].size() * sizeof(double);
  for (int k = 1; k < 3; ++k) {
    EXPECT_EQ(std::memcmp(u[0].x.data(), u[k].x.data(), bytes), 0);
    EXPECT_EQ(std::memcmp(u[0].y.data(), u[k].y.data(), bytes), 0);
    EXPECT_EQ(std::memcmp(u[0].z.data(), u[k].z.data(), bytes), 0);
  }
}

// The deflation projectors: P reproduces rigid motions and is idempotent; Q
// picks the normal flux.
TEST(BemSolver, DeflationProjectors) {
  const BemSurfaceData d =
      concat(ellipsoid_data(2, Vector3d(1.3, 1, 0.7)),
             sphere_data(2, 0.5, Vector3d(3, 0, 0), [](const Vector3d&) { return 4.0; }));
  NodeVectors rigid(d.size()), out, out2;
  for (std::size_t i = 0; i < d.size(); ++i) {
    const Vector3d x = pos(d, i);
    const Vector3d v = i < static_cast<std::size_t>(d.surface_begin[1])
                           ? Vector3d(1, 2, 3) + Vector3d(0.3, -0.2, 0.5).cross(x)
                           : Vector3d(-1, 0, 0.5) + Vector3d(0, 0, 1).cross(x);
    rigid.x[i] = v.x(), rigid.y[i] = v.y(), rigid.z[i] = v.z();
  }
  rigid_projection(d, rigid, out);
  for (std::size_t i = 0; i < d.size(); ++i) EXPECT_LT((at(out, i) - at(rigid, i)).norm(), 1e-12);
  NodeVectors nrm(d.size());
  for (std::size_t i = 0; i < d.size(); ++i)
    nrm.x[i] = d.nx[i], nrm.y[i] = d.ny[i], nrm.z[i] = d.nz[i];
  normal_projection(d, nrm, out);
  for (std::size_t i = 0; i < d.size(); ++i) EXPECT_LT((at(out, i) - at(nrm, i)).norm(), 1e-12);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> un(-1, 1);
  NodeVectors r(d.size());
  for (std::size_t i = 0; i < d.size(); ++i) r.x[i] = un(rng), r.y[i] = un(rng), r.z[i] = un(rng);
  rigid_projection(d, r, out);
  rigid_projection(d, out, out2);
  for (std::size_t i = 0; i < d.size(); ++i) EXPECT_LT((at(out, i) - at(out2, i)).norm(), 1e-12);
}
