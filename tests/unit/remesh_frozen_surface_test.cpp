// FrozenSurface::locate / project with a face hint (remesh/frozen_surface.hpp):
// the shortcut into the node's last triangle must give the location the
// walk from the hint vertex gives (or one as good: the blend is continuous
// across triangles), and a wrong hint must not change anything.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "core/generators.hpp"
#include "remesh/frozen_surface.hpp"

namespace asmesh {
namespace {

// Points near the surface over random triangles of the frozen mesh: a random
// barycentric point, lifted off the plane by up to `lift` of the triangle's
// longest edge along its normal.
struct NearPoint {
  Vec3 p;
  index_t face;
};

std::vector<NearPoint> near_points(const SurfaceMesh& m, int count, double lift,
                                   std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<index_t> face(0, m.face_slots() - 1);
  std::uniform_real_distribution<double> u(0, 1), s(-1, 1);
  std::vector<NearPoint> out;
  while (static_cast<int>(out.size()) < count) {
    const index_t f = face(rng);
    const Vec3 a = m.position(m.corner(f, 0)), b = m.position(m.corner(f, 1)),
               c = m.position(m.corner(f, 2));
    double x = u(rng), y = u(rng);
    if (x + y > 1) {
      x = 1 - x;
      y = 1 - y;
    }
    const double edge = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    const Vec3 n = (b - a).cross(c - a).normalized();
    out.push_back({a + x * (b - a) + y * (c - a) + s(rng) * lift * edge * n, f});
  }
  return out;
}

TEST(FrozenSurfaceFaceHint, AgreesWithTheWalk) {
  // An ellipsoid (curvature varies, the fits differ from corner to corner).
  const SurfaceMesh m = make_ellipsoid(3, Vec3(1, 1.5, 3), Vec3::Zero());
  const FrozenSurface fz(m);
  int shortcut = 0;
  double max_point = 0;
  for (const double lift : {0.0, 0.01, 0.04, 0.2}) {
    for (const NearPoint& q : near_points(m, 400, lift, 7)) {
      const index_t hint = m.corner(q.face, 0);
      const SurfacePoint walk = fz.project(q.p, hint);
      const SurfacePoint fast = fz.project(q.p, hint, q.face);
      // The same point of the smooth surface, to far below the surface
      // representation's own error (at this resolution the fits miss the
      // ellipsoid by ~1e-4, the triangles by ~1e-2): where neighbouring
      // triangles' prisms overlap, the walk and the shortcut may pick
      // different, equally valid triangles, whose blends agree to second
      // order in the fits' disagreement.
      EXPECT_LT((walk.point - fast.point).norm(), 1e-5) << "lift " << lift;
      EXPECT_LT((walk.normal - fast.normal).norm(), 1e-4) << "lift " << lift;
      max_point = std::max(max_point, (walk.point - fast.point).norm());
      shortcut += fz.locate(q.p, hint, q.face).face == q.face;
    }
  }
  EXPECT_GT(shortcut, 800);  // the shortcut was taken for most points
  std::printf("max |walk - shortcut| = %.3g\n", max_point);
}

TEST(FrozenSurfaceFaceHint, WrongHintChangesNothing) {
  const SurfaceMesh m = make_sphere(3, 1.0, Vec3::Zero());
  const FrozenSurface fz(m);
  for (const NearPoint& q : near_points(m, 200, 0.01, 11)) {
    const index_t hint = m.corner(q.face, 1);
    const SurfacePoint walk = fz.project(q.p, hint);
    // A triangle on the far side of the sphere, and invalid face ids.
    for (const index_t bad : {(q.face + m.face_slots() / 2) % m.face_slots(), index_t{-1},
                              m.face_slots() + 5}) {
      const SurfacePoint p = fz.project(q.p, hint, bad);
      EXPECT_EQ(p.loc.face, walk.loc.face);
      EXPECT_EQ(p.point, walk.point);
    }
  }
}

}  // namespace
}  // namespace asmesh
