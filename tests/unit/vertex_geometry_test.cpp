// Normals and curvatures of whole meshes against analytic surfaces
// (src/geometry/vertex_geometry). Item: VALIDATION.md "Curvature from a
// one-ring paraboloid with linear terms and an iterated normal: max relative
// error about 2.4e-2, 6.6e-3, 1.7e-3, 4.3e-4 on spheres of 162 ... 10242
// nodes (second order); worse on ellipsoids."
//
// The tests print the measured table (docs/geometry.md records it):
//   ./build-geo/tests/vertex_geometry_test --gtest_filter='*Accuracy*'
#include "geometry/vertex_geometry.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <unordered_map>
#include <vector>

#include "core/generators.hpp"

namespace asmesh {
namespace {

// ------------------------------------------------------- analytic references

struct Exact {
  Vec3 normal;
  double kmin, kmax;
  Vec3 dir_min, dir_max;
};

// Ellipsoid x^2/a^2 + y^2/b^2 + z^2/c^2 = 1 about the origin, at a point x on
// it. With g = (x/a^2, y/b^2, z/c^2), n = g/|g| and the shape operator is
// P D P / |g|, D = diag(1/a^2, 1/b^2, 1/c^2), P = I - n n^T: its eigenvalues
// in the tangent plane are the principal curvatures (positive: convex with
// the outward normal, the library's convention).
Exact ellipsoid_exact(const Vec3& abc, const Vec3& x) {
  const Vec3 inv2 = abc.cwiseProduct(abc).cwiseInverse();
  const Vec3 g = x.cwiseProduct(inv2);
  Exact e;
  e.normal = g.normalized();
  const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - e.normal * e.normal.transpose();
  const Eigen::Matrix3d S = P * inv2.asDiagonal() * P / g.norm();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(S);
  // Eigenvalues ascending: {0 (along n), kmin, kmax}, all curvatures > 0.
  e.kmin = eig.eigenvalues()(1);
  e.kmax = eig.eigenvalues()(2);
  e.dir_min = eig.eigenvectors().col(1);
  e.dir_max = eig.eigenvectors().col(2);
  return e;
}

// Closed forms (Gaussian K and the curvature sum), to check the reference.
double ellipsoid_gaussian(const Vec3& abc, const Vec3& x) {
  const Vec3 g = x.cwiseQuotient(abc.cwiseProduct(abc));
  const double abc2 = abc.prod() * abc.prod();
  return 1 / (abc2 * g.squaredNorm() * g.squaredNorm());
}
double ellipsoid_curvature_sum(const Vec3& abc, const Vec3& x) {
  const Vec3 g = x.cwiseQuotient(abc.cwiseProduct(abc));
  const double abc2 = abc.prod() * abc.prod();
  return (abc.squaredNorm() - x.squaredNorm()) / (abc2 * std::pow(g.squaredNorm(), 1.5));
}

// ------------------------------------------------------------- statistics

struct Stat {
  double max = 0, sum2 = 0;
  long count = 0;
  void add(double e) {
    max = std::max(max, std::abs(e));
    sum2 += e * e;
    ++count;
  }
  double rms() const { return count ? std::sqrt(sum2 / count) : 0; }
};

double axis_angle(const Vec3& a, const Vec3& b) {
  return std::atan2(a.normalized().cross(b.normalized()).norm(), std::abs(a.normalized().dot(b)));
}

struct Errors {
  Stat normal;      // |n - n_exact| (radians, about)
  Stat curvature;   // |k - k_exact| / |k_exact|, kmin and kmax
  Stat sum;         // |(kmin + kmax) - exact| / exact
  Stat direction;   // angle of dir_max where kmax - kmin > 0.1 kmax
  Stat projection;  // distance of projected edge midpoints from the surface
  int not_ok = 0, two_rings = 0, max_iterations = 0;
  double mean_iterations = 0;
};

// Distance from x to the ellipsoid, to second order: (F - 1) / |grad F|,
// F = sum x_i^2 / a_i^2 (exact enough for the tiny distances measured).
double ellipsoid_distance(const Vec3& abc, const Vec3& x) {
  const Vec3 inv2 = abc.cwiseProduct(abc).cwiseInverse();
  const double F = x.cwiseProduct(x).dot(inv2);
  return (F - 1) / (2 * x.cwiseProduct(inv2).norm());
}

Errors measure_ellipsoid(const SurfaceMesh& m, const Vec3& abc, const VertexGeometry& g) {
  Errors e;
  long iters = 0;
  for (index_t v = 0; v < m.vertex_slots(); ++v) {
    const Exact x = ellipsoid_exact(abc, m.position(v));
    e.normal.add((g.normal[v] - x.normal).norm());
    e.curvature.add((g.kmin[v] - x.kmin) / x.kmin);
    e.curvature.add((g.kmax[v] - x.kmax) / x.kmax);
    e.sum.add((g.curvature_sum(v) - (x.kmin + x.kmax)) / (x.kmin + x.kmax));
    if (x.kmax - x.kmin > 0.1 * x.kmax) e.direction.add(axis_angle(g.dir_max[v], x.dir_max));
    e.not_ok += g.ok[v] ? 0 : 1;
    e.two_rings += g.rings[v] == 2 ? 1 : 0;
    e.max_iterations = std::max<int>(e.max_iterations, g.iterations[v]);
    iters += g.iterations[v];
    // Node addition places nodes at the surface points closest to edge
    // midpoints (A.1.2): project each midpoint with the fit of one end.
    m.for_each_outgoing(v, [&](index_t h) {
      const Vec3 mid = 0.5 * (m.position(v) + m.position(m.to(h)));
      const Projection p = project_onto_fit(g.fit[v], mid);
      e.projection.add(ellipsoid_distance(abc, p.point));
    });
  }
  e.mean_iterations = double(iters) / m.vertex_slots();
  return e;
}

double order(double coarse, double fine) { return std::log2(coarse / fine); }

void print_header(const char* title) {
  std::printf("\n%s\n%6s %7s | %9s %9s | %9s %9s %5s | %9s | %9s | %9s | %4s %5s\n", title, "level",
              "N", "curv max", "curv rms", "norm max", "norm rms", "order", "sum max", "dir max",
              "proj max", "iter", "maxit");
}

void print_row(int level, index_t n, const Errors& e, double curv_order) {
  std::printf("%6d %7d | %9.2e %9.2e | %9.2e %9.2e %5.2f | %9.2e | %9.2e | %9.2e | %4.2f %5d\n",
              level, n, e.curvature.max, e.curvature.rms(), e.normal.max, e.normal.rms(),
              curv_order, e.sum.max, e.direction.max, e.projection.max, e.mean_iterations,
              e.max_iterations);
}

// -------------------------------------------------------------------- tests

TEST(VertexGeometry, EllipsoidReferenceMatchesClosedForms) {
  const Vec3 abc(1, 0.8, 0.5);
  for (const Vec3& d : {Vec3(1, 0, 0), Vec3(0.3, -0.5, 0.8), Vec3(-0.2, 0.9, 0.1)}) {
    const Vec3 x = d.normalized().cwiseProduct(abc) /
                   d.normalized().cwiseProduct(abc).cwiseQuotient(abc).norm();
    const Exact e = ellipsoid_exact(abc, x);
    EXPECT_NEAR(e.kmin * e.kmax, ellipsoid_gaussian(abc, x), 1e-12);
    EXPECT_NEAR(e.kmin + e.kmax, ellipsoid_curvature_sum(abc, x), 1e-12);
  }
  // Prolate spheroid (1, 1, 2) at the equator: parallel k = 1, meridian 1/4.
  const Exact eq = ellipsoid_exact(Vec3(1, 1, 2), Vec3(1, 0, 0));
  EXPECT_NEAR(eq.kmin, 0.25, 1e-14);
  EXPECT_NEAR(eq.kmax, 1.0, 1e-14);
}

TEST(VertexGeometry, SphereAccuracyAndSecondOrderConvergence) {
  // Max relative curvature error on the unit icosphere, levels 2..5, against
  // VALIDATION.md (2.4e-2, 6.6e-3, 1.7e-3, 4.3e-4) relaxed by 10 %; the
  // observed order between successive levels must exceed 1.8.
  const double expected[4] = {2.4e-2, 6.6e-3, 1.7e-3, 4.3e-4};
  const Vec3 centre(0.3, -0.2, 0.1);
  print_header("unit sphere (icosphere), relative errors");
  double prev_curv = 0, prev_sum = 0, prev_norm = 0, prev_proj = 0;
  for (int level = 2; level <= 5; ++level) {
    const SurfaceMesh m = make_sphere(level, 1.0, centre);
    const VertexGeometry g = compute_vertex_geometry(m);
    ASSERT_EQ(g.size(), m.vertex_slots());
    Errors e;
    long iters = 0;
    for (index_t v = 0; v < m.vertex_slots(); ++v) {
      const Vec3 radial = (m.position(v) - centre).normalized();
      e.normal.add((g.normal[v] - radial).norm());
      e.curvature.add(g.kmin[v] - 1);
      e.curvature.add(g.kmax[v] - 1);
      e.sum.add(g.curvature_sum(v) / 2 - 1);
      e.not_ok += g.ok[v] ? 0 : 1;
      e.two_rings += g.rings[v] == 2 ? 1 : 0;
      e.max_iterations = std::max<int>(e.max_iterations, g.iterations[v]);
      iters += g.iterations[v];
      m.for_each_outgoing(v, [&](index_t h) {
        const Vec3 mid = 0.5 * (m.position(v) + m.position(m.to(h)));
        e.projection.add((project_onto_fit(g.fit[v], mid).point - centre).norm() - 1);
      });
    }
    e.mean_iterations = double(iters) / m.vertex_slots();
    const double ord = level > 2 ? order(prev_curv, e.curvature.max) : 0;
    print_row(level, m.vertex_count(), e, ord);

    EXPECT_EQ(e.not_ok, 0) << "level " << level;
    EXPECT_EQ(e.two_rings, 0) << "level " << level;  // icospheres have Nc = 5, 6
    // The figures are those of the curvature of eq. (18), kmin + kmax; the
    // principal curvatures separately err by up to 14 % more (level 2).
    EXPECT_LT(e.sum.max, 1.1 * expected[level - 2]) << "level " << level;
    EXPECT_LT(e.curvature.max, 1.15 * expected[level - 2]) << "level " << level;
    EXPECT_LE(e.max_iterations, 6) << "level " << level;
    if (level > 2) {
      EXPECT_GT(ord, 1.8) << "curvature, levels " << level - 1 << "-" << level;
      EXPECT_GT(order(prev_sum, e.sum.max), 1.8) << "curvature sum, level " << level;
      EXPECT_GT(order(prev_norm, e.normal.max), 1.8) << "normal, level " << level;
      // Fit error O(h^2) in the coefficients, times u^2 ~ h^2 / 4.
      EXPECT_GT(order(prev_proj, e.projection.max), 3.5) << "projection, level " << level;
    }
    prev_sum = e.sum.max;
    prev_curv = e.curvature.max;
    prev_norm = e.normal.max;
    prev_proj = e.projection.max;
  }
}

TEST(VertexGeometry, EllipsoidAccuracy) {
  // "Worse on ellipsoids" (VALIDATION.md), and why: the quadratic fit is
  // exact to second order only, so the cubic part of the surface's height
  // aliases into the curvature by O(h * s), s the asymmetry of the ring
  // (|x_j + x_j+3 - 2 x0| / h). On a sphere the cubic part vanishes; on an
  // ellipsoid it does not, and the icosphere has s = O(1) along the edges of
  // the original icosahedron, where the subdivided mesh has a kink (s = 0.38
  // there at every level, while its median falls like h^2). So the MAX
  // curvature error is first order there, the RMS between 2 and 1.5 (the
  // share of kink nodes is O(h)), the projection third order, and the
  // normal stays second order.
  // Ceilings: the measured values (docs/geometry.md) plus 10 %.
  struct Case {
    Vec3 abc;
    double curv_max[4], curv_rms[4], sum_max[4], normal_max[4];
  };
  const Case cases[] = {
      {Vec3(1, 1, 2),
       {7.34e-2, 2.67e-2, 1.10e-2, 4.92e-3},
       {2.98e-2, 8.01e-3, 2.29e-3, 6.96e-4},
       {5.02e-2, 1.54e-2, 5.37e-3, 2.11e-3},
       {4.73e-2, 1.32e-2, 3.57e-3, 9.02e-4}},
      {Vec3(1, 0.8, 0.5),
       {5.39e-2, 2.40e-2, 1.03e-2, 4.62e-3},
       {3.04e-2, 8.47e-3, 2.52e-3, 7.93e-4},
       {4.71e-2, 1.59e-2, 6.26e-3, 2.71e-3},
       {3.97e-2, 1.10e-2, 2.88e-3, 7.28e-4}},
  };
  for (const Case& c : cases) {
    char title[96];
    std::snprintf(title, sizeof title, "ellipsoid %.2g x %.2g x %.2g, relative errors", c.abc.x(),
                  c.abc.y(), c.abc.z());
    print_header(title);
    Errors prev;
    for (int level = 2; level <= 5; ++level) {
      const SurfaceMesh m = make_ellipsoid(level, c.abc, Vec3::Zero());
      const VertexGeometry g = compute_vertex_geometry(m);
      const Errors e = measure_ellipsoid(m, c.abc, g);
      const double ord = level > 2 ? order(prev.curvature.max, e.curvature.max) : 0;
      print_row(level, m.vertex_count(), e, ord);
      const int i = level - 2;
      EXPECT_EQ(e.not_ok, 0) << "level " << level;
      EXPECT_LT(e.curvature.max, 1.1 * c.curv_max[i]) << "level " << level;
      EXPECT_LT(e.curvature.rms(), 1.1 * c.curv_rms[i]) << "level " << level;
      EXPECT_LT(e.sum.max, 1.1 * c.sum_max[i]) << "level " << level;
      EXPECT_LT(e.normal.max, 1.1 * c.normal_max[i]) << "level " << level;
      EXPECT_LE(e.max_iterations, 8) << "level " << level;
      if (level > 2) {
        EXPECT_GT(ord, 1.0) << "level " << level;
        EXPECT_GT(order(prev.curvature.rms(), e.curvature.rms()), 1.6) << "level " << level;
        EXPECT_GT(order(prev.normal.max, e.normal.max), 1.8) << "level " << level;
        // First-order coefficients at kink nodes times u^2 ~ h^2: O(h^3).
        EXPECT_GT(order(prev.projection.max, e.projection.max), 2.5) << "level " << level;
      }
      prev = e;
    }
  }
}

TEST(VertexGeometry, SecondRingWhereOneRingIsShort) {
  // Nc = 3 (a face split in three) and Nc = 4 (an edge flip at an Nc = 5
  // node) on a level-3 sphere: those nodes are fitted from two rings.
  SurfaceMesh m = make_sphere(3, 1.0, Vec3::Zero());
  const index_t f = 100;
  const index_t a = m.corner(f, 0), b = m.corner(f, 1), c = m.corner(f, 2);
  const Vec3 p = (m.position(a) + m.position(b) + m.position(c)).normalized();
  const index_t v3 = m.add_vertex(p, m.surface_of(a));
  ASSERT_TRUE(m.replace_faces({f}, {{{a, b, v3}}, {{b, c, v3}}, {{c, a, v3}}}));
  index_t v5 = kInvalid;
  for (index_t v = 0; v < m.vertex_slots() && v5 == kInvalid; ++v)
    if (m.valence(v) == 5) v5 = v;
  ASSERT_NE(v5, kInvalid);
  ASSERT_TRUE(m.flip(m.outgoing(v5)));
  ASSERT_EQ(m.valence(v3), 3);
  ASSERT_EQ(m.valence(v5), 4);
  ASSERT_EQ(m.check_consistency(), "");

  const VertexGeometry g = compute_vertex_geometry(m);
  for (index_t v : {v3, v5}) {
    EXPECT_EQ(g.rings[v], 2) << v;
    EXPECT_EQ(g.ok[v], 1) << v;
    EXPECT_LT((g.normal[v] - m.position(v).normalized()).norm(), 5e-3) << v;
    EXPECT_NEAR(g.kmin[v], 1, 0.05) << v;
    EXPECT_NEAR(g.kmax[v], 1, 0.05) << v;
  }
  int two = 0;
  for (index_t v = 0; v < m.vertex_slots(); ++v) two += g.rings[v] == 2;
  EXPECT_EQ(two, 2);

  // Forcing two rings everywhere fits every node from both.
  GeometryOptions opt;
  opt.always_two_rings = true;
  const VertexGeometry g2 = compute_vertex_geometry(m, opt);
  for (index_t v = 0; v < m.vertex_slots(); ++v) {
    EXPECT_EQ(g2.rings[v], 2);
    EXPECT_EQ(g2.ok[v], 1);
  }
}

TEST(VertexGeometry, DeletedSlotsAndOrientation) {
  // Remove an Nc = 5 node (fan fill): its slot gets a placeholder, the
  // rest stays outward.
  SurfaceMesh m = make_sphere(2, 2.0, Vec3(1, 0, 0));
  index_t v5 = kInvalid;
  for (index_t v = 0; v < m.vertex_slots() && v5 == kInvalid; ++v)
    if (m.valence(v) == 5) v5 = v;
  std::vector<index_t> r;
  m.one_ring(v5, r);
  ASSERT_TRUE(
      m.remove_vertex(v5, {{{r[0], r[1], r[2]}}, {{r[0], r[2], r[3]}}, {{r[0], r[3], r[4]}}}));
  ASSERT_TRUE(m.vertex_deleted(v5));
  const VertexGeometry g = compute_vertex_geometry(m);
  ASSERT_EQ(g.size(), m.vertex_slots());
  EXPECT_EQ(g.ok[v5], 0);
  EXPECT_EQ(g.rings[v5], 0);
  EXPECT_EQ(g.status[v5], FitStatus::kInvalidInput);
  EXPECT_TRUE(g.normal[v5].allFinite());
  for (index_t v = 0; v < m.vertex_slots(); ++v) {
    if (v == v5) continue;
    EXPECT_EQ(g.ok[v], 1) << v;
    EXPECT_GT(g.normal[v].dot(m.position(v) - Vec3(1, 0, 0)), 0) << v;
    EXPECT_GT(g.kmin[v], 0.3) << v;  // 1/R = 0.5, coarse and now irregular
  }
  EXPECT_TRUE(area_weighted_normal(m, v5).isZero());
}

TEST(VertexGeometry, IndependentOfThreadCount) {
  const SurfaceMesh m = make_ellipsoid(4, Vec3(1, 0.8, 0.5), Vec3(0.1, 0.2, 0.3));
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const VertexGeometry one = compute_vertex_geometry(m);
  omp_set_num_threads(std::max(2, saved));
  const VertexGeometry many = compute_vertex_geometry(m);
  omp_set_num_threads(saved);
  for (index_t v = 0; v < m.vertex_slots(); ++v) {
    ASSERT_EQ(one.normal[v], many.normal[v]) << v;
    ASSERT_EQ(one.kmin[v], many.kmin[v]) << v;
    ASSERT_EQ(one.kmax[v], many.kmax[v]) << v;
    ASSERT_EQ(one.fit[v].a, many.fit[v].a) << v;
  }
}

TEST(VertexGeometry, ProjectionOfDisplacedPoints) {
  // Points displaced off the unit sphere by +-10 % of the edge length, at
  // edge midpoints, projected with the fit of the edge's first node: the
  // distance of the result from the sphere (should be ~ the fit error, not
  // the displacement) and from the true closest point.
  std::printf("\nprojection of displaced edge midpoints, unit sphere\n%6s %7s | %9s %9s\n", "level",
              "N", "radius", "closest");
  double prev = 0;
  for (int level = 2; level <= 5; ++level) {
    const SurfaceMesh m = make_sphere(level, 1.0, Vec3::Zero());
    const VertexGeometry g = compute_vertex_geometry(m);
    Stat radius, closest;
    int fallbacks = 0;
    for (index_t v = 0; v < m.vertex_slots(); ++v) {
      m.for_each_outgoing(v, [&](index_t h) {
        const Vec3 mid = 0.5 * (m.position(v) + m.position(m.to(h)));
        const double l = (m.position(v) - m.position(m.to(h))).norm();
        for (double s : {-0.1, 0.1}) {
          const Vec3 q = mid.normalized() * (1 + s * l);
          const Projection pr = project_onto_fit(g.fit[v], q);
          fallbacks += pr.closest ? 0 : 1;
          radius.add(pr.point.norm() - 1);
          closest.add((pr.point - q.normalized()).norm());
        }
      });
    }
    std::printf("%6d %7d | %9.2e %9.2e\n", level, m.vertex_count(), radius.max, closest.max);
    EXPECT_EQ(fallbacks, 0);
    if (level > 2) {
      EXPECT_GT(order(prev, radius.max), 3.5) << "level " << level;
    }
    prev = radius.max;
  }
  EXPECT_LT(prev, 1e-7);
}

}  // namespace
}  // namespace asmesh

