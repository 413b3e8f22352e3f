// Boundary-integral matvec speed (src/bem/stokes_operator) against the
// machine's double-precision FMA peak, measured in the same run.
//
//   cmake --build build --target bench_bem && ./build/bench/bench_bem [--quick]
//
// Sources/targets: N nodes on a unit sphere (Fibonacci spiral, one surface),
// every pair computed (N (N - 1) pairs per application). Flop counts per pair
// are nominal (FMA = 2 flops, 1/sqrt = 2 flops): single layer 32, double
// layer 34, both 50; the Newton 1/sqrt executes 15 more (docs/bem.md).
// Results go to docs/benchmarks.md by hand.
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <string>
#include <vector>

#include "bem/stokes_operator.hpp"
#include "bem/surface_data.hpp"

using namespace asmesh;

namespace {

// One-thread runs are timed by the thread's CPU time, so that other load
// on a shared machine (time slicing) does not enter; team runs by wall time.
bool g_thread_clock = false;

double now() {
  if (g_thread_clock) {
    timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
  }
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// ---- FMA peak: K independent chains a_k <- a_k * m + c on vector registers.
typedef double v4d __attribute__((vector_size(32)));
typedef double v8d __attribute__((vector_size(64)));

template <class V, int K>
__attribute__((noinline)) double fma_chains(long iters) {
  constexpr int W = sizeof(V) / sizeof(double);
  V a[K], m, c;
  for (int k = 0; k < K; ++k)
    for (int l = 0; l < W; ++l) a[k][l] = 1.0 + 1e-3 * k + 1e-4 * l;
  for (int l = 0; l < W; ++l) m[l] = 0.9999999, c[l] = 1e-7;
  for (long i = 0; i < iters; ++i) {
#pragma GCC unroll 16
    for (int k = 0; k < K; ++k) a[k] = a[k] * m + c;
    asm volatile("" : "+x"(m), "+x"(c));  // keeps m, c opaque: no hoisting
  }
  V s = a[0];
  for (int k = 1; k < K; ++k) s += a[k];
  double r = 0;
  for (int l = 0; l < W; ++l) r += s[l];
  return r;
}

// GFLOP/s of `threads` threads each running the chains (best of 3 runs).
template <class V, int K>
double fma_peak(int threads) {
  constexpr int W = sizeof(V) / sizeof(double);
  const long iters = 4000000;
  double best = 0, sink = 0;
  fma_chains<V, K>(iters / 10);  // warm up (clock ramp)
  for (int rep = 0; rep < 3; ++rep) {
    const double t0 = now();
#pragma omp parallel num_threads(threads) reduction(+ : sink)
    sink += fma_chains<V, K>(iters);
    best = std::max(best, 2.0 * W * K * double(iters) * threads / (now() - t0) / 1e9);
  }
  if (sink == 42.0) std::printf(" ");
  return best;
}

double best_peak(int threads) {
  double p = std::max(fma_peak<v4d, 12>(threads), fma_peak<v4d, 8>(threads));
#ifdef __AVX512F__
  p = std::max(
      {p, fma_peak<v8d, 12>(threads), fma_peak<v8d, 8>(threads), fma_peak<v8d, 16>(threads)});
#endif
  return p;
}

// ---- the operator on a Fibonacci sphere.
BemSurfaceData sphere_points(int n) {
  BemSurfaceData d;
  d.resize(static_cast<std::size_t>(n));
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / n, r = std::sqrt(1.0 - z * z), phi = golden * i;
    d.x[i] = d.nx[i] = r * std::cos(phi);
    d.y[i] = d.ny[i] = r * std::sin(phi);
    d.z[i] = d.nz[i] = z;
    d.w[i] = 4.0 * M_PI / n;
    d.kappa[i] = 2.0 + 0.5 * (3 * z * z - 1);
    d.surface[i] = 0;
  }
  d.index_surfaces();
  return d;
}

// Fastest of several calls (robust against other load on the machine).
// Peer in the same run: the single-layer loop of src/bem written with
// 1.0 / std::sqrt, as g++ builds it under the project's flags (with
// -fmath-errno it stays scalar), over the same sources, one target range.
double reference_single(const BemSurfaceData& d, const std::vector<double>& wn, NodeVectors& out) {
  const int n = static_cast<int>(d.size());
  const double *x = d.x.data(), *y = d.y.data(), *z = d.z.data(), *k = d.kappa.data();
  const double *wx = wn.data(), *wy = wx + n, *wz = wy + n;
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i) {
    double ax = 0, ay = 0, az = 0;
#pragma omp simd reduction(+ : ax, ay, az)
    for (int j = 0; j < n; ++j) {
      const double dx = x[j] - x[i], dy = y[j] - y[i], dz = z[j] - z[i];
      const double r2 = dx * dx + dy * dy + dz * dz + (j == i);  // i = j: harmless
      const double ri = 1.0 / std::sqrt(r2);
      const double a = (k[j] - k[i]) * ri;
      const double dn = dx * wx[j] + dy * wy[j] + dz * wz[j];
      const double b = a * dn * (ri * ri);
      ax += a * wx[j] + b * dx;
      ay += a * wy[j] + b * dy;
      az += a * wz[j] + b * dz;
    }
    out.x[i] = ax, out.y[i] = ay, out.z[i] = az;
  }
  return out.x[0];
}

