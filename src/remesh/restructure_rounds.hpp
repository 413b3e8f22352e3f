// Restructuring until the mesh is stable against its own fits.
//
// One restructuring places the nodes by the fits and length scales of its
// input. Where the input is far from the target (a coarse input refined 4x,
// a fine one coarsened), the output's own fits see the surface better than
// the input's did, so a second call on the output still adds or removes
// nodes (measured: up to 12 % from a 162-node 1:1:4 ellipsoid, 26 % on the
// 1:1:4 ellipsoid at alpha 0.3; docs/remesher.md, "Rounds"). The issue's
// criterion is that restructuring a restructured mesh changes under 1 % of
// its nodes, so asm_restructure repeats the call on its own output while
// the last one changed more than that or reached its pass cap, up to a cap
// on rounds. (A cheaper test, the
// output's own node budget against the one it was built to, missed local
// changes: 5 of 52 cases still changed 1.1-2.1 % on the next call; the
// verifying round costs 11-25 % of a 4x refinement.) Each round is a whole
// restructure() (fits, length scales, passes), so nothing of the paper's
// algorithm changes; asm_step does one round per step (the next step's
// call is the next round).
#pragma once

#include <functional>

#include "remesh/restructure.hpp"

namespace asmesh {

/// A round is done when it added and removed at most this share of its output
/// nodes (the "under 1 % of nodes added or removed").
inline constexpr double kStableChange = 0.01;

/// Rounds of asm_restructure (the first included).
inline constexpr int kMaxRestructureRounds = 3;

/// True if `r` changed at most kStableChange of its output nodes.
bool changed_little(const RestructureReport& r);

/// Adds round `next` to `total` (the counts, passes and times summed; the
/// input side from the first round, the output side from the last).
void merge_rounds(RestructureReport& total, const RestructureReport& next);

/// \brief Runs `round` (one restructure() of the current mesh, writing its
///        report on ASM_E_NOT_CONVERGED to the pointer it is given) while the
///        last round changed more than kStableChange of its nodes or reached
///        its pass cap, at most `max_rounds` times; returns the merged report.
/// A round that reaches its pass cap leaves a valid restructured mesh; the
/// next round starts from it with fresh fits (measured: every such first
/// round of the star from 42 and 162 nodes converged in its second round).
/// Only if the last round reached its cap is ASM_E_NOT_CONVERGED thrown
/// (its message), `*report_on_failure` given the merged report; a round
/// after a capped one that fails otherwise ends the rounds the same way,
/// with the capped round's mesh and report (round() leaves the mesh as it
/// was on such errors). Other errors propagate as `round` throws them; the
/// caller restores its mesh if it needs the strong guarantee over all
/// rounds.
RestructureReport restructure_rounds(
    int max_rounds, const std::function<RestructureReport(RestructureReport*)>& round,
    RestructureReport* report_on_failure);

/// \brief asm_restructure's rounds for a mesh without host length scales
///        (benchmarks, tools): restructure_rounds of restructure().
/// Strong guarantee for the first round only: a later round that fails
/// leaves the mesh as the round before left it.
RestructureReport restructure_stable(SurfaceMesh& mesh, const Params& params,
                                     const RestructureTuning& tuning = {},
                                     RestructureReport* report_on_failure = nullptr);

}  // namespace asmesh
