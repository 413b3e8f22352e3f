// restructure_rounds (remesh/restructure_rounds.hpp): when it repeats a
// round, when it stops, how it merges the reports, and what it does with a
// failing round. Rounds are scripted here; the real ones are checked through
// the C API (c.restructure: test_again_changes_little_on_ellipsoids,
// test_failed_round_keeps_the_mesh).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/error.hpp"
#include "remesh/restructure_rounds.hpp"

using namespace asmesh;

namespace {

RestructureReport round_report(index_t in, index_t out, long added, long removed) {
  RestructureReport r;
  r.nodes_in = in;
  r.nodes_out = out;
  r.added = added;
  r.removed = removed;
  r.passes = 2;
  r.seconds = 0.5;
  r.energy_before = static_cast<double>(in);
  r.energy_after = static_cast<double>(out);
  r.converged = true;
  return r;
}

}  // namespace

TEST(RestructureRounds, RepeatsWhileARoundChangesMoreThanOnePercent) {
  // 1000 -> 400 (a big change), 400 -> 404 (+6 -2 = 8 > 4.04), 404 -> 404.
  const std::vector<RestructureReport> script = {
      round_report(1000, 400, 0, 600), round_report(400, 404, 6, 2), round_report(404, 404, 0, 0)};
  std::size_t calls = 0;
  const RestructureReport r = restructure_rounds(
      5, [&](RestructureReport*) { return script.at(calls++); }, nullptr);
  EXPECT_EQ(calls, 3u);
  EXPECT_EQ(r.nodes_in, 1000);
  EXPECT_EQ(r.nodes_out, 404);
  EXPECT_EQ(r.added, 6);
  EXPECT_EQ(r.removed, 602);
  EXPECT_EQ(r.passes, 6);
  EXPECT_DOUBLE_EQ(r.seconds, 1.5);
  EXPECT_DOUBLE_EQ(r.energy_before, 1000.0);
  EXPECT_DOUBLE_EQ(r.energy_after, 404.0);
  // nodes_out = nodes_in + added - removed holds for the merged report.
  EXPECT_EQ(r.nodes_in + r.added - r.removed, r.nodes_out);
}

TEST(RestructureRounds, StopsAfterARoundThatChangedLittleAndAtTheCap) {
  std::size_t calls = 0;
  restructure_rounds(
      5, [&](RestructureReport*) { return (++calls, round_report(500, 500, 3, 2)); }, nullptr);
  EXPECT_EQ(calls, 1u);  // 5 <= 1 % of 500: one round
  calls = 0;
  restructure_rounds(
      3, [&](RestructureReport*) { return (++calls, round_report(500, 500, 30, 30)); }, nullptr);
  EXPECT_EQ(calls, 3u);  // never little: the cap
  calls = 0;
  restructure_rounds(
      1, [&](RestructureReport*) { return (++calls, round_report(500, 600, 100, 0)); }, nullptr);
  EXPECT_EQ(calls, 1u);
}

TEST(RestructureRounds, APassCapIsFollowedByAnotherRound) {
  // Round 1 reaches its cap (1000 -> 400), round 2 converges (400 -> 404).
  std::size_t calls = 0;
  const RestructureReport r = restructure_rounds(
      3,
      [&](RestructureReport* f) {
        if (calls++ == 0) {
          *f = round_report(1000, 400, 0, 600);
          f->converged = false;
          throw Error(ASM_E_NOT_CONVERGED, "pass cap");
        }
        return round_report(400, 400, 0, 0);
      },
      nullptr);
  EXPECT_EQ(calls, 2u);
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.nodes_in, 1000);
  EXPECT_EQ(r.nodes_out, 400);
  EXPECT_EQ(r.removed, 600);
  EXPECT_EQ(r.passes, 4);
}

TEST(RestructureRounds, AFailedRoundAfterACapKeepsTheCappedResult) {
  std::size_t calls = 0;
  RestructureReport on_failure;
  try {
    restructure_rounds(
        3,
        [&](RestructureReport* f) -> RestructureReport {
          if (calls++ == 0) {
            *f = round_report(1000, 400, 0, 600);
            f->converged = false;
            throw Error(ASM_E_NOT_CONVERGED, "pass cap of round 1");
          }
          throw Error(ASM_E_INVALID_MESH, "folded");
        },
        &on_failure);
    FAIL() << "no exception";
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), ASM_E_NOT_CONVERGED);
    EXPECT_STREQ(e.what(), "pass cap of round 1");
  }
  EXPECT_EQ(calls, 2u);
  EXPECT_EQ(on_failure.nodes_out, 400);
  EXPECT_EQ(on_failure.passes, 2);
}

TEST(RestructureRounds, NotConvergedInTheLastRoundReportsAllRounds) {
  // Round 1 converges with a big change; rounds 2 and 3 reach their caps.
  std::size_t calls = 0;
  RestructureReport on_failure;
  try {
    restructure_rounds(
        3,
        [&](RestructureReport* f) {
          const index_t in = calls == 0 ? 1000 : 400 + 3 * static_cast<index_t>(calls - 1);
          if (calls++ == 0) return round_report(in, 400, 0, 600);
          *f = round_report(in, in + 3, 3, 0);
          f->converged = false;
          throw Error(ASM_E_NOT_CONVERGED, "pass cap of round " + std::to_string(calls));
        },
        &on_failure);
    FAIL() << "no exception";
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), ASM_E_NOT_CONVERGED);
    EXPECT_STREQ(e.what(), "pass cap of round 3");
  }
  EXPECT_EQ(calls, 3u);
  EXPECT_EQ(on_failure.nodes_in, 1000);
  EXPECT_EQ(on_failure.nodes_out, 406);
  EXPECT_EQ(on_failure.added, 6);
  EXPECT_EQ(on_failure.removed, 600);
  EXPECT_EQ(on_failure.nodes_in + on_failure.added - on_failure.removed, on_failure.nodes_out);
  EXPECT_EQ(on_failure.passes, 6);
  EXPECT_FALSE(on_failure.converged);
}

TEST(RestructureRounds, OtherErrorsPropagateUnchanged) {
  std::size_t calls = 0;
  RestructureReport on_failure = round_report(7, 7, 0, 0);
  try {
    restructure_rounds(
        3,
        [&](RestructureReport*) -> RestructureReport {
          if (calls++ == 0) return round_report(1000, 400, 0, 600);
          throw Error(ASM_E_LIMIT, "node cap");
        },
        &on_failure);
    FAIL() << "no exception";
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), ASM_E_LIMIT);
  }
  EXPECT_EQ(calls, 2u);
  EXPECT_EQ(on_failure.nodes_in, 7);  // untouched: only ASM_E_NOT_CONVERGED reports
}
