// Benchmarks and measurements of the remesher (docs/remesher.md). Usage:
//   bench_remesh sphere LEVEL ALPHA        restructure an icosphere
//   bench_remesh ellipsoid LEVEL ALPHA C   ellipsoid 1:1:C
//   bench_remesh star LEVEL ALPHA          star-shaped particle
//   bench_remesh scaling                   time per node at ~1e4 and ~1e5 nodes
// Prints one line per run: nodes, target, quality, timing.
#include <omp.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/error.hpp"
#include "core/generators.hpp"
#include "../tests/unit/remesh_test_util.hpp"

using namespace asmesh;

namespace {

SurfaceMesh star(int level) {
  return make_star(level, Vec3::Zero(), [](const double* d, std::size_t n, double* r) {
    for (std::size_t i = 0; i < n; ++i) {
      const double x = d[3 * i], y = d[3 * i + 1], z = d[3 * i + 2];
      r[i] = 1.0 + 0.3 * std::exp(-8 * ((x - 1) * (x - 1) + y * y + z * z)) +
             0.15 * std::sin(3 * x) * std::cos(2 * y) * z;
    }
  });
}

void run(const char* name, SurfaceMesh m, double alpha, double c2 = 0) {
  Params p = test::params(alpha, c2);
  if (const char* s = std::getenv("BENCH_PASSES")) p.set(ASM_PARAM_MAX_PASSES, std::atof(s), ASM_PARAM_TYPE_INT);
  if (!std::getenv("BENCH_KEEP_THREADS")) p.set(ASM_PARAM_MAX_THREADS, 0, ASM_PARAM_TYPE_INT);
  RestructureReport r;
  try {
    r = restructure(m, p, {}, {}, &r);
  } catch (const Error& e) {
    std::printf("%s: error %s\n", name, e.what());
  }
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
  std::printf("%s alpha=%g: %s |%s | %.3g us/node\n", name, alpha, test::describe(r).c_str(),
              test::describe(q).c_str(), 1e6 * r.seconds / std::max<index_t>(1, r.nodes_out));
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
  if (what == "scaling") {
    run("sphere-1e4", make_sphere(5, 1.0, Vec3::Zero()), 0.04);
    run("sphere-1e5", make_sphere(7, 1.0, Vec3::Zero()), 0.0127);
  }
  return 0;
}
