#include "remesh/restructure_rounds.hpp"

#include <string>

#include "core/error.hpp"

namespace asmesh {

bool changed_little(const RestructureReport& r) {
  return static_cast<double>(r.added + r.removed) <=
         kStableChange * static_cast<double>(r.nodes_out);
}

void merge_rounds(RestructureReport& total, const RestructureReport& next) {
  const index_t nodes_in = total.nodes_in;
  const double energy_before = total.energy_before;
  RestructureReport merged = next;
  merged.nodes_in = nodes_in;
  merged.energy_before = energy_before;
  merged.added += total.added;
  merged.removed += total.removed;
  merged.flips += total.flips;
  merged.blocked_subtractions += total.blocked_subtractions;
  merged.repairs += total.repairs;
  merged.passes += total.passes;
  merged.relax_iterations += total.relax_iterations;
  merged.seconds += total.seconds;
  merged.seconds_setup += total.seconds_setup;
  merged.seconds_relax += total.seconds_relax;
  merged.seconds_reconnect += total.seconds_reconnect;
  merged.seconds_add += total.seconds_add;
  merged.seconds_subtract += total.seconds_subtract;
  merged.seconds_cleanup += total.seconds_cleanup;
  merged.seconds_finish += total.seconds_finish;
  total = merged;
}

RestructureReport restructure_rounds(
    int max_rounds, const std::function<RestructureReport(RestructureReport*)>& round,
    RestructureReport* report_on_failure) {
  // One round; a pass cap reached (ASM_E_NOT_CONVERGED: the valid,
  // restructured mesh is in place) yields its report and message.
  std::string capped;
  const auto run = [&](RestructureReport& out) {
    RestructureReport failed;
    try {
      out = round(&failed);
      capped.clear();
    } catch (const Error& e) {
      if (e.status() != ASM_E_NOT_CONVERGED) throw;
      out = failed;
      capped = e.what();
    }
  };
  RestructureReport last, total;
  run(last);
  total = last;
  // Another round while the last one changed much or hit its cap: re-frozen
  // on that round's own (valid) output, the passes usually finish.
  for (int k = 1; k < max_rounds && (!capped.empty() || !changed_little(last)); ++k) {
    const bool after_cap = !capped.empty();
    try {
      run(last);
    } catch (const Error&) {
      // A round after a capped one is a try: if its fits refuse the capped
      // round's output (far from equilibrium: a tiny MAX_PASSES), that
      // output stands, as the capped round's ASM_E_NOT_CONVERGED (the mesh
      // is unchanged by the failed round).
      if (!after_cap) throw;
      break;
    }
    merge_rounds(total, last);
  }
  if (!capped.empty()) {
    if (report_on_failure) *report_on_failure = total;
    throw Error(ASM_E_NOT_CONVERGED, capped);
  }
  return total;
}

RestructureReport restructure_stable(SurfaceMesh& mesh, const Params& params,
                                     const RestructureTuning& tuning,
                                     RestructureReport* report_on_failure) {
  return restructure_rounds(
      kMaxRestructureRounds,
      [&](RestructureReport* f) { return restructure(mesh, params, {}, tuning, f); },
      report_on_failure);
}

}  // namespace asmesh
