// Soak run (issue #6, item 5): a surface deformed by axisymmetric strain,
// restructured again and again, must not drift in quality or volume.
//
//   bench_soak_restructure [REPEATS=10000] [EVERY=1000]
//
// A unit sphere (level 2, alpha = 0.3) is stretched by u = E x, E =
// diag(-1/2, -1/2, 1), with asm_step (host linear flow, full velocity) to
// t = 0.8 (aspect ratio e^1.2 = 3.3); that mesh is then restructured REPEATS
// times in a row. Every EVERY repeats it prints the node count, edge-ratio
// mean and std, min angle, share of Nc 5-7, and the volume relative to the
// start of the soak. Public C API only.
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "asmesh/asmesh.h"

namespace {

bool ok(asm_status st, const char* what) {
  if (st == ASM_OK) return true;
  std::fprintf(stderr, "bench_soak_restructure: %s: %s: %s\n", what, asm_status_string(st),
               asm_last_error());
  return false;
}

void print_row(long repeat, const asm_mesh* m, const asm_params* p, double v0) {
  asm_quality q{};
  q.struct_size = sizeof q;
  double v = 0;
  if (!ok(asm_mesh_quality(&q, m, p), "quality") || !ok(asm_mesh_volume(&v, m, ASM_ALL_SURFACES), "volume"))
    std::exit(1);
  long n57 = q.valence[5] + q.valence[6] + q.valence[7];
  std::printf("%8ld %7lld %8.4f %8.4f %8.2f %7.2f%% %+11.3e\n", repeat, static_cast<long long>(q.vertices),
              q.edge_ratio_mean, q.edge_ratio_std, q.min_angle_deg,
              100.0 * static_cast<double>(n57) / static_cast<double>(q.vertices), v / v0 - 1);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  const long repeats = argc > 1 ? std::atol(argv[1]) : 10000;
  const long every = argc > 2 ? std::atol(argv[2]) : 1000;
  asm_params* p = nullptr;
  asm_mesh* m = nullptr;
  asm_velocity* u = nullptr;
  double g[9];
  if (!ok(asm_params_create(&p), "params") || !ok(asm_params_set_double(p, ASM_PARAM_ALPHA, 0.3), "alpha") ||
      !ok(asm_params_set_int(p, ASM_PARAM_NORMAL_VELOCITY, 0), "normal_velocity") ||
      !ok(asm_mesh_create_sphere(&m, 2, 1.0, nullptr), "sphere") ||
      !ok(asm_flow_gradient(g, ASM_FLOW_AXISYMMETRIC_STRAIN), "gradient") ||
      !ok(asm_velocity_create_linear(&u, g, nullptr), "velocity"))
    return 1;
  asm_step_report sr{};
  sr.struct_size = sizeof sr;
  if (!ok(asm_restructure(m, p, nullptr), "initial restructure")) return 1;
  if (!ok(asm_advance(m, p, u, 0.8, 100000, &sr), "advance")) return 1;
  double v0 = 0;
  if (!ok(asm_mesh_volume(&v0, m, ASM_ALL_SURFACES), "volume")) return 1;
  std::printf("strained to t = 0.8 in %lld steps; then %ld restructurings\n",
              static_cast<long long>(sr.steps), repeats);
  std::printf("%8s %7s %8s %8s %8s %8s %11s\n", "repeat", "nodes", "l/l0", "std", "minang", "Nc5-7",
              "dV/V");
  print_row(0, m, p, v0);
  long not_converged = 0;
  for (long r = 1; r <= repeats; ++r) {
    const asm_status st = asm_restructure(m, p, nullptr);
    if (st == ASM_E_NOT_CONVERGED)
      ++not_converged;
    else if (!ok(st, "restructure"))
      return 1;
    if (r % every == 0 || r == repeats) print_row(r, m, p, v0);
  }
  std::printf("not converged: %ld of %ld\n", not_converged, repeats);
  asm_velocity_destroy(u);
  asm_mesh_destroy(m);
  asm_params_destroy(p);
  return 0;
}
