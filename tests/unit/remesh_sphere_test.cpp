// Restructuring a sphere: node counts of Sec. 3 (alpha 0.3 -> 162, 0.2 -> 362),
// mesh quality, surface drift, and coarsening without locking.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "core/generators.hpp"
#include "remesh/restructure.hpp"
#include "remesh_test_util.hpp"

namespace asmesh {
namespace {

TEST(RemeshSphere, Alpha03Gives162Nodes) {
  SurfaceMesh m = make_sphere(3, 1.0, Vec3::Zero());
  const RestructureReport r = restructure(m, test::params(0.3));
  EXPECT_TRUE(r.converged);
  EXPECT_NEAR(m.vertex_count(), 162, 0.05 * 162) << test::describe(r);
  EXPECT_EQ(m.check_consistency(), "");
}

TEST(RemeshSphere, Alpha02Gives362Nodes) {
  SurfaceMesh m = make_sphere(3, 1.0, Vec3::Zero());
  const RestructureReport r = restructure(m, test::params(0.2));
  EXPECT_NEAR(m.vertex_count(), 362, 0.05 * 362) << test::describe(r);
  EXPECT_NEAR(m.vertex_count(), r.target_nodes, 0.1 * r.target_nodes);
}

TEST(RemeshSphere, Quality) {
  SurfaceMesh m = make_sphere(4, 1.0, Vec3::Zero());
  const RestructureReport r = restructure(m, test::params(0.2));
  const test::Quality q = test::quality(m, 0.2);
  EXPECT_LE(q.std_ratio, 0.15) << test::describe(r) << test::describe(q);
  EXPECT_GE(q.frac_nc_5_7, 0.97) << test::describe(q);
  EXPECT_GT(q.min_angle_deg, 20.0) << test::describe(q);
}

TEST(RemeshSphere, NodesStayOnTheSurface) {
  SurfaceMesh m = make_sphere(4, 1.0, Vec3::Zero());
  restructure(m, test::params(0.2));
  double worst = 0;
  for (index_t v = 0; v < m.vertex_count(); ++v)
    worst = std::max(worst, std::abs(m.position(v).norm() - 1.0));
  EXPECT_LT(worst, 1e-4);
}

TEST(RemeshSphere, RestructuringAgainChangesLittle) {
  SurfaceMesh m = make_sphere(3, 1.0, Vec3::Zero());
  restructure(m, test::params(0.2));
  const index_t n1 = m.vertex_count();
  const double v1 = m.volume(-1), a1 = m.area(-1);
  const RestructureReport r = restructure(m, test::params(0.2));
  EXPECT_LE(std::abs(m.vertex_count() - n1), 0.01 * n1 + 0.5) << test::describe(r);
  // A node more or less changes the polyhedral volume by its chordal error,
  // ~1.5 % / N (docs/remesher.md); the node positions themselves stay put.
  const double tol = 1e-4 + 1.5 * 0.015 * std::abs(m.vertex_count() - n1) / n1;
  EXPECT_LT(std::abs(m.volume(-1) / v1 - 1), tol) << n1 << " -> " << m.vertex_count() << " " << test::describe(r);
  EXPECT_LT(std::abs(m.area(-1) / a1 - 1), tol);
}

// A regular mesh with all edges at 0.7 of the target must coarsen (edge-length
// collapse rules lock here: every collapse would create an edge > 4/3 l0).
TEST(RemeshSphere, CoarsensFromSevenTenthsOfTarget) {
  SurfaceMesh m = make_sphere(3, 1.0, Vec3::Zero());
  const double alpha = test::mean_edge(m) / 0.7;  // L = 1 on the unit sphere
  const index_t n0 = m.vertex_count();
  RestructureReport r;
  try {
    r = restructure(m, test::params(alpha), {}, {}, &r);
  } catch (const Error& e) {
    // Known open issue (docs/remesher.md): eq. (11) may not be reached; the
    // mesh is swapped in and valid, which is what this test checks.
    EXPECT_EQ(e.status(), ASM_E_NOT_CONVERGED) << e.what();
  }
  EXPECT_EQ(m.check_consistency(), "");
  EXPECT_LT(m.vertex_count(), 0.6 * n0) << test::describe(r);
  EXPECT_NEAR(m.vertex_count(), r.target_nodes, 0.1 * r.target_nodes) << test::describe(r);
}

}  // namespace
}  // namespace asmesh
