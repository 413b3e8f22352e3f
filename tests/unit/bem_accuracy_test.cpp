// Accuracy tables of docs/bem.md: the exact P2 problem (VALIDATION.md, BEM
// section) on icospheres of 162 ... 10242 nodes, all viscosity ratios and
// weight rules, with iteration counts. Too slow for CI (the 10242-node
// solves take ~1 min on 2 cores), hence DISABLED_; run with
//
//   ./build/tests/bem_accuracy_test --gtest_also_run_disabled_tests
//
// The CI-sized checks of the same quantities are in bem_solver_test.cpp.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "bem/stokes_operator.hpp"
#include "bem/surface_data.hpp"
#include "bem/velocity_solver.hpp"
#include "core/generators.hpp"

using namespace asmesh;
using Eigen::Vector3d;

namespace {

double p2(double c) { return 0.5 * (3 * c * c - 1); }

enum class Weights { kExactArea, kEstimatedArea, kThirdArea };

BemSurfaceData p2_sphere(int level, Weights rule) {
  SurfaceMesh m = make_sphere(level, 1.0, Vector3d::Zero());
  const std::size_t nv = static_cast<std::size_t>(m.vertex_slots());
  std::vector<double> nrm(3 * nv), k(nv), two(nv, 2.0);
  for (std::size_t v = 0; v < nv; ++v) {
    const Vector3d d = m.position(static_cast<index_t>(v)).normalized();
    for (int a = 0; a < 3; ++a) nrm[3 * v + a] = d[a];
    k[v] = p2(d.z());
  }
  BemDataOptions o;
  if (rule == Weights::kThirdArea) o.weights = BemWeightRule::kThirdArea;
  if (rule == Weights::kExactArea) o.surface_area = {4 * M_PI};
  // The P2 "curvature" is a traction field here: estimate the area with the
  // sphere's own curvature 2.
  if (rule == Weights::kEstimatedArea) o.surface_area = estimate_surface_areas(m, two.data());
  return make_bem_surface_data(m, nrm.data(), k.data(), o);
}

double p2_error(const BemSurfaceData& d, const NodeVectors& u, double lam) {
  double err = 0, scale = 0;
  for (std::size_t i = 0; i < d.size(); ++i) {
    const Vector3d e(d.x[i], d.y[i], d.z[i]);
    const double ct = e.z(), st = std::sqrt(std::max(0.0, 1 - ct * ct));
    const double den = (2 * lam + 3) * (19 * lam + 16);
    const Vector3d eth =
        st > 1e-12 ? Vector3d(ct * e.x() / st, ct * e.y() / st, -st) : Vector3d::Zero();
    const Vector3d exact =
        -10 * (lam + 1) / den * p2(ct) * e + (3 * lam + 2) / den * 3 * ct * st * eth;
    err = std::max(err, (Vector3d(u.x[i], u.y[i], u.z[i]) - exact).norm());
    scale = std::max(scale, exact.norm());
  }
  return err / scale;
}

}  // namespace

TEST(BemAccuracy, DISABLED_P2Table) {
  const double lambdas[] = {1.0, 0.01, 0.1, 3.0, 10.0, 100.0};
  std::printf("\nmax relative error, exact P2 problem, weights rescaled to the exact area\n\n");
  std::printf(
      "| lambda | N = 162 | 642 | 2562 | 10242 | order (642-10242) | GMRES / Picard its (2562) "
      "|\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  for (double lam : lambdas) {
    double e[4], n[4];
    int its[2] = {0, 0};
    for (int l = 2; l <= 5; ++l) {
      DirectStokesOperator op(p2_sphere(l, Weights::kExactArea));
      BemSolveParams p;
      p.lambda = lam;
      NodeVectors u;
      const BemSolveResult r = solve_bem_velocity(op, p, u);
      e[l - 2] = p2_error(op.data(), u, lam);
      n[l - 2] = static_cast<double>(op.data().size());
      if (l == 4) {
        its[0] = r.iterations;
        p.iteration = BemIteration::kPicard;
        its[1] = solve_bem_velocity(op, p, u).iterations;
      }
    }
    std::printf("| %g | %.2e | %.2e | %.2e | %.2e | %.2f | %d / %d |\n", lam, e[0], e[1], e[2],
                e[3], std::log(e[1] / e[3]) / std::log(n[3] / n[1]), its[0], its[1]);
  }
  std::printf("\nweight rules at lambda = 1 and lambda = 3 (max relative error)\n\n");
  std::printf("| weights | lambda | N = 162 | 642 | 2562 | 10242 |\n|---|---|---|---|---|---|\n");
  const char* names[] = {"rescaled, exact area", "rescaled, estimate_surface_areas",
                         "1/3 triangle areas"};
  for (int w = 0; w < 3; ++w)
    for (double lam : {1.0, 3.0}) {
      std::printf("| %s | %g |", names[w], lam);
      for (int l = 2; l <= 5; ++l) {
        DirectStokesOperator op(p2_sphere(l, static_cast<Weights>(w)));
        BemSolveParams p;
        p.lambda = lam;
        NodeVectors u;
        solve_bem_velocity(op, p, u);
        std::printf(" %.2e |", p2_error(op.data(), u, lam));
      }
      std::printf("\n");
    }
}
