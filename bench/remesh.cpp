// Benchmarks and measurements of the remesher (docs/remesher.md). Usage:
//   bench_remesh sphere LEVEL ALPHA        restructure an icosphere
//   bench_remesh ellipsoid LEVEL ALPHA C   ellipsoid 1:1:C
//   bench_remesh star LEVEL ALPHA          star-shaped particle
//   bench_remesh scaling [MAXNODES] [SHAPES] time per node at 1e4, 1.6e5, 6.6e5 output
//                                          nodes: refinement (4x) and coarsening (4x)
//                                          of sphere, ellipsoid 1:1:4 and star
//   bench_remesh case SHAPE refine|coarsen NODES   one case of the scaling table
//                                          (SHAPE also: bumpy, r = 1 + 0.3 sin 5t cos 4p)
// Prints one line per run: nodes, target, quality, timing. Environment:
// BENCH_TRACE=1 prints every pass, BENCH_PASSES caps the passes,
// BENCH_BULK_RELAX sets RestructureTuning::bulk_relax_iterations;
// BENCH_PLAIN_FITS gives the frozen surface the paper's one-ring paraboloids;
// BENCH_VALENCE_BAND sets ReconnectOptions::valence_band (0: (A.1) alone);
// BENCH_ROUNDS=1 makes one restructure() call instead of asm_restructure's
// rounds (its repeat on its own output, remesh/restructure_rounds.hpp).
#include <omp.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>

#include "../tests/unit/remesh_test_util.hpp"
#include "core/error.hpp"
#include "core/generators.hpp"
#include "remesh/restructure_rounds.hpp"

using namespace asmesh;

namespace {

// BENCH_ROUNDS=1: one restructure() call.
bool one_round() {
  const char* e = std::getenv("BENCH_ROUNDS");
  return e && std::atoi(e) == 1;
}

SurfaceMesh star(int level) {
  return make_star(level, Vec3::Zero(), [](const double* d, std::size_t n, double* r) {
    for (std::size_t i = 0; i < n; ++i) {
      const double x = d[3 * i], y = d[3 * i + 1], z = d[3 * i + 2];
      r[i] = 1.0 + 0.3 * std::exp(-8 * ((x - 1) * (x - 1) + y * y + z * z)) +
             0.15 * std::sin(3 * x) * std::cos(2 * y) * z;
    }
  });
}

SurfaceMesh shape(const std::string& s, int level) {
  if (s == "ellipsoid") return make_ellipsoid(level, Vec3(1, 1, 4), Vec3::Zero());
  if (s == "star") return star(level);
  if (s == "bumpy")  // r = 1 + 0.3 sin(5 theta) cos(4 phi), as bench_remesh_cgal
    return make_star(level, Vec3::Zero(), [](const double* d, std::size_t n, double* r) {
      for (std::size_t i = 0; i < n; ++i) {
        const double theta = std::acos(std::max(-1.0, std::min(1.0, d[3 * i + 2])));
        const double phi = std::atan2(d[3 * i + 1], d[3 * i]);
        r[i] = 1.0 + 0.3 * std::sin(5 * theta) * std::cos(4 * phi);
      }
    });
  return make_sphere(level, 1.0, Vec3::Zero());
}

// alpha for which the integral of rho0 over the input is `nodes`.
double alpha_for(const SurfaceMesh& m, double nodes) {
  FrozenSurface fz(m);
  LengthScaleOptions o;
  o.alpha = 1.0;
  const LengthScale ls = compute_length_scale(fz, o);
  return std::sqrt(integrate_density(fz.mesh(), ls.rho0) / nodes);
}

double cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

void run(const char* name, SurfaceMesh m, double alpha, double c2 = 0) {
  Params p = test::params(alpha, c2);
  if (const char* s = std::getenv("BENCH_PASSES"))
    p.set(ASM_PARAM_MAX_PASSES, std::atof(s), ASM_PARAM_TYPE_INT);
  if (!std::getenv("BENCH_KEEP_THREADS")) p.set(ASM_PARAM_MAX_THREADS, 0, ASM_PARAM_TYPE_INT);
  RestructureReport r;
  RestructureTuning tuning;
  if (const char* b = std::getenv("BENCH_BULK_RELAX")) tuning.bulk_relax_iterations = std::atoi(b);
  if (std::getenv("BENCH_PLAIN_FITS")) tuning.geometry = GeometryOptions{};
  if (const char* b = std::getenv("BENCH_VALENCE_BAND"))
    p.set(ASM_PARAM_VALENCE_BAND, std::atof(b), ASM_PARAM_TYPE_DOUBLE);
  if (std::getenv("BENCH_TRACE"))
    tuning.on_pass = [](const PassTrace& t) {
      std::printf(
          "  pass %d (phase %d): %d nodes, relax %d steps (%.3g node-steps) vmax %.3g, "
          "flips %ld, +%ld -%ld | s relax %.3f reconnect %.3f add %.3f sub %.3f\n",
          t.pass, t.phase, static_cast<int>(t.nodes), t.relax_steps,
          static_cast<double>(t.relaxed_nodes), t.max_speed, t.flips, t.added, t.removed,
          t.seconds_relax, t.seconds_reconnect, t.seconds_add, t.seconds_subtract);
      std::fflush(stdout);
    };
  const double cpu0 = cpu_seconds();
  try {
    r = one_round() ? restructure(m, p, {}, tuning, &r) : restructure_stable(m, p, tuning, &r);
  } catch (const Error& e) {
    std::printf("%s: error %s\n", name, e.what());
  }
  const double cpu = cpu_seconds() - cpu0;
  int inverted = 0;
  const Vec3 c = m.centroid(-1);  // once: centroid() is O(N)
  for (index_t f = 0; f < m.face_slots(); ++f)
    if (m.face_area_vector(f).dot(m.position(m.corner(f, 0)) - c) < 0) ++inverted;
  std::printf("%s: %d inverted faces (against the radial direction)\n", name, inverted);
  test::Quality q;
  try {
    q = test::quality(m, alpha, c2);
  } catch (const Error& e) {
    std::printf("%s: quality: %s\n", name, e.what());
  }
  std::fflush(stdout);
  std::printf(
      "%s: s setup %.3f relax %.3f reconnect %.3f add %.3f sub %.3f cleanup %.3f finish %.3f\n",
      name, r.seconds_setup, r.seconds_relax, r.seconds_reconnect, r.seconds_add,
      r.seconds_subtract, r.seconds_cleanup, r.seconds_finish);
  std::printf("%s alpha=%g: %s |%s | %.3g us/node wall, CPU %.3f s = %.3g us/node\n", name, alpha,
              test::describe(r).c_str(), test::describe(q).c_str(),
              1e6 * r.seconds / std::max<index_t>(1, r.nodes_out), cpu,
              1e6 * cpu / std::max<index_t>(1, r.nodes_out));
}

}  // namespace

