// Measurements behind the time-stepping defaults (docs/evolve.md), all
// through the public C API (asm_step with restructuring, the drops source).
//
//   bench_step_stability scan LAMBDA ALPHA NORMAL STEPS C...
//       relax r = 1 + 0.05 P2(cos theta), restructured at ALPHA, with
//       dt = C l_min for STEPS steps per C; prints the P2 amplitude against
//       the small-deformation decay, the short-wave noise (largest residual
//       of r about its P0 + P2 + P4 fit) and the node speed. NORMAL is
//       ASM_PARAM_NORMAL_VELOCITY (0/1).
//   bench_step_stability table [STEPS]
//       the stability table of docs/evolve.md: lambda 0.1, 1, 10, alpha 0.3
//       and 0.2, C from 0.25 up until two consecutive C are unstable.
//   bench_step_stability relax ALPHA C T EPS LAMBDA...
//       decay rate of the P2 amplitude of r = 1 + EPS P2 over [0, T] against
//       1/tau = 40 (l + 1) / ((2 l + 3)(19 l + 16)), and the volume drift.
//   bench_step_stability shear LAMBDA CA ALPHA C T
//       a drop in shear, NORMAL_VELOCITY 0 against 1: restructuring work,
//       Taylor deformation D and volume.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "asmesh/asmesh.h"

namespace {

double p2(double c) { return 0.5 * (3 * c * c - 1); }
double p4(double c) { return (35 * c * c * c * c - 30 * c * c + 3) / 8; }

void check(asm_status st, const char* what) {
  if (st != ASM_OK) {
    std::fprintf(stderr, "%s: %s: %s\n", what, asm_status_string(st), asm_last_error());
    std::exit(1);
  }
}

double g_eps = 0.05;
int star_radius(double* r, const double* d, size_t n, void*) {
  for (size_t i = 0; i < n; ++i) r[i] = 1.0 + g_eps * p2(d[3 * i + 2]);
  return 0;
}

struct Shape {
  double a2 = 0, a4 = 0;   // Legendre amplitudes about the centroid
  double noise = 0;        // max |r - (c0 + a2 P2 + a4 P4)|
  double deformation = 0;  // Taylor D = (L - B) / (L + B) from the node radii
  size_t n = 0;
};

// Weighted least squares of r on {1, P2, P4} in the centroid frame (z axis).
Shape measure(const asm_mesh* m) {
  size_t nv = 0, nt = 0;
  check(asm_mesh_vertex_count(&nv, m), "count");
  check(asm_mesh_triangle_count(&nt, m), "count");
  std::vector<double> x(3 * nv);
  std::vector<int32_t> t(3 * nt);
  check(asm_mesh_get_vertices(x.data(), nv, m), "vertices");
  check(asm_mesh_get_triangles(t.data(), nt, m), "triangles");
  double c[3];
  check(asm_mesh_centroid(c, m, ASM_ALL_SURFACES), "centroid");
  std::vector<double> w(nv, 0.0), r(nv), ct(nv);
  for (size_t f = 0; f < nt; ++f) {
    const double* a = &x[3 * t[3 * f]];
    const double* b = &x[3 * t[3 * f + 1]];
    const double* e = &x[3 * t[3 * f + 2]];
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    const double v[3] = {e[0] - a[0], e[1] - a[1], e[2] - a[2]};
    const double cr[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
                          u[0] * v[1] - u[1] * v[0]};
    const double area = 0.5 * std::sqrt(cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]);
    for (int k = 0; k < 3; ++k) w[t[3 * f + k]] += area / 3;
  }
  double rmax = 0, rmin = 1e300;
  for (size_t i = 0; i < nv; ++i) {
    const double d[3] = {x[3 * i] - c[0], x[3 * i + 1] - c[1], x[3 * i + 2] - c[2]};
    r[i] = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    ct[i] = d[2] / r[i];
    rmax = std::max(rmax, r[i]);
    rmin = std::min(rmin, r[i]);
  }
  // 3x3 normal equations by Cramer's rule.
  double A[3][3] = {{0}}, B[3] = {0};
  for (size_t i = 0; i < nv; ++i) {
    const double phi[3] = {1.0, p2(ct[i]), p4(ct[i])};
    for (int a = 0; a < 3; ++a) {
      B[a] += w[i] * phi[a] * r[i];
      for (int b = 0; b < 3; ++b) A[a][b] += w[i] * phi[a] * phi[b];
    }
  }
  const auto det = [](double M[3][3]) {
    return M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) -
           M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0]) +
           M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0]);
  };
  const double d0 = det(A);
  double coef[3];
  for (int k = 0; k < 3; ++k) {
    double M[3][3];
    std::memcpy(M, A, sizeof M);
    for (int a = 0; a < 3; ++a) M[a][k] = B[a];
    coef[k] = det(M) / d0;
  }
  Shape s;
  s.a2 = coef[1];
  s.a4 = coef[2];
  s.n = nv;
  for (size_t i = 0; i < nv; ++i)
    s.noise =
        std::max(s.noise, std::abs(r[i] - coef[0] - coef[1] * p2(ct[i]) - coef[2] * p4(ct[i])));
  s.deformation = (rmax - rmin) / (rmax + rmin);
  return s;
}

