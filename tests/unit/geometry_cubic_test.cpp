// Cubic terms of the local fits (geometry/parabolic_fit.hpp add_cubic_terms,
// GeometryOptions::cubic; docs/geometry.md, "Cubic terms").
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/generators.hpp"
#include "geometry/parabolic_fit.hpp"
#include "geometry/vertex_geometry.hpp"

namespace asmesh {
namespace {

// A graph with a quadratic and a cubic part: add_cubic_terms recovers the
// cubic part and keeps the quadratic one, from heights and exact normals.
TEST(CubicTerms, RecoversACubicSurface) {
  const double a = -0.8, b = 0.3, c = -0.5, c30 = 0.7, c21 = -0.2, c12 = 0.4, c03 = 0.1;
  auto height = [&](double u, double v) {
    return a * u * u + b * u * v + c * v * v + c30 * u * u * u + c21 * u * u * v + c12 * u * v * v +
           c03 * v * v * v;
  };
  auto normal = [&](double u, double v) {
    const double wu = 2 * a * u + b * v + 3 * c30 * u * u + 2 * c21 * u * v + c12 * v * v;
    const double wv = b * u + 2 * c * v + c21 * u * u + 2 * c12 * u * v + 3 * c03 * v * v;
    return Vec3(-wu, -wv, 1).normalized();
  };
  std::vector<Vec3> pts, nrm;
  for (int j = 0; j < 6; ++j) {
    const double t = 2 * M_PI * j / 6 + 0.1 * j * j, r = 0.1 * (1 + 0.2 * std::sin(3.0 * j));
    const double u = r * std::cos(t), v = r * std::sin(t);
    pts.emplace_back(u, v, height(u, v));
    nrm.push_back(normal(u, v));
  }
  LocalFit f;
  f.a = a;
  f.b = b;
  f.c = c;
  ASSERT_TRUE(add_cubic_terms(f, pts.data(), nrm.data(), 6));
  EXPECT_NEAR(f.a, a, 1e-10);
  EXPECT_NEAR(f.c30, c30, 1e-8);
  EXPECT_NEAR(f.c21, c21, 1e-8);
  EXPECT_NEAR(f.c12, c12, 1e-8);
  EXPECT_NEAR(f.c03, c03, 1e-8);
  EXPECT_NEAR(f.d, 0, 1e-10);
  EXPECT_NEAR(f.e, 0, 1e-10);
  // Too few usable normals: refused, the fit unchanged.
  std::vector<Vec3> flat(6, Vec3(1, 0, 0));
  LocalFit g = f;
  g.c30 = g.c21 = g.c12 = g.c03 = 0;
  EXPECT_FALSE(add_cubic_terms(g, pts.data(), flat.data(), 6));
  EXPECT_EQ(g.c30, 0.0);
  EXPECT_EQ(g.d, f.d);
}

double max_projection_error(int level, const Vec3& axes, bool cubic) {
  const SurfaceMesh m = make_ellipsoid(level, axes, Vec3::Zero());
  GeometryOptions o;
  o.cubic = cubic;
  const VertexGeometry g = compute_vertex_geometry(m, o);
  // Edge midpoints pushed radially onto the ellipsoid, then off it by 10 %
  // of the edge length, projected with the fit of the edge's first node;
  // the error is the algebraic distance of the result from the ellipsoid.
  double worst = 0;
  for (index_t v = 0; v < m.vertex_slots(); ++v)
    m.for_each_outgoing(v, [&](index_t h) {
      const Vec3 mid = 0.5 * (m.position(v) + m.position(m.to(h)));
      const double l = (m.position(v) - m.position(m.to(h))).norm();
      const Vec3 s = mid.cwiseQuotient(axes);
      const Vec3 on = mid / s.norm();
      const Vec3 grad = on.cwiseQuotient(axes.cwiseProduct(axes));
      const Vec3 q = on + 0.1 * l * grad.normalized();
      const Vec3 p = project_onto_fit(g.fit[v], q).point;
      const Vec3 ps = p.cwiseQuotient(axes);
      const double F = ps.squaredNorm() - 1;
      const Vec3 gp = p.cwiseQuotient(axes.cwiseProduct(axes));
      worst = std::max(worst, std::abs(F) / (2 * gp.norm()));
    });
  return worst;
}

// Where the curvature varies (an ellipsoid) the cubic terms make the local
// surface between nodes more accurate; at the nodes nothing changes.
TEST(CubicTerms, BetterBetweenNodesOnAnEllipsoid) {
  const Vec3 axes(1, 1, 2);
  for (int level = 3; level <= 4; ++level) {
    const double plain = max_projection_error(level, axes, false);
    const double cubic = max_projection_error(level, axes, true);
    std::printf(
        "ellipsoid 1 x 1 x 2 level %d: midpoint projection error %.3e (paraboloid), "
        "%.3e (cubic)\n",
        level, plain, cubic);
    EXPECT_LT(cubic, 0.75 * plain) << "level " << level;
  }
  // The guards of add_cubic_terms do not reject fits on smooth meshes.
  for (int level = 2; level <= 5; ++level)
    for (const Vec3& ax : {Vec3(1, 1, 1), Vec3(1, 1, 2), Vec3(1, 0.8, 0.5)}) {
      const SurfaceMesh e = make_ellipsoid(level, ax, Vec3::Zero());
      GeometryOptions on;
      on.cubic = true;
      const VertexGeometry g = compute_vertex_geometry(e, on);
      int plain = 0;
      for (index_t v = 0; v < e.vertex_slots(); ++v) {
        const LocalFit& f = g.fit[v];
        if (f.c30 == 0 && f.c21 == 0 && f.c12 == 0 && f.c03 == 0) ++plain;
      }
      EXPECT_EQ(plain, 0) << "level " << level << " axes " << ax.transpose();
    }
  const SurfaceMesh m = make_ellipsoid(3, axes, Vec3::Zero());
  GeometryOptions o;
  const VertexGeometry plain = compute_vertex_geometry(m, o);
  o.cubic = true;
  const VertexGeometry cubic = compute_vertex_geometry(m, o);
  for (index_t v = 0; v < m.vertex_slots(); ++v) {
    ASSERT_EQ(plain.normal[v], cubic.normal[v]) << v;
    ASSERT_EQ(plain.kmin[v], cubic.kmin[v]) << v;
    ASSERT_EQ(plain.kmax[v], cubic.kmax[v]) << v;
    ASSERT_EQ(plain.fit[v].a, cubic.fit[v].a) << v;
  }
}

}  // namespace
}  // namespace asmesh