namespace asmesh {
namespace {

// The quadric term (FitOptions::quadric, two rings, where it agrees with the
// one ring; docs/geometry.md, "Quadric term") against the paper's one-ring
// paraboloid, on the sphere and three ellipsoids, levels 1-5, both against
// the analytic surfaces. Prints the table of docs/geometry.md.
TEST(VertexGeometry, QuadricTermAccuracy) {
  const Vec3 shapes[] = {Vec3(1, 1, 1), Vec3(1, 1, 2), Vec3(1, 0.8, 0.5), Vec3(1, 1, 4)};
  for (const Vec3& abc : shapes) {
    Errors plain[6], quadric[6];
    for (int variant = 0; variant < 2; ++variant) {
      const GeometryOptions o = variant == 0 ? GeometryOptions{} : with_quadric_term({});
      char title[128];
      std::snprintf(title, sizeof title, "%s, ellipsoid %.2g x %.2g x %.2g",
                    variant == 0 ? "one ring" : "quadric", abc.x(), abc.y(), abc.z());
      print_header(title);
      Errors* out = variant == 0 ? plain : quadric;
      for (int level = 1; level <= 5; ++level) {
        const SurfaceMesh m = make_ellipsoid(level, abc, Vec3::Zero());
        const VertexGeometry g = compute_vertex_geometry(m, o);
        out[level] = measure_ellipsoid(m, abc, g);
        print_row(level, m.vertex_count(), out[level],
                  level > 1 ? order(out[level - 1].curvature.max, out[level].curvature.max) : 0);
      }
    }
    const bool sphere = abc == Vec3(1, 1, 1);
    for (int level = 2; level <= 5; ++level) {
      EXPECT_LE(quadric[level].not_ok, plain[level].not_ok) << abc.transpose() << " " << level;
      if (sphere) {
        // Exact on a sphere (the one ring: 2.7e-2 .. 4.3e-4).
        EXPECT_LT(quadric[level].curvature.max, 1e-11) << "level " << level;
        EXPECT_LT(quadric[level].projection.max, 1e-13) << "level " << level;
      } else if (level >= 4) {
        // Resolved ellipsoids: third-order normals and placement (measured
        // ratios 0.03-0.12 and 0.07-0.26 against the one ring).
        EXPECT_LT(quadric[level].normal.max, 0.2 * plain[level].normal.max)
            << abc.transpose() << " level " << level;
        EXPECT_LT(quadric[level].projection.max, 0.5 * plain[level].projection.max)
            << abc.transpose() << " level " << level;
      }
    }
  }
}

}  // namespace
}  // namespace asmesh