int main(int argc, char** argv) {
  const std::string what = argc > 1 ? argv[1] : "sphere";
  const int level = argc > 2 ? std::atoi(argv[2]) : 3;
  const double alpha = argc > 3 ? std::atof(argv[3]) : 0.2;
  if (what == "sphere") run("sphere", make_sphere(level, 1.0, Vec3::Zero()), alpha);
  if (what == "ellipsoid") {
    const double c = argc > 4 ? std::atof(argv[4]) : 2.0;
    run("ellipsoid", make_ellipsoid(level, Vec3(1, 1, c), Vec3::Zero()), alpha);
  }
  if (what == "star") run("star", star(level), alpha);
  // Scaling: 4x refinement from icosphere level k (output ~ level k+1's
  // count) and 4x coarsening from level k+2 (output ~ level k+1's count),
  // k = 4, 6, 7: ~1e4, 1.6e5, 6.6e5 output nodes.
  auto scaling_case = [](const std::string& sh, const std::string& dir, double nodes) {
    const int out_level = nodes < 5e4 ? 5 : nodes < 4e5 ? 7 : 8;
    const int level = dir == "refine" ? out_level - 1 : out_level + 1;
    const SurfaceMesh m = shape(sh, level);
    const double target = 10.0 * std::pow(4.0, out_level) + 2;
    const std::string name = sh + "-" + dir + "-L" + std::to_string(level);
    run(name.c_str(), m, alpha_for(m, target));
  };
  if (what == "scaling") {
    const double max_nodes = argc > 2 ? std::atof(argv[2]) : 1e6;
    const std::string shapes = argc > 3 ? argv[3] : "sphere,ellipsoid,star";
    for (double n : {1e4, 1.6e5, 6.6e5}) {
      if (n > max_nodes) break;
      for (const char* sh : {"sphere", "ellipsoid", "star"}) {
        if (shapes.find(sh) == std::string::npos) continue;
        for (const char* dir : {"refine", "coarsen"}) scaling_case(sh, dir, n);
      }
    }
  }
  if (what == "case" && argc > 4) scaling_case(argv[2], argv[3], std::atof(argv[4]));
  return 0;
}