template <class Fn>
double time_per_call(Fn&& fn, double min_seconds) {
  fn();  // warm up
  double best = 1e300, total = 0;
  for (int reps = 0; reps < 3 || total < min_seconds; ++reps) {
    const double t0 = now();
    fn();
    const double t = now() - t0;
    best = std::min(best, t);
    total += t;
  }
  return best;
}

std::string cpu_model() {
  std::ifstream f("/proc/cpuinfo");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown";
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  const int all = omp_get_max_threads();
  std::printf("CPU: %s, %d threads (omp_get_max_threads)\n", cpu_model().c_str(), all);
  std::vector<int> team = {1};
  if (all > 1) team.push_back(all);
  std::vector<double> peak;
  for (int t : team) {
    g_thread_clock = t == 1;
    peak.push_back(best_peak(t));
    std::printf("FMA peak, %d thread%s: %.1f GFLOP/s (%s)\n", t, t > 1 ? "s" : "", peak.back(),
                t == 1 ? "thread CPU time" : "wall clock");
  }
  std::printf(
      "\n| N | threads | kernel | pairs/s | GFLOP/s nominal | GFLOP/s executed | peak GFLOP/s | "
      "nominal / peak |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  const double min_s = quick ? 0.05 : 0.4;
  for (int n : {1000, 4000, 16000}) {
    DirectStokesOperator op(sphere_points(n));
    NodeVectors v(static_cast<std::size_t>(n)), s, dl;
    for (int i = 0; i < n; ++i) v.x[i] = op.data().z[i], v.y[i] = 0.3, v.z[i] = op.data().x[i];
    const double pairs = double(n) * (n - 1);
    std::vector<double> wn(3 * static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i)
      wn[i] = op.data().w[i] * op.data().nx[i], wn[n + i] = op.data().w[i] * op.data().ny[i],
      wn[2 * n + i] = op.data().w[i] * op.data().nz[i];
    NodeVectors ref(static_cast<std::size_t>(n));
    for (std::size_t k = 0; k < team.size(); ++k) {
      omp_set_num_threads(team[k]);
      g_thread_clock = team[k] == 1;
      // Peak again just before the rows: on a shared machine the available
      // CPU changes from minute to minute, and the ratio should compare
      // like with like.
      const double pk = best_peak(team[k]);
      struct Row {
        const char* name;
        double flops;  // nominal per pair
        double extra;  // executed on top (Newton steps of inverse_sqrt)
        double sec;
      } rows[] = {
          {"single", 32, 15, time_per_call([&] { op.apply_single(s); }, min_s)},
          {"double", 34, 15, time_per_call([&] { op.apply_double(v, dl); }, min_s)},
          {"single+double", 50, 15,
           time_per_call([&] { op.apply_single_double(v, s, dl); }, min_s)},
          {"single, peer: 1/std::sqrt loop", 32, 0,
           time_per_call([&] { reference_single(op.data(), wn, ref); }, min_s)},
      };
      for (const Row& r : rows) {
        const double gf = pairs * r.flops / r.sec / 1e9;
        const double gx = pairs * (r.flops + r.extra) / r.sec / 1e9;
        std::printf("| %d | %d | %s | %.3g | %.1f | %.1f | %.1f | %.0f%% |\n", n, team[k], r.name,
                    pairs / r.sec, gf, gx, pk, 100.0 * gf / pk);
      }
    }
  }
  omp_set_num_threads(all);
  return 0;
}
