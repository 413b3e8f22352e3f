// soak.short (issue #6, item 5): the first stretch of each soak run of
// docs/reliability.md ("Long runs"), failing if mesh quality or volume leave
// bounds taken from the full 10,000-step runs (bench_soak_restructure, the
// same scenarios as `asmesh simulate`; tests/soak/soak.hpp). The scenarios
// are the same code with the same parameters, so this test is the first
// steps of those runs. Two kinds of bound:
//  - mesh quality at every sample: the remesher's quality specification
//    (issue #3: std l/l0 <= 0.15, smallest angle > 20 degrees, every
//    valence >= 5; here also l/l0 within 0.5 .. 2 and valence <= 9), and a
//    node count at most 5 % above the most any long run had. These do not
//    depend on the trajectory: the trajectory does depend on round-off (a
//    build without -march=native, or the sanitizers' -O2 build, follows
//    another realization, whose envelope differs in the third digit from the
//    runs' -- bounds fitted to one realization's envelope failed on another
//    on 2026-12-18 with nothing drifting);
//  - volume and shape drift: per period, the fastest average drift of the
//    long runs, rounded outward, so the test fails when a change makes the
//    surface drift faster than it ever did.
// The long runs' envelopes are kept in the comments below for reference.
// When the remesher changes on purpose, rerun the long runs (commands in
// docs/reliability.md) and update the drift bounds here.
//
//   soak_short_test [cycle|fixed|drop ...]   (default: all three)
#include <cstdio>
#include <cstring>
#include <string>

#include "soak.hpp"

