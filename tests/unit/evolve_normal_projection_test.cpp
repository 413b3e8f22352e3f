// Tests of the normal that moves the nodes with the normal velocity
// n (n . u) (src/evolve/time_step.cpp, docs/evolve.md "Normal velocity"):
// cubic_graph_normal on an exact cubic graph, and the normal-velocity step of
// a strained spheroid against the exact deformed surface, with the
// paraboloid normals (the former projection) as the reference.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "core/generators.hpp"
#include "evolve/time_step.hpp"
#include "evolve/velocity_source.hpp"
#include "geometry/parabolic_fit.hpp"
#include "geometry/vertex_geometry.hpp"
#include "test_support.hpp"

using namespace asmesh;
using Eigen::Matrix3d;
using Eigen::Vector3d;
using ::test::expm;

namespace {

double graph(double u, double v) {
  return 0.3 * u * u - 0.1 * u * v + 0.2 * v * v + 0.5 * u * u * u + 0.2 * u * u * v -
         0.3 * u * v * v + 0.1 * v * v * v;
}

// Heun with V = n (n . u), n the parabolic fits' normals: the projection
// before the two-ring cubic normals, for comparison.
void paraboloid_normal_step(SurfaceMesh& m, const Matrix3d& g, double dt) {
  const auto velocity = [&](const SurfaceMesh& mesh) {
    const VertexGeometry geo = compute_vertex_geometry(mesh);
    std::vector<Vector3d> w(static_cast<std::size_t>(mesh.vertex_slots()));
    for (index_t v = 0; v < mesh.vertex_slots(); ++v)
      w[v] = geo.normal[v] * geo.normal[v].dot(g * mesh.position(v));
    return w;
  };
  const std::vector<Vector3d> v0 = velocity(m);
  SurfaceMesh m1 = m;
  for (index_t v = 0; v < m.vertex_slots(); ++v) m1.positions()[v] += dt * v0[v];
  const std::vector<Vector3d> v1 = velocity(m1);
  for (index_t v = 0; v < m.vertex_slots(); ++v) m.positions()[v] += 0.5 * dt * (v0[v] + v1[v]);
}

}  // namespace

TEST(NormalProjection, CubicGraphNormalIsExactOnACubic) {
  // Two irregular rings around the origin of w = graph(u, v), whose normal
  // at the origin is +z. The one-ring paraboloid tilts by the cubic's
  // aliasing; the nine-coefficient fit over both rings recovers it.
  std::vector<Vector3d> ring1, both;
  for (int k = 0; k < 6; ++k) {
    const double t = k * M_PI / 3 + 0.2 * std::sin(3.0 * k), r = 0.2 * (1 + 0.15 * std::cos(k));
    ring1.emplace_back(r * std::cos(t), r * std::sin(t), graph(r * std::cos(t), r * std::sin(t)));
  }
  both = ring1;
  for (int k = 0; k < 12; ++k) {
    const double t = k * M_PI / 6 + 0.1 * std::cos(2.0 * k), r = 0.4 * (1 + 0.1 * std::sin(k));
    both.emplace_back(r * std::cos(t), r * std::sin(t), graph(r * std::cos(t), r * std::sin(t)));
  }
  const FitResult fit = fit_paraboloid(Vector3d::Zero(), ring1.data(), 6, Vector3d::UnitZ());
  ASSERT_TRUE(fit.ok());
  const double tilt = (fit.normal - Vector3d::UnitZ()).norm();
  EXPECT_GT(tilt, 1e-3);
  // In the exact tangent frame the cubic graph is fitted exactly ...
  Vector3d n = Vector3d::Zero();
  ASSERT_TRUE(cubic_graph_normal(LocalFit(), both.data(), static_cast<int>(both.size()), n));
  EXPECT_LT((n - Vector3d::UnitZ()).norm(), 1e-12);
  // ... and in the paraboloid's tilted frame (where the surface is a cubic
  // graph only to first order in the tilt) far better than the paraboloid.
  ASSERT_TRUE(cubic_graph_normal(fit.fit, both.data(), static_cast<int>(both.size()), n));
  std::printf("paraboloid normal off by %.2e, cubic two-ring normal by %.2e\n", tilt,
              (n - Vector3d::UnitZ()).norm());
  EXPECT_LT((n - Vector3d::UnitZ()).norm(), 0.1 * tilt);
  // Too few points: refused, the normal untouched.
  Vector3d m = Vector3d::UnitX();
  EXPECT_FALSE(cubic_graph_normal(fit.fit, both.data(), 11, m));
  EXPECT_EQ(m, Vector3d::UnitX());
}

TEST(NormalProjection, DeformedSphereStaysCloserToTheExactSurface) {
  // EvolveHeun.NormalVelocityMovesTheSurfaceNotTheNodes with the former
  // projection beside it: a unit sphere in strain and shear for t = 0.8, the
  // exact surface exp(G t) S. With V = n (n . u) the nodes leave it by
  // (normal error) x (tangential speed). Measured, 162 / 642 / 2562 nodes:
  // paraboloid normals 1.42e-2 / 4.53e-3 / 1.38e-3, two-ring cubic normals
  // 8.94e-3 / 2.16e-3 / 3.86e-4.
  Matrix3d g = Matrix3d::Zero();
  g.diagonal() << -0.25, -0.25, 0.5;
  g(0, 1) = 0.3;
  const double t_end = 0.8;
  const int steps = 16;
  const Matrix3d inv = expm(-g * t_end);
  for (int level = 2; level <= 4; ++level) {
    const SurfaceMesh m0 = make_sphere(level, 1.0, Vector3d::Zero());
    SurfaceMesh mc = m0, mp = m0;
    LinearVelocity src(g, Vector3d::Zero());
    StepOptions o;
    o.dt = t_end / steps;
    o.normal_velocity = true;
    for (int s = 0; s < steps; ++s) {
      heun_step(mc, src, s * o.dt, o);
      paraboloid_normal_step(mp, g, o.dt);
    }
    double ec = 0, ep = 0;
    for (index_t v = 0; v < m0.vertex_slots(); ++v) {
      ec = std::max(ec, std::abs((inv * mc.position(v)).norm() - 1.0));
      ep = std::max(ep, std::abs((inv * mp.position(v)).norm() - 1.0));
    }
    std::printf(
        "level %d: distance from exp(G t) S: two-ring cubic normals %.3e, paraboloid "
        "normals %.3e\n",
        level, ec, ep);
    EXPECT_LT(ec, 0.7 * ep);
  }
}