double tau(double lam) { return (2 * lam + 3) * (19 * lam + 16) / (40 * (lam + 1)); }

asm_params* make_params(double alpha, double c, int normal) {
  asm_params* p = nullptr;
  check(asm_params_create(&p), "params");
  check(asm_params_set_double(p, ASM_PARAM_ALPHA, alpha), "alpha");
  check(asm_params_set_double(p, ASM_PARAM_TIME_STEP_FACTOR, c), "C");
  check(asm_params_set_int(p, ASM_PARAM_NORMAL_VELOCITY, normal), "normal");
  return p;
}

// The initial drop r = 1 + eps P2, restructured at alpha.
asm_mesh* initial_drop(double eps, const asm_params* p) {
  g_eps = eps;
  asm_mesh* m = nullptr;
  check(asm_mesh_create_star(&m, 3, star_radius, nullptr, nullptr), "star");
  const asm_status st = asm_restructure(m, p, nullptr);
  if (st != ASM_OK && st != ASM_E_NOT_CONVERGED) check(st, "restructure");
  return m;
}

struct ScanResult {
  bool failed = false;
  std::string error;
  int steps = 0;
  double t = 0, dt = 0, noise0 = 0, noise = 0, noise_max = 0, speed = 0, a2_ratio = NAN;
  size_t n = 0;
};

ScanResult scan_one(double lam, double alpha, int normal, int steps, double c) {
  asm_params* p = make_params(alpha, c, normal);
  asm_mesh* m = initial_drop(0.05, p);
  asm_velocity* v = nullptr;
  check(asm_velocity_create_drops(&v, nullptr, 0.0, lam), "drops");
  ScanResult res;
  const Shape s0 = measure(m);
  res.noise0 = s0.noise;
  for (int k = 0; k < steps; ++k) {
    asm_step_report r;
    r.struct_size = sizeof r;
    const asm_status st = asm_step(m, p, v, 0.0, &r);
    if (st != ASM_OK) {
      res.failed = true;
      res.error = std::string(asm_status_string(st)) + ": " + asm_last_error();
      break;
    }
    res.steps = k + 1;
    res.t = r.time;
    res.dt = r.dt;
    res.speed = r.max_speed;
    const Shape s = measure(m);
    res.noise = s.noise;
    res.noise_max = std::max(res.noise_max, s.noise);
    // Amplitude error against the exact decay, while the amplitude is well
    // above the noise floor (exp(-t / tau) > 0.1).
    if (std::exp(-r.time / tau(lam)) > 0.1)
      res.a2_ratio = s.a2 / (s0.a2 * std::exp(-r.time / tau(lam)));
    res.n = s.n;
  }
  asm_velocity_destroy(v);
  asm_mesh_destroy(m);
  asm_params_destroy(p);
  return res;
}

