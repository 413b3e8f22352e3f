// Soak runs (issue #6, item 5): a surface in axisymmetric strain,
// restructured again and again, must not drift in quality or volume.
//
//   bench_soak_restructure [cycle|cycle-normal|fixed|drop] [N=10000] [EVERY=1000] [PROBE=25]
//
// cycle (default): N steps of the periodic strain of tests/soak/soak.hpp
//   (stretched to aspect ratio 3.3 and back every 250 steps, restructured
//   after every step); a row every EVERY steps (a multiple of 250: the
//   surface is then a sphere again, so the rows compare like with like), and
//   the quality measured every PROBE steps for the envelope printed at the
//   end (the worst values over every phase of the cycle). Nodes move with
//   the full velocity u; cycle-normal moves them with n (n . u) instead.
// fixed: the sphere stretched once to aspect ratio 3.3, then N
//   asm_restructure calls on the same mesh.
// drop: N steps of a drop in shear, Ca 0.3, lambda 1 (as `asmesh simulate`
//   with its defaults, one thread).
//
// Each row: step, time, node count, edge ratio l/l0 mean, std, min, max,
// min and max angle, the valence histogram (Nc = 3..9), V / V0 - 1 and, for
// the cycle at period ends, max | |x| - 1 |. Public C API only; the
// scenarios are those of the CI test soak.short (tests/soak/).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "../tests/soak/soak.hpp"

int main(int argc, char** argv) {
  const char* mode = argc > 1 ? argv[1] : "cycle";
  const long n = argc > 2 ? std::atol(argv[2]) : 10000;
  const long every = argc > 3 ? std::atol(argv[3]) : 1000;
  const long probe = argc > 4 ? std::atol(argv[4]) : 25;
  if (n < 1 || every < 1 ||
      (std::strcmp(mode, "cycle") && std::strcmp(mode, "cycle-normal") &&
       std::strcmp(mode, "fixed") && std::strcmp(mode, "drop"))) {
    std::fprintf(stderr,
                 "usage: bench_soak_restructure [cycle|cycle-normal|fixed|drop] [N=10000] "
                 "[EVERY=1000] [PROBE=25]\n");
    return 2;
  }
  const auto t0 = std::chrono::steady_clock::now();
  soak::Envelope rows, all;
  long not_converged = 0;
  std::string error;
  std::printf("bench_soak_restructure %s %ld %ld %ld\n", mode, n, every, probe);
  soak::print_header(stdout);
  auto on_sample = [&](const soak::Sample& s) {
    rows.add(s);
    soak::print_sample(stdout, s);
  };
  bool ok = false;
  if (!std::strncmp(mode, "cycle", 5)) {
    ok = soak::run_strain_cycle(
        n, every, probe, on_sample, [&](const soak::Sample& s) { all.add(s); }, &not_converged,
        &error, std::strcmp(mode, "cycle-normal") == 0 ? 1 : 0);
  } else if (!std::strcmp(mode, "fixed")) {
    ok = soak::run_fixed_point(n, every, on_sample, &not_converged, &error);
  } else {
    ok = soak::run_drop_shear(n, every, on_sample, &not_converged, &error);
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  rows.not_converged = all.not_converged = not_converged;
  soak::print_envelope(stdout, "rows", rows);
  if (all.samples > 0) soak::print_envelope(stdout, "every probe", all);
  std::printf("wall time %.1f s\n", seconds);
  if (!ok) {
    std::fprintf(stderr, "bench_soak_restructure: %s\n", error.c_str());
    return 1;
  }
  return 0;
}
