// The drop velocities with the library's own normals and curvatures on a
// surface far from a sphere: a 2 : 0.75 : 0.667 ellipsoid (volume of the
// unit sphere; tip curvatures 3.6 and 4.5, like a drop near the critical
// capillary number in shear), lambda = 1, no imposed flow (capillary
// relaxation: u = -S (kappa n), eq. 17-18), meshed by asm_restructure at
// alpha 0.2 and 0.1 with the nodes then put back on the exact surface.
//
// Independent reference: the same integral with the exact normals and
// curvatures (closed forms of the ellipsoid) on a 40962-node mesh of it,
// summed here at each test node with the node's exact curvature subtracted.
// The sphere tests of bem_solver_test.cpp cannot show what this does: on a
// sphere the quadric fits are exact, so the fits' error never entered.
//
// What it asserts (docs/bem.md, "Measured accuracy", table 3):
//   - the normal velocity error with the fitted geometry is second order in
//     the edge length (rms falls by > 3x when alpha halves; first order
//     would give 2x) and below 1.3x its measured level;
//   - so is the quadrature's own error (exact geometry on the same nodes);
//   - the mean error at the tips, the part that resists or helps elongation,
//     is below 1.3x its measured level.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "bem/stokes_operator.hpp"
#include "bem/surface_data.hpp"
#include "bem/velocity_solver.hpp"
#include "core/generators.hpp"
#include "core/params.hpp"
#include "geometry/vertex_geometry.hpp"
#include "remesh/restructure.hpp"

using namespace asmesh;
using Eigen::Vector3d;

namespace {

const Vector3d kAxes(2.0, 0.75, 2.0 / 3.0);

Vector3d level_gradient(const Vector3d& x) { return x.cwiseQuotient(kAxes.cwiseProduct(kAxes)); }
Vector3d exact_normal(const Vector3d& x) { return level_gradient(x).normalized(); }
// kmin + kmax of the ellipsoid (docs/geometry.md gives the closed form).
double exact_kappa(const Vector3d& x) {
  const double a2 = kAxes.x() * kAxes.x(), b2 = kAxes.y() * kAxes.y(), c2 = kAxes.z() * kAxes.z();
  const double g = level_gradient(x).norm();
  return (a2 + b2 + c2 - x.squaredNorm()) / (a2 * b2 * c2 * g * g * g);
}

// Newton on the level set x.A^-2.x = 1 along its gradient.
void put_on_surface(SurfaceMesh& m) {
  for (index_t v = 0; v < m.vertex_slots(); ++v) {
    if (m.vertex_deleted(v)) continue;
    Vector3d x = m.position(v);
    for (int it = 0; it < 40; ++it) {
      const Vector3d g = 2 * level_gradient(x);
      const double f = x.dot(level_gradient(x)) - 1;
      x -= f / g.squaredNorm() * g;
    }
    m.set_position(v, x);
  }
}

BemSurfaceData exact_data(const SurfaceMesh& m) {
  const std::size_t n = static_cast<std::size_t>(m.vertex_slots());
  std::vector<double> nrm(3 * n, 0.0), k(n, 0.0);
  for (index_t v = 0; v < m.vertex_slots(); ++v) {
    if (m.vertex_deleted(v)) continue;
    const Vector3d& p = m.position(v);
    const Vector3d q = exact_normal(p);
    for (int a = 0; a < 3; ++a) nrm[3 * static_cast<std::size_t>(v) + a] = q[a];
    k[static_cast<std::size_t>(v)] = exact_kappa(p);
  }
  return make_bem_surface_data(m, nrm.data(), k.data());
}

BemSurfaceData fitted_data(const SurfaceMesh& m) {
  const VertexGeometry g = compute_vertex_geometry(m, surface_geometry());
  const std::size_t n = static_cast<std::size_t>(m.vertex_slots());
  std::vector<double> nrm(3 * n, 0.0), k(n, 0.0);
  for (index_t v = 0; v < m.vertex_slots(); ++v) {
    if (m.vertex_deleted(v)) continue;
    for (int a = 0; a < 3; ++a) nrm[3 * static_cast<std::size_t>(v) + a] = g.normal[v][a];
    k[static_cast<std::size_t>(v)] = g.curvature_sum(v);
  }
  return make_bem_surface_data(m, nrm.data(), k.data());
}

// -S (kappa n) at a point x of the surface, from the reference nodes, with
// the exact curvature at x subtracted (a coincident node contributes 0).
Vector3d reference_velocity(const BemSurfaceData& r, const Vector3d& x) {
  const double kx = exact_kappa(x);
  double ux = 0, uy = 0, uz = 0;
  for (std::size_t j = 0; j < r.size(); ++j) {
    const double dx = r.x[j] - x.x(), dy = r.y[j] - x.y(), dz = r.z[j] - x.z();
    const double r2 = dx * dx + dy * dy + dz * dz;
    if (r2 < 1e-24) continue;
    const double ir = 1.0 / std::sqrt(r2), ir3 = ir * ir * ir;
    const double f = r.w[j] * (r.kappa[j] - kx);
    const double rn = dx * r.nx[j] + dy * r.ny[j] + dz * r.nz[j];
    ux += f * (r.nx[j] * ir + dx * rn * ir3);
    uy += f * (r.ny[j] * ir + dy * rn * ir3);
    uz += f * (r.nz[j] * ir + dz * rn * ir3);
  }
  return -kStokesletFactor * Vector3d(ux, uy, uz);
}

struct Errors {
  double rms = 0, max = 0, tip_mean = 0;  // relative to max |u_ref . n|
  std::size_t nodes = 0;
};

Errors normal_velocity_errors(const BemSurfaceData& d, const std::vector<Vector3d>& u_ref) {
  BemSolveParams p;
  p.lambda = 1.0;
  NodeVectors u;
  solve_bem_velocity(DirectStokesOperator(d), p, u);
  double scale = 0, sum2 = 0, tip = 0;
  int tips = 0;
  Errors e;
  e.nodes = d.size();
  for (std::size_t i = 0; i < d.size(); ++i) {
    const Vector3d x(d.x[i], d.y[i], d.z[i]), n = exact_normal(x);
    const double err = Vector3d(u.x[i], u.y[i], u.z[i]).dot(n) - u_ref[i].dot(n);
    scale = std::max(scale, std::abs(u_ref[i].dot(n)));
    sum2 += err * err;
    e.max = std::max(e.max, std::abs(err));
    if (std::abs(x.x()) > 0.9 * kAxes.x()) {
      tip += err;
      ++tips;
    }
  }
  e.rms = std::sqrt(sum2 / static_cast<double>(d.size())) / scale;
  e.max /= scale;
  e.tip_mean = tip / std::max(tips, 1) / scale;
  return e;
}

}  // namespace