// Unstable: a step failed, or the short-wave noise grew tenfold over its
// initial level (the remesher's and the polyhedron's, ~1e-4).
bool unstable(const ScanResult& r) { return r.failed || r.noise_max > 10 * r.noise0; }

void print_scan(double lam, double alpha, int normal, double c, const ScanResult& r) {
  std::printf(
      "lambda %-4g alpha %-4g normal %d C %-5g N %4zu steps %3d t %7.3f dt %.4f  "
      "noise %.2e -> %.2e (max %.2e)  a2/exact - 1 %+.1e  max|u| %.3e  %s%s\n",
      lam, alpha, normal, c, r.n, r.steps, r.t, r.dt, r.noise0, r.noise, r.noise_max,
      r.a2_ratio - 1, r.speed, unstable(r) ? "UNSTABLE" : "stable",
      r.failed ? (" (" + r.error + ")").c_str() : "");
  std::fflush(stdout);
}

int cmd_scan(int argc, char** argv) {
  if (argc < 7) return 2;
  const double lam = std::atof(argv[2]), alpha = std::atof(argv[3]);
  const int normal = std::atoi(argv[4]), steps = std::atoi(argv[5]);
  for (int i = 6; i < argc; ++i) {
    const double c = std::atof(argv[i]);
    print_scan(lam, alpha, normal, c, scan_one(lam, alpha, normal, steps, c));
  }
  return 0;
}

int cmd_table(int argc, char** argv) {
  const int steps = argc > 2 ? std::atoi(argv[2]) : 60;
  const int normal = argc > 3 ? std::atoi(argv[3]) : 1;
  const double cs[] = {0.25, 0.5,  0.75, 1.0,  1.25, 1.5,  2.0,  2.5,  3.0,  4.0,  5.0,  6.0, 7.0,
                       8.0,  10.0, 12.0, 14.0, 16.0, 20.0, 24.0, 28.0, 32.0, 40.0, 48.0, 64.0};
  for (double lam : {0.1, 1.0, 10.0})
    for (double alpha : {0.3, 0.2}) {
      int bad = 0;
      double last_stable = 0;
      for (double c : cs) {
        const ScanResult r = scan_one(lam, alpha, normal, steps, c);
        print_scan(lam, alpha, normal, c, r);
        if (unstable(r)) {
          if (++bad == 2) break;
        } else {
          bad = 0;
          last_stable = c;
        }
      }
      std::printf("=> lambda %g alpha %g: largest stable C %g\n", lam, alpha, last_stable);
    }
  return 0;
}

int cmd_relax(int argc, char** argv) {
  if (argc < 7) return 2;
  const double alpha = std::atof(argv[2]), c = std::atof(argv[3]), t_end = std::atof(argv[4]),
               eps = std::atof(argv[5]);
  for (int i = 6; i < argc; ++i) {
    const double lam = std::atof(argv[i]);
    asm_params* p = make_params(alpha, c, 1);
    asm_mesh* m = initial_drop(eps, p);
    asm_velocity* v = nullptr;
    check(asm_velocity_create_drops(&v, nullptr, 0.0, lam), "drops");
    double v0 = 0, v1 = 0;
    check(asm_mesh_volume(&v0, m, ASM_ALL_SURFACES), "volume");
    // Least-squares slope of log a2(t), one sample per step.
    double st = 0, sy = 0, stt = 0, sty = 0, n = 0, t = 0;
    long steps = 0, iterations = 0;
    for (;;) {
      const Shape s = measure(m);
      st += t;
      sy += std::log(s.a2);
      stt += t * t;
      sty += t * std::log(s.a2);
      n += 1;
      if (t >= t_end) break;  // (the last step may overshoot t_end a little)
      asm_step_report r;
      r.struct_size = sizeof r;
      check(asm_step(m, p, v, 0.0, &r), "step");
      check(asm_mesh_time(&t, m), "time");
      ++steps;
      iterations += r.iterations;
    }
    check(asm_mesh_volume(&v1, m, ASM_ALL_SURFACES), "volume");
    const double rate = -(n * sty - st * sy) / (n * stt - st * st);
    size_t nv = 0;
    check(asm_mesh_vertex_count(&nv, m), "count");
    std::printf("| %g | %g | %zu | %d | %.5f | %.5f | %+.2e | %+.2e | %.1f |\n", lam, eps, nv,
                static_cast<int>(steps), rate, 1 / tau(lam), rate * tau(lam) - 1, v1 / v0 - 1,
                static_cast<double>(iterations) / (2.0 * static_cast<double>(steps)));
    std::fflush(stdout);
    asm_velocity_destroy(v);
    asm_mesh_destroy(m);
    asm_params_destroy(p);
  }
  return 0;
}

