#include "remesh/restructure_rounds.hpp"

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
  // The first round's ASM_E_NOT_CONVERGED leaves with its own report.
  RestructureReport last = round(report_on_failure);
  RestructureReport total = last;
  for (int k = 1; k < max_rounds && !changed_little(last); ++k) {
    RestructureReport failed;
    try {
      last = round(&failed);
    } catch (const Error& e) {
      if (e.status() == ASM_E_NOT_CONVERGED && report_on_failure) {
        merge_rounds(total, failed);
        *report_on_failure = total;
      }
      throw;
    }
    merge_rounds(total, last);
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