namespace {

int failures = 0;

void expect(bool ok, const char* scenario, long step, const char* what, double value,
            const char* op, double bound) {
  if (ok) return;
  ++failures;
  std::fprintf(stderr, "soak.short FAILED: %s, step %ld: %s = %.6g, must be %s %.6g\n", scenario,
               step, what, value, op, bound);
}

// Quality bounds every sample must meet.
struct Quality {
  double std_max;    // edge ratio l/l0: standard deviation
  double ratio_min;  // smallest l/l0
  double ratio_max;  // largest l/l0
  double angle_min;  // smallest triangle angle, degrees
  int valence_lo, valence_hi;
  long nodes_hi;  // most nodes (fewer are not checked: the count after the first
                  // restructuring is round-off dependent, e.g. the fixed point has
                  // 399..410 nodes in five builds and library states)
};

void check_quality(const char* scenario, const soak::Sample& s, const Quality& b) {
  expect(s.ratio_std <= b.std_max, scenario, s.step, "std l/l0", s.ratio_std, "<=", b.std_max);
  expect(s.ratio_min >= b.ratio_min, scenario, s.step, "min l/l0", s.ratio_min, ">=", b.ratio_min);
  expect(s.ratio_max <= b.ratio_max, scenario, s.step, "max l/l0", s.ratio_max, "<=", b.ratio_max);
  expect(s.min_angle >= b.angle_min, scenario, s.step, "min angle", s.min_angle, ">=", b.angle_min);
  expect(s.valence_min >= b.valence_lo, scenario, s.step, "smallest valence", s.valence_min,
         ">=", b.valence_lo);
  expect(s.valence_max <= b.valence_hi, scenario, s.step, "largest valence", s.valence_max,
         "<=", b.valence_hi);
  expect(s.nodes <= b.nodes_hi, scenario, s.step, "nodes", static_cast<double>(s.nodes),
         "<=", static_cast<double>(b.nodes_hi));
}

// ---- strain cycle: 2 periods (500 steps), quality every 25 steps ----------
//
// The bounds come from long runs (docs/reliability.md, "Long runs"):
// `bench_soak_restructure cycle 10000 250 25` (40 periods, quality probed
// every 25 steps: 400 probes) of the library with the quadric frozen-surface
// fits (docs/remesher.md, "Quadric fits"), built with and without
// -march=native (round-off differs, so each is another realization of the
// same process; CI machines of another CPU give others again), 2026-12-18.
// Over every phase of the cycle the worst of them: std l/l0 0.1377, l/l0
// 0.6230..1.4989, min angle 28.20 deg, valence 5..9, 162..404 nodes. At the
// period ends the volume and the shape drift (an open finding); the fastest
// average drift, max over period ends k of (drift at k) / k, was 1.213e-3
// per period in |V/V0 - 1| (at k = 40), 3.14e-3 in max | |x - c| - 1 | (k =
// 1) and 5.917e-3 in |aspect - 1| (k = 2). The test checks the drift at its
// last period end (k = 2) against k times those rates (rounded outward in
// the last printed digit). (The one-ring fits before gave 1.300e-3, 4.59e-3
// and 4.60e-3 over three realizations.) The relaxation's cheaper steps of
// 2026-12-23 (session 10, commit 1fb25c5: projections to 1e-7, lagged
// targets; the same runs on ca7779f, with and without -march=native) gave
// 1.019e-3 / 1.064e-3 in |V/V0 - 1| (k = 40), 3.82e-3 / 2.87e-3 in the
// sphere error (k = 1) and 3.77e-3 / 2.51e-3 in |aspect - 1| (k = 3); over
// every probe std l/l0 <= 0.1299, l/l0 0.6501..1.4810, min angle >= 29.52
// deg, valence 5..8, 165..403 nodes. The sphere rate is the fastest of all
// runs: its bound is that one's.
constexpr long kCycleSteps = 2 * soak::kCycleStepsPerPeriod;
constexpr Quality kCycleQuality{0.15, 0.5, 2.0, 20.0, 5, 9, 424};  // 404 nodes in the runs
constexpr double kCycleVolumePerPeriod = 1.214e-3;
constexpr double kCycleSpherePerPeriod = 3.83e-3;
constexpr double kCycleAspectPerPeriod = 5.92e-3;

bool run_cycle() {
  long not_converged = 0;
  std::string error;
  soak::Envelope envelope;
  soak::print_header(stdout);
  const bool ok = soak::run_strain_cycle(
      kCycleSteps, soak::kCycleStepsPerPeriod, 25,
      [](const soak::Sample& s) { soak::print_sample(stdout, s); },
      [&](const soak::Sample& s) {
        envelope.add(s);
        check_quality("cycle", s, kCycleQuality);
        if (s.step != kCycleSteps) return;
        const double k = static_cast<double>(s.step / soak::kCycleStepsPerPeriod);
        expect(std::abs(s.volume_change) <= k * kCycleVolumePerPeriod, "cycle", s.step, "|dV/V|",
               std::abs(s.volume_change), "<=", k * kCycleVolumePerPeriod);
        expect(s.sphere_error <= k * kCycleSpherePerPeriod, "cycle", s.step, "max | |x - c| - 1 |",
               s.sphere_error, "<=", k * kCycleSpherePerPeriod);
        expect(std::abs(s.aspect - 1) <= k * kCycleAspectPerPeriod, "cycle", s.step, "|aspect - 1|",
               std::abs(s.aspect - 1), "<=", k * kCycleAspectPerPeriod);
      },
      &not_converged, &error);
  if (!ok) std::fprintf(stderr, "soak.short FAILED: cycle: %s\n", error.c_str());
  envelope.not_converged = not_converged;
  soak::print_envelope(stdout, "cycle, every probe", envelope);
  expect(not_converged == 0, "cycle", kCycleSteps, "restructurings not converged",
         static_cast<double>(not_converged), "==", 0);
  return ok;
}

// ---- fixed point: 200 restructurings of the strained surface -------------
//
// Long runs (`bench_soak_restructure fixed 10000 ...`, A and B; 1000 calls
// of B without -march=native): in each, from at most the fifth call on,
// every call leaves the mesh's statistics as they were (to the 4 digits
// printed; to round-off, see same_statistics) to the last call, and every
// call converged. The fixed points differ between them (A: 405 nodes, min angle 33.13 deg, l/l0
// 0.7200..1.3690; B: 409, 31.13, 0.7401..1.3996; B without -march=native: 408, 30.95,
// 0.6681..1.3573); before the first call std l/l0 is at most 0.1184 and
// |V/V0 - 1| stays below 4.211e-05 (one-ring frozen-surface fits). With the
// quadric fits (`fixed 1000 100`, with and without -march=native,
// 2026-12-18) the first call already reaches the fixed point (403 / 409
// nodes, min angle 34.80 / 35.33 deg, l/l0 0.6910..1.3660 / 0.7180..1.3632,
// V unchanged to the digits printed); on ca7779f (2026-12-23) the fixed
// point from the first call too (405 / 403 nodes, min angle 32.72 / 34.85,
// |V/V0 - 1| 0 / 1.204e-5). The test demands a fixed point from
// call 5 to 200, the quality specification, and that volume bound.
constexpr long kFixedRepeats = 200;
constexpr Quality kFixedQuality{0.15, 0.5, 2.0, 20.0, 5, 9, 431};  // 410 nodes in the runs
constexpr double kFixedVolume = 4.212e-5;

// Same statistics to round-off: node and valence counts equal, the rest
// within 1e-9 relative (1e-12 absolute for V/V0 - 1). (The fixed point is
// not bit for bit: the statistics still change in their last bits between
// calls, e.g. std l/l0 by 3e-17 between calls 2 and 10.)
bool same_statistics(const soak::Sample& a, const soak::Sample& b) {
  auto close = [](double x, double y) { return std::abs(x - y) <= 1e-9 * std::abs(y); };
  bool same = a.nodes == b.nodes && close(a.ratio_mean, b.ratio_mean) &&
              close(a.ratio_std, b.ratio_std) && close(a.ratio_min, b.ratio_min) &&
              close(a.ratio_max, b.ratio_max) && close(a.min_angle, b.min_angle) &&
              close(a.max_angle, b.max_angle) &&
              std::abs(a.volume_change - b.volume_change) <= 1e-12;
  for (int k = 0; k < ASM_VALENCE_BINS; ++k) same = same && a.valence[k] == b.valence[k];
  return same;
}

bool run_fixed() {
  long not_converged = 0;
  std::string error;
  soak::Sample at5;
  soak::Envelope envelope;
  soak::print_header(stdout);
  const bool ok = soak::run_fixed_point(
      kFixedRepeats, 5,
      [&](const soak::Sample& s) {
        envelope.add(s);
        if (s.step == 0 || s.step % 50 == 0) soak::print_sample(stdout, s);
        check_quality("fixed", s, kFixedQuality);
        expect(std::abs(s.volume_change) <= kFixedVolume, "fixed", s.step, "|dV/V|",
               std::abs(s.volume_change), "<=", kFixedVolume);
        if (s.step == 5) at5 = s;
        if (s.step > 5)
          expect(same_statistics(s, at5), "fixed", s.step,
                 "statistics equal to those after call 5 (0 = no)", 0, "==", 1);
      },
      &not_converged, &error);
  if (!ok) std::fprintf(stderr, "soak.short FAILED: fixed: %s\n", error.c_str());
  envelope.not_converged = not_converged;
  soak::print_envelope(stdout, "fixed", envelope);
  expect(not_converged == 0, "fixed", kFixedRepeats, "restructurings not converged",
         static_cast<double>(not_converged), "==", 0);
  return ok;
}

// ---- drop in shear: 300 steps (t = 0 .. ~3.3), quality every 25 steps -----
//
// Long runs: `bench_soak_restructure drop 10000 25` (the run of `asmesh
// simulate --flow shear --ca 0.3 --lambda 1 --alpha 0.2 --level 3 --threads
// 1`, quality every 25 steps, 401 samples over t = 0 .. 76) of A and B, and
// 2000 steps of B without -march=native, all with the one-ring fits; with
// the quadric fits (docs/remesher.md, "Quadric fits"; the solver's and the
// frozen surface's), `drop 2000 25` with and without -march=native (81
// samples each, t = 0 .. 16). The worst of them: std l/l0 0.1159, l/l0
// 0.6745..1.4579, min angle 29.64 deg, valence 5..8, 367..584 nodes,
// |V/V0 - 1| (polyhedral, against the restructured sphere: it follows the
// node count) 3.274e-3 (quadric, without -march=native; 2.950e-3 with the
// one ring); every restructuring converged. The worst values come from the
// transient (t < 8), which the short run covers in part; the steady state
// after t = 16 stays inside them. The volume bound: that value rounded
// outward. (On ca7779f, 2026-12-23, `drop 2000 25` with and without
// -march=native: std l/l0 <= 0.1021, l/l0 0.6791..1.3616, min angle >=
// 30.69, valence 5..8, 366..572 nodes, |V/V0 - 1| <= 3.204e-3.)
constexpr long kDropSteps = 300;
constexpr Quality kDropQuality{0.15, 0.5, 2.0, 20.0, 5, 9, 613};  // 584 nodes in the runs
constexpr double kDropVolume = 3.275e-3;

bool run_drop() {
  long not_converged = 0;
  std::string error;
  soak::Envelope envelope;
  soak::print_header(stdout);
  const bool ok = soak::run_drop_shear(
      kDropSteps, 25,
      [&](const soak::Sample& s) {
        envelope.add(s);
        soak::print_sample(stdout, s);
        check_quality("drop", s, kDropQuality);
        expect(std::abs(s.volume_change) <= kDropVolume, "drop", s.step, "|dV/V|",
               std::abs(s.volume_change), "<=", kDropVolume);
      },
      &not_converged, &error);
  if (!ok) std::fprintf(stderr, "soak.short FAILED: drop: %s\n", error.c_str());
  envelope.not_converged = not_converged;
  soak::print_envelope(stdout, "drop", envelope);
  expect(not_converged == 0, "drop", kDropSteps, "restructurings not converged",
         static_cast<double>(not_converged), "==", 0);
  return ok;
}

}  // namespace

int main(int argc, char** argv) {
  bool ok = true;
  for (const char* which : {"cycle", "fixed", "drop"}) {
    bool wanted = argc == 1;
    for (int i = 1; i < argc; ++i) wanted = wanted || std::strcmp(argv[i], which) == 0;
    if (!wanted) continue;
    std::printf("soak.short: %s\n", which);
    if (!std::strcmp(which, "cycle")) ok = run_cycle() && ok;
    if (!std::strcmp(which, "fixed")) ok = run_fixed() && ok;
    if (!std::strcmp(which, "drop")) ok = run_drop() && ok;
  }
  if (!ok || failures > 0) {
    std::fprintf(stderr, "soak.short: FAILED (%d bounds exceeded)\n", failures);
    return 1;
  }
  std::printf("soak.short: every sample within the bounds\n");
  return 0;
}