int cmd_shear(int argc, char** argv) {
  if (argc < 7) return 2;
  const double lam = std::atof(argv[2]), ca = std::atof(argv[3]), alpha = std::atof(argv[4]),
               c = std::atof(argv[5]), t_end = std::atof(argv[6]);
  double g[9];
  check(asm_flow_gradient(g, ASM_FLOW_SHEAR), "flow");
  for (int normal : {0, 1}) {
    asm_params* p = make_params(alpha, c, normal);
    asm_mesh* m = nullptr;
    check(asm_mesh_create_sphere(&m, 3, 1.0, nullptr), "sphere");
    const asm_status rs = asm_restructure(m, p, nullptr);
    if (rs != ASM_OK && rs != ASM_E_NOT_CONVERGED) check(rs, "restructure");
    double v0 = 0, v1 = 0;
    check(asm_mesh_volume(&v0, m, ASM_ALL_SURFACES), "volume");
    asm_velocity* v = nullptr;
    check(asm_velocity_create_drops(&v, g, ca, lam), "drops");
    asm_step_report r;
    r.struct_size = sizeof r;
    const auto t0 = std::chrono::steady_clock::now();
    check(asm_advance(m, p, v, t_end, 1000000, &r), "advance");
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    check(asm_mesh_volume(&v1, m, ASM_ALL_SURFACES), "volume");
    asm_quality q;
    q.struct_size = sizeof q;
    check(asm_mesh_quality(&q, m, p), "quality");
    const Shape s = measure(m);
    std::printf(
        "normal %d: %lld steps, N %lld, added %lld removed %lld flips %lld, "
        "restructure %.1f s, velocity %.1f s, wall %.1f s, D %.4f (Taylor %.4f), "
        "volume drift %+.2e, min angle %.1f, l/l0 std %.3f\n",
        normal, static_cast<long long>(r.steps), static_cast<long long>(r.vertices),
        static_cast<long long>(r.nodes_added), static_cast<long long>(r.nodes_removed),
        static_cast<long long>(r.flips), r.seconds_restructure, r.seconds_velocity, wall,
        s.deformation, ca * (19 * lam + 16) / (16 * lam + 16), v1 / v0 - 1, q.min_angle_deg,
        q.edge_ratio_std);
    std::fflush(stdout);
    asm_velocity_destroy(v);
    asm_mesh_destroy(m);
    asm_params_destroy(p);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  int rc = 2;
  if (argc >= 2) {
    const std::string cmd = argv[1];
    if (cmd == "scan") rc = cmd_scan(argc, argv);
    if (cmd == "table") rc = cmd_table(argc, argv);
    if (cmd == "relax") rc = cmd_relax(argc, argv);
    if (cmd == "shear") rc = cmd_shear(argc, argv);
  }
  if (rc == 2)
    std::fprintf(stderr,
                 "usage: bench_step_stability scan LAMBDA ALPHA NORMAL STEPS C... | table [STEPS "
                 "[NORMAL]] | relax ALPHA C T EPS LAMBDA... | shear LAMBDA CA ALPHA C T\n");
  return rc;
}
