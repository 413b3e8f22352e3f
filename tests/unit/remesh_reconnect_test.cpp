// Reconnection (A.1) with the valence band (remesh/reconnect.hpp,
// docs/remesher.md "Valence band"): what the band changes against the
// paper's criterion, that no flip it takes is undone by the reverse test,
// and what it does for a refinement's valences and edge spread.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "asmesh/asmesh.h"

#include "core/generators.hpp"
#include "remesh/node_state.hpp"
#include "remesh/reconnect.hpp"
#include "remesh/restructure.hpp"
#include "remesh_test_util.hpp"

namespace asmesh {
namespace {

// A level-3 icosphere with a fifth of its edges flipped at random (Nc 4 to
// 9 or so) and its nodes moved by up to `amount` of an edge (then back onto
// the sphere): every kind of quad.
SurfaceMesh jittered_sphere(double amount, unsigned seed) {
  SurfaceMesh m = make_sphere(3, 1.0, Vec3::Zero());
  std::mt19937 rng(seed);
  std::uniform_int_distribution<index_t> pick(0, 3 * m.face_slots() - 1);
  for (index_t i = 0; i < m.face_slots() * 3 / 10; ++i) {
    const index_t h = pick(rng);
    const index_t n1 = m.to(SurfaceMesh::next(h)), n2 = m.to(SurfaceMesh::next(m.opposite(h)));
    const Vec3 &x1 = m.position(n1), &x2 = m.position(n2), &x3 = m.position(m.from(h)),
               &x4 = m.position(m.to(h));
    // Both new triangles (n3, n2, n1) and (n4, n1, n2) must face outward.
    if ((x2 - x3).cross(x1 - x3).dot(x3) <= 0 || (x1 - x4).cross(x2 - x4).dot(x4) <= 0) continue;
    if (m.valence(m.from(h)) > 4 && m.valence(m.to(h)) > 4) m.flip(h);
  }
  std::uniform_real_distribution<double> u(-1, 1);
  const double h = amount * test::mean_edge(m);
  for (index_t v = 0; v < m.vertex_count(); ++v)
    m.set_position(v, (m.position(v) + h * Vec3(u(rng), u(rng), u(rng))).normalized());
  return m;
}

// Decrease of sum (Nc - 6)^2 over the four nodes that flipping h brings, halved.
int valence_gain(const SurfaceMesh& m, index_t h) {
  const index_t o = m.opposite(h);
  const index_t n3 = m.from(h), n4 = m.to(h);
  const index_t n1 = m.to(SurfaceMesh::next(h)), n2 = m.to(SurfaceMesh::next(o));
  return m.valence(n3) + m.valence(n4) - m.valence(n1) - m.valence(n2) - 2;
}

NodeState flat_state(const SurfaceMesh& m) {
  NodeState s;
  s.resize(m.vertex_slots());  // kappa 0: the curvature bound never binds here
  return s;
}

TEST(RemeshReconnect, BandChangesOnlyFlipsThatMoveValencesTowardsOrAwayFromSix) {
  ReconnectOptions paper, band;
  paper.valence_band = 0;
  ASSERT_GT(band.valence_band, 0);  // the default
  long gained = 0, kept = 0, same = 0;
  for (unsigned seed : {1u, 2u, 3u}) {
    const SurfaceMesh m = jittered_sphere(0.35, seed);
    const NodeState s = flat_state(m);
    for (index_t h = 0; h < 3 * m.face_slots(); ++h) {
      if (m.from(h) > m.to(h)) continue;
      const bool p = should_flip(m, s, h, paper), b = should_flip(m, s, h, band);
      if (b && !p) {
        EXPECT_GT(valence_gain(m, h), 0) << "edge of half-edge " << h;
        ++gained;
      } else if (p && !b) {
        EXPECT_LT(valence_gain(m, h), 0) << "edge of half-edge " << h;
        ++kept;
      } else {
        ++same;
      }
    }
  }
  // Both kinds occur on these meshes, and most edges are decided alike.
  EXPECT_GT(gained, 0);
  EXPECT_GT(kept, 0);
  EXPECT_GT(same, 10 * (gained + kept));
}

TEST(RemeshReconnect, NoFlipOfTheBandIsUndoneByTheReverseTest) {
  ReconnectOptions band;
  long flips = 0;
  for (unsigned seed : {4u, 5u, 6u}) {
    SurfaceMesh m = jittered_sphere(0.35, seed);
    NodeState s = flat_state(m);
    for (index_t h = 0; h < 3 * m.face_slots(); ++h) {
      if (m.face_deleted(SurfaceMesh::face_of(h)) || !should_flip(m, s, h, band)) continue;
      const index_t n1 = m.to(SurfaceMesh::next(h)), n2 = m.to(SurfaceMesh::next(m.opposite(h)));
      ASSERT_TRUE(m.flip(h));
      ++flips;
      const index_t back = m.find_halfedge(n1, n2);
      ASSERT_NE(back, kInvalid);
      EXPECT_FALSE(should_flip(m, s, back, band)) << "flip " << flips << " is undone";
      EXPECT_FALSE(should_flip(m, s, m.opposite(back), band));
    }
    EXPECT_EQ(m.check_consistency(), "");
  }
  EXPECT_GT(flips, 20);
}

// The refinement of the 162-node icosphere to alpha 0.2 (about 366 nodes):
// with (A.1) alone the additions' Nc 5 and 7 pairs stay (std l/l0 0.120,
// 98.6 % Nc 5-7 on 2026-12-23, Release; 0.113 and 98.7 % in the sanitizers'
// build); with the band 0.095 / 0.104 and 100 %.
TEST(RemeshReconnect, BandGivesARefinementRegularValences) {
  Params paper = test::params(0.2);
  paper.set(ASM_PARAM_VALENCE_BAND, 0, ASM_PARAM_TYPE_DOUBLE);
  SurfaceMesh a = make_sphere(2, 1.0, Vec3::Zero()), b = a;
  RestructureReport ra, rb;
  ra = restructure(a, paper, {}, {}, &ra);
  rb = restructure(b, test::params(0.2), {}, {}, &rb);
  ASSERT_TRUE(ra.converged && rb.converged) << test::describe(ra) << "\n" << test::describe(rb);
  const test::Quality qa = test::quality(a, 0.2), qb = test::quality(b, 0.2);
  EXPECT_GE(qb.frac_nc_5_7, 0.99) << test::describe(qb);
  EXPECT_GT(qb.frac_nc_5_7, qa.frac_nc_5_7) << test::describe(qa) << test::describe(qb);
  EXPECT_LT(qb.std_ratio, qa.std_ratio) << test::describe(qa) << test::describe(qb);
  EXPECT_NEAR(b.vertex_count(), a.vertex_count(), 0.03 * a.vertex_count());
}

TEST(RemeshReconnect, ValenceBandKeyHasItsBoundsAndDefault) {
  asm_params* p = nullptr;
  ASSERT_EQ(asm_params_create(&p), ASM_OK);
  double v = -1;
  EXPECT_EQ(asm_params_get_double(&v, p, ASM_PARAM_VALENCE_BAND), ASM_OK);
  EXPECT_EQ(v, ReconnectOptions{}.valence_band);
  for (double bad : {-0.01, 1.01, std::nan("")}) {
    EXPECT_EQ(asm_params_set_double(p, ASM_PARAM_VALENCE_BAND, bad), ASM_E_INVALID_ARGUMENT) << bad;
    EXPECT_NE(std::string(asm_last_error()).find("valence_band"), std::string::npos);
  }
  EXPECT_EQ(asm_params_get_double(&v, p, ASM_PARAM_VALENCE_BAND), ASM_OK);
  EXPECT_EQ(v, 0.25);  // unchanged by the refused values
  EXPECT_EQ(asm_params_set_double(p, ASM_PARAM_VALENCE_BAND, 0.0), ASM_OK);
  asm_params_destroy(p);
}

}  // namespace
}  // namespace asmesh
