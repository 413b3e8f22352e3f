// The gap length scale of eq. (7)-(8) between facing surfaces only
// (remesh/length_scale.hpp: facing_weight, gap_length; docs/remesher.md,
// "Gap length scale").
#include <gtest/gtest.h>

#include "core/generators.hpp"
#include "remesh_test_util.hpp"

namespace asmesh {
namespace {

// Two unit spheres on the z axis whose surfaces are h apart at the axis.
SurfaceMesh two_spheres(int level, double h) {
  MeshData a = make_sphere(level, 1.0, Vec3(0, 0, -(1 + 0.5 * h))).to_data();
  const MeshData b = make_sphere(level, 1.0, Vec3(0, 0, 1 + 0.5 * h)).to_data();
  const std::int32_t na = static_cast<std::int32_t>(a.vertex_count());
  a.xyz.insert(a.xyz.end(), b.xyz.begin(), b.xyz.end());
  for (std::int32_t i : b.tri) a.tri.push_back(i + na);
  return SurfaceMesh::from_data(a, 1000000);
}

// Angle (radians) of x from the axis of its sphere towards the other sphere.
double polar_from_gap(const Vec3& x, double h) {
  const double cz = x.z() < 0 ? -(1 + 0.5 * h) : 1 + 0.5 * h;
  const Vec3 r = x - Vec3(0, 0, cz);
  const double towards = x.z() < 0 ? r.z() : -r.z();
  return std::acos(std::clamp(towards / r.norm(), -1.0, 1.0));
}

TEST(GapLengthScale, FacingWeight) {
  const Vec3 x(0, 0, 0), n(0, 0, 1);
  auto at = [&](double phi) {
    // The other surface's normal nq tilted by phi from -n, its closest point
    // q = x - 0.1 nq (x outside it, as at a closest point).
    const Vec3 nq(std::sin(phi), 0, -std::cos(phi));
    return facing_weight(n, x, nq, Vec3(x - 0.1 * nq));
  };
  EXPECT_EQ(at(0), 1.0);
  EXPECT_EQ(at(kGapFullAngle), 1.0);
  EXPECT_EQ(at(kGapZeroAngle), 0.0);
  EXPECT_EQ(at(2.5), 0.0);  // normals nearly parallel: the surfaces turn away
  double prev = 1.0;
  for (double phi = 0; phi <= M_PI; phi += 0.01) {  // monotone, in [0, 1], no jump
    const double w = at(phi);
    EXPECT_LE(w, prev);
    EXPECT_GE(w, 0.0);
    EXPECT_LT(prev - w, 0.05) << phi;
    prev = w;
  }
  // On or inside the other surface (contact, overlap): full weight at any angle.
  const Vec3 q(0, 0, 1);
  EXPECT_EQ(facing_weight(n, q, Vec3(0, 0, 1), q), 1.0);
  EXPECT_EQ(facing_weight(n, Vec3(0, 0, 2), Vec3(0, 0, -1), q), 1.0);
  // The blend of gap_length: continuous, eq. (5) at w = 1, no gap at w = 0.
  EXPECT_DOUBLE_EQ(gap_length(1.0, 0.2, 1.0), 0.2);
  EXPECT_EQ(gap_length(1.0, 0.2, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(gap_length(1.0, 0.2, 0.5), 0.6);
  EXPECT_EQ(gap_length(0.1, 0.2, 1.0), 0.1);  // L2 above the other scales: no effect
}

// On the frozen surface: L = L2 of eq. (7) where the spheres face each other,
// L = min(L0, L1) (untouched) beyond 70 degrees from the axis (the weight is
// 0 from where the surfaces' normals are perpendicular, ~61 degrees at this
// gap), and in between L lies between the two.
TEST(GapLengthScale, OnlyWhereTheSurfacesFace) {
  const double h = 0.05;
  const SurfaceMesh m = two_spheres(3, h);
  const FrozenSurface frozen(m);
  LengthScaleOptions o;
  o.alpha = 0.2;
  o.c2 = 0.5;
  const LengthScale ls = compute_length_scale(frozen, o);
  o.c2 = 0;
  const LengthScale alone = compute_length_scale(frozen, o);
  int facing = 0, far = 0;
  for (index_t v = 0; v < m.vertex_slots(); ++v) {
    const double th = polar_from_gap(m.position(v), h);
    ASSERT_LE(ls.L[v], alone.L[v]);
    ASSERT_GE(ls.L[v], std::min(ls.L2[v], alone.L[v]) * (1 - 1e-14));
    if (th < 10 * M_PI / 180) {
      ++facing;
      EXPECT_EQ(ls.gap_weight[v], 1.0) << v;
      EXPECT_DOUBLE_EQ(ls.L[v], ls.L2[v]) << v;
      EXPECT_NEAR(ls.L2[v], 0.5 * std::sqrt(0.5 * ls.gap[v]), 0.02 * ls.L2[v]);
    }
    if (th > 70 * M_PI / 180) {
      ++far;
      EXPECT_EQ(ls.gap_weight[v], 0.0) << v;
      EXPECT_EQ(ls.L[v], alone.L[v]) << v;
    }
  }
  EXPECT_GT(facing, 10);
  EXPECT_GT(far, 700);
}

// Restructured: the gap is refined to alpha L2, while the far hemispheres
// keep an isolated sphere's node density.
TEST(RemeshGap, FarSidesNotRefined) {
  const double h = 0.05, alpha = 0.3;
  SurfaceMesh one = make_sphere(3, 1.0, Vec3::Zero());
  const RestructureReport r1 = restructure(one, test::params(alpha));
  ASSERT_TRUE(r1.converged) << test::describe(r1);
  SurfaceMesh m = two_spheres(3, h);
  const RestructureReport r = restructure(m, test::params(alpha, 0.5));
  ASSERT_TRUE(r.converged) << test::describe(r);
  ASSERT_EQ(m.check_consistency(), "");
  // Node density of the far hemispheres (beyond the centres, seen from the
  // gap; area 2 pi each) against the isolated sphere's N / (4 pi).
  long far = 0;
  for (index_t v = 0; v < m.vertex_slots(); ++v)
    if (!m.vertex_deleted(v) && polar_from_gap(m.position(v), h) > M_PI / 2) ++far;
  const double density_far = far / (4 * M_PI), density_one = one.vertex_count() / (4 * M_PI);
  EXPECT_NEAR(density_far / density_one, 1.0, 0.08)
      << far << " far nodes, isolated sphere " << one.vertex_count() << "; " << test::describe(r);
  // The gap: mean edge within 0.1 of the axis against alpha c2 (L_R h)^1/2.
  double sum = 0;
  long n = 0;
  for (index_t e = 0; e < 3 * m.face_slots(); ++e) {
    if (m.face_deleted(SurfaceMesh::face_of(e)) || m.from(e) > m.to(e)) continue;
    const Vec3 p = 0.5 * (m.position(m.from(e)) + m.position(m.to(e)));
    if (std::abs(p.z()) < 0.06 && std::hypot(p.x(), p.y()) < 0.1) {
      sum += (m.position(m.to(e)) - m.position(m.from(e))).norm();
      ++n;
    }
  }
  ASSERT_GT(n, 10);
  const double predicted = alpha * 0.5 * std::sqrt(0.5 * h);
  EXPECT_GT(sum / n / predicted, 0.8) << test::describe(r);
  EXPECT_LT(sum / n / predicted, 1.4) << test::describe(r);
}

}  // namespace
}  // namespace asmesh