TEST(BemFittedGeometry, ElongatedEllipsoidIsSecondOrderWithTheLibraryFits) {
  const bool verbose = std::getenv("ASMESH_TEST_VERBOSE") != nullptr;
  SurfaceMesh fine = make_ellipsoid(6, kAxes, Vector3d::Zero());
  put_on_surface(fine);
  const BemSurfaceData ref = exact_data(fine);

  // The reference sum is the solver's own discretisation: on the reference
  // mesh it must give the solver's velocities (a check of the normalisation,
  // at a few nodes).
  {
    BemSolveParams p;
    NodeVectors u;
    solve_bem_velocity(DirectStokesOperator(ref), p, u);
    for (std::size_t i = 0; i < ref.size(); i += 4099) {
      const Vector3d ur = reference_velocity(ref, Vector3d(ref.x[i], ref.y[i], ref.z[i]));
      EXPECT_NEAR((ur - Vector3d(u.x[i], u.y[i], u.z[i])).norm(), 0.0, 1e-12) << "node " << i;
    }
  }

  // Errors depend on the mesh realisation (by up to 1.5x at one alpha), so
  // each alpha is averaged over three meshes, restructured from icospheres
  // of levels 3, 4 and 5.
  Errors exact[2], fitted[2];
  const double alphas[2] = {0.2, 0.1};
  for (int k = 0; k < 2; ++k) {
    for (int level = 3; level <= 5; ++level) {
      SurfaceMesh m = make_ellipsoid(level, kAxes, Vector3d::Zero());
      Params prm;
      prm.set(ASM_PARAM_ALPHA, alphas[k], ASM_PARAM_TYPE_DOUBLE);
      restructure(m, prm);
      put_on_surface(m);
      const BemSurfaceData de = exact_data(m), df = fitted_data(m);
      ASSERT_EQ(de.size(), df.size());
      std::vector<Vector3d> u_ref(de.size());
      for (std::size_t i = 0; i < de.size(); ++i)
        u_ref[i] = reference_velocity(ref, Vector3d(de.x[i], de.y[i], de.z[i]));
      const Errors e = normal_velocity_errors(de, u_ref), f = normal_velocity_errors(df, u_ref);
      if (verbose)
        std::printf(
            "alpha %.2f from level %d, N %zu | exact geometry: rms %.3e max %.3e tip "
            "mean %+.2e | fitted: rms %.3e max %.3e tip mean %+.2e\n",
            alphas[k], level, de.size(), e.rms, e.max, e.tip_mean, f.rms, f.max, f.tip_mean);
      exact[k].rms += e.rms / 3;
      exact[k].tip_mean += e.tip_mean / 3;
      exact[k].max = std::max(exact[k].max, e.max);
      fitted[k].rms += f.rms / 3;
      fitted[k].tip_mean += f.tip_mean / 3;
      fitted[k].max = std::max(fitted[k].max, f.max);
    }
    if (verbose)
      std::printf(
          "alpha %.2f mean | exact geometry: rms %.3e tip mean %+.2e | fitted: rms %.3e "
          "tip mean %+.2e (max of the three %.3e)\n",
          alphas[k], exact[k].rms, exact[k].tip_mean, fitted[k].rms, fitted[k].tip_mean,
          fitted[k].max);
  }
  // Measured (Release, 2026-12-22; means of the three meshes): exact
  // geometry rms 6.95e-4 -> 1.92e-4 (3.6x), fitted 3.14e-3 -> 7.21e-4
  // (4.4x), fitted tip mean -3.6e-3 -> -8.2e-4, fitted max 2.57e-3 at 0.1.
  EXPECT_GT(exact[0].rms / exact[1].rms, 3.0);
  EXPECT_GT(fitted[0].rms / fitted[1].rms, 3.0);
  EXPECT_LT(exact[1].rms, 1.3 * 1.92e-4);
  EXPECT_LT(fitted[1].rms, 1.3 * 7.21e-4);
  EXPECT_LT(std::abs(fitted[1].tip_mean), 1.3 * 8.2e-4);
  EXPECT_LT(fitted[1].max, 1.3 * 2.57e-3);
}
