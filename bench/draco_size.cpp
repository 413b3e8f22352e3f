// Draco compressed size and maximum position error at 12, 16 and 20 bits
// (and the exact mode) on icospheres of 2562 and 655362 nodes and on a bumpy
// star-shaped surface. Prints a markdown table for docs/io.md.
//   cmake --build build --target bench_draco_size && ./build/bench/bench_draco_size
#include <chrono>
#include <cmath>
#include <cstdio>

#include "core/generators.hpp"
#include "io/io.hpp"

using namespace asmesh;

namespace {

void measure(const char* name, const SurfaceMesh& mesh) {
  const MeshData d = mesh.to_data();
  for (int bits : {0, 12, 16, 20}) {
    io::DracoOptions o;
    o.bits = bits;
    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<unsigned char> buf = io::encode_draco(d, o);
    const auto t1 = std::chrono::steady_clock::now();
    const MeshData back = io::decode_draco(buf.data(), buf.size(), ReadLimits{});
    const auto t2 = std::chrono::steady_clock::now();
    double err = 0.0, lo = 1e300, hi = -1e300;
    for (std::size_t i = 0; i < d.xyz.size(); ++i) {
      err = std::max(err, std::fabs(back.xyz[i] - d.xyz[i]));
      lo = std::min(lo, d.xyz[i]);
      hi = std::max(hi, d.xyz[i]);
    }
    const double step = bits ? (hi - lo) / std::ldexp(1.0, bits) : 0.0;
    std::printf("| %s | %zu | %d | %zu | %.2f | %.3g | %.3g | %.3f | %.3f |\n", name,
                d.vertex_count(), bits, buf.size(), double(buf.size()) / d.vertex_count(), err,
                step, std::chrono::duration<double>(t1 - t0).count(),
                std::chrono::duration<double>(t2 - t1).count());
  }
}

}  // namespace

int main() {
  std::printf("| mesh | vertices | bits | bytes | bytes/vertex | max error | range/2^bits | encode s | decode s |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  measure("sphere", make_sphere(4, 1.0, Vec3::Zero()));
  measure("sphere", make_sphere(8, 1.0, Vec3::Zero()));
  measure("bumpy", make_star(7, Vec3::Zero(), [](const double* d, std::size_t n, double* r) {
            for (std::size_t i = 0; i < n; ++i) {
              const double th = std::acos(std::max(-1.0, std::min(1.0, d[3 * i + 2])));
              const double ph = std::atan2(d[3 * i + 1], d[3 * i]);
              r[i] = 1.0 + 0.3 * std::sin(5 * th) * std::cos(4 * ph);
            }
          }));
  return 0;
}
