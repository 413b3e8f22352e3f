// The work lists of the restructuring (docs/remesher.md, "O(N): work
// lists"): later passes evaluate, test and count only what changed. Two
// properties keep that honest:
//  - exactness: a pass that changed nothing on the lists is followed by one
//    that first puts every node on every list (RestructureTuning::
//    verify_phase1 adds one at the end of phase 1); if the lists missed a
//    change, that verification pass finds something to do. It must find
//    nothing: no relaxation step (eq. 11 already holds at every node), no
//    flip (A.1), no addition or subtraction (eq. 12);
//  - thread-count independence: one and two threads give the same mesh, bit
//    for bit (the loops over more than kParallelMin nodes run in parallel;
//    the input here is large enough for them).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/generators.hpp"
#include "remesh/node_state.hpp"
#include "remesh/restructure.hpp"
#include "remesh_test_util.hpp"

namespace asmesh {
namespace {

struct Traced {
  RestructureReport report;
  std::vector<PassTrace> passes;
};

Traced run(SurfaceMesh& m, double alpha, int threads = 1, index_t reorder_min = 20000,
           bool verify_phase1 = true, bool verify_phase2 = true) {
  Params p = test::params(alpha);
  p.set(ASM_PARAM_MAX_THREADS, threads, ASM_PARAM_TYPE_INT);
  RestructureTuning tuning;
  tuning.verify_phase1 = verify_phase1;
  tuning.verify_phase2_after_phase1 = verify_phase2;
  tuning.reorder_min_nodes = reorder_min;
  Traced t;
  tuning.on_pass = [&](const PassTrace& pt) { t.passes.push_back(pt); };
  t.report = restructure(m, p, {}, tuning);
  return t;
}

void expect_exact_lists(const Traced& t, const char* what) {
  ASSERT_TRUE(t.report.converged) << what << ": " << test::describe(t.report);
  int checks = 0;
  for (const PassTrace& p : t.passes) {
    if (!p.verification) continue;
    ++checks;
    EXPECT_EQ(p.relax_steps, 0) << what << ", pass " << p.pass;
    EXPECT_EQ(p.flips, 0) << what << ", pass " << p.pass;
    EXPECT_EQ(p.added + p.removed, 0) << what << ", pass " << p.pass;
  }
  // Phase 1 ended with a check (verify_phase1); phase 2 with the one that
  // declared convergence.
  EXPECT_GE(checks, 1) << what;
}

TEST(RemeshWorkLists, VerificationFindsNothingLeft) {
  {
    SurfaceMesh m = make_sphere(2, 1.0, Vec3::Zero());  // refinement
    expect_exact_lists(run(m, 0.2), "sphere 2 -> 0.2");
  }
  {
    SurfaceMesh m = make_sphere(4, 1.0, Vec3::Zero());  // coarsening
    expect_exact_lists(run(m, 0.2), "sphere 4 -> 0.2");
  }
  SurfaceMesh plain = make_ellipsoid(2, Vec3(1, 1, 4), Vec3::Zero());
  expect_exact_lists(run(plain, 0.2), "ellipsoid 1:1:4");
  {
    // The same with the spatial renumbering after every bulk-refinement
    // pass (remesh/reorder.hpp; by default only from 20000 nodes on): the
    // lists and node states follow the new numbering.
    SurfaceMesh m = make_ellipsoid(2, Vec3(1, 1, 4), Vec3::Zero());
    const Traced t = run(m, 0.2, 1, 0);
    expect_exact_lists(t, "ellipsoid 1:1:4, renumbered");
    const test::Quality q = test::quality(m, 0.2);
    EXPECT_LE(q.std_ratio, 0.15) << test::describe(q);
    EXPECT_GT(q.min_angle_deg, 20.0) << test::describe(q);
    EXPECT_EQ(m.check_consistency(), "");
    // It did renumber: the work went in another order, to another mesh.
    EXPECT_FALSE(m.vertex_count() == plain.vertex_count() && m.position(0) == plain.position(0));
  }
}

// A call on an equilibrated mesh (a verifying round of asm_restructure, a
// time step with nothing to do) ends phase 1 with a full check that finds
// nothing; then phase 2's full check, which the default skips, finds
// nothing either, and skipping it gives the same mesh, bit for bit.
TEST(RemeshWorkLists, PhaseTwoCheckAfterAVerifiedPhaseOneFindsNothing) {
  struct Input {
    const char* what;
    SurfaceMesh mesh;
  };
  int exercised = 0;
  for (Input& in :
       std::vector<Input>{{"sphere 3", make_sphere(3, 1.0, Vec3::Zero())},
                          {"sphere 4", make_sphere(4, 1.0, Vec3::Zero())},
                          {"ellipsoid 1:1:4", make_ellipsoid(3, Vec3(1, 1, 4), Vec3::Zero())},
                          {"ellipsoid 1:1:2", make_ellipsoid(3, Vec3(1, 1, 2), Vec3::Zero())}}) {
    SCOPED_TRACE(in.what);
    run(in.mesh, 0.2);  // equilibrate
    SurfaceMesh checked = in.mesh, skipped = in.mesh;
    const Traced a = run(checked, 0.2, 1, 20000, false, true);
    const Traced b = run(skipped, 0.2, 1, 20000, false, false);
    ASSERT_TRUE(a.report.converged && b.report.converged);
    ASSERT_GE(a.passes.size(), 2u);
    const PassTrace& first = a.passes.front();
    if (first.added + first.removed + first.flips != 0) continue;
    ++exercised;
    // Phase 1's first pass was the full check and found nothing: phase 2's
    // check (the last pass) finds nothing as well.
    const PassTrace& last = a.passes.back();
    EXPECT_EQ(last.phase, 2);
    EXPECT_EQ(last.relax_steps + last.flips + last.added + last.removed, 0);
    EXPECT_EQ(b.passes.size(), a.passes.size() - 1);
    ASSERT_EQ(checked.vertex_count(), skipped.vertex_count());
    for (index_t v = 0; v < checked.vertex_slots(); ++v)
      EXPECT_EQ(checked.position(v), skipped.position(v));
  }
  // Most inputs were equilibrated by the first call (whether a second call
  // changes a node depends on round-off: docs/remesher.md, "Rounds").
  EXPECT_GE(exercised, 2);
}

TEST(RemeshWorkLists, SameMeshForOneAndTwoThreads) {
  // 2562 nodes refined to ~7000: the later passes move and count more
  // than kParallelMin nodes.
  SurfaceMesh a = make_sphere(4, 1.0, Vec3::Zero());
  SurfaceMesh b = a;
  const Traced ta = run(a, 0.045, 1);
  const Traced tb = run(b, 0.045, 2);
  ASSERT_GT(a.vertex_count(), kParallelMin + 2000);
  ASSERT_EQ(a.vertex_count(), b.vertex_count()) << test::describe(ta.report) << "\n"
                                                << test::describe(tb.report);
  ASSERT_EQ(a.face_count(), b.face_count());
  for (index_t v = 0; v < a.vertex_slots(); ++v) ASSERT_EQ(a.position(v), b.position(v)) << v;
  for (index_t f = 0; f < a.face_slots(); ++f)
    for (int k = 0; k < 3; ++k) ASSERT_EQ(a.corner(f, k), b.corner(f, k)) << f;
  EXPECT_EQ(ta.report.passes, tb.report.passes);
}

}  // namespace
}  // namespace asmesh
