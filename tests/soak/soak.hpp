// Soak scenarios (issue #6, item 5), public C API only. Shared by the long
// runs (bench/soak_restructure.cpp, docs/reliability.md) and the short CI
// test (tests/soak/soak_short_test.cpp), so that the CI test runs the first
// stretch of exactly the run its bounds were taken from.
//
//   strain cycle: a unit sphere (level 2, alpha = 0.3) in the periodic
//     axisymmetric strain u = sin(2 pi t / T) E x, E = diag(-1/2, -1/2, 1),
//     T = 2.5, nodes moved with the full velocity (tangential motion too),
//     fixed dt = 0.01: 250 steps per period, each step restructured
//     (asm_step). Over each half period the surface is stretched to aspect
//     ratio e^(1.5 T / pi) = 3.3 and back; the exact flow map over a period
//     is the identity, so at every period end the surface must be the unit
//     sphere again with its volume.
//   fixed point: the same sphere stretched once to t = 0.8 (aspect ratio
//     3.3, asm_advance with the steady strain), then asm_restructure again
//     and again on the same mesh.
//   drop in shear: a drop (level 3, alpha 0.2) in shear at Ca = 0.3,
//     lambda = 1, automatic dt (factor 0.1), as `asmesh simulate --flow
//     shear --ca 0.3 --lambda 1 --alpha 0.2 --level 3 --threads 1`.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "asmesh/asmesh.h"

namespace soak {

/// Quality and volume of the mesh at one point of a run.
struct Sample {
  long step = 0;
  double time = 0;
  std::int64_t nodes = 0;
  double ratio_mean = 0, ratio_std = 0, ratio_min = 0, ratio_max = 0;  // l / l0 (A.5)
  double min_angle = 0, max_angle = 0;                                 // degrees
  std::int64_t valence[ASM_VALENCE_BINS] = {};
  double volume_change = 0;  // V / V0 - 1, polyhedral volume
  // Strain cycle at a period end (NaN elsewhere): the surface against the
  // unit sphere it must be again: max | |x - c| - 1 | over the nodes (c the
  // volume centroid), |c|, and the aspect ratio of its extent, z / x.
  double sphere_error = NAN, centroid_offset = NAN, aspect = NAN;
  int valence_min = 0, valence_max = 0;
};

/// Extremes over every sample of a run (or of a stretch of it).
struct Envelope {
  long samples = 0;
  double ratio_std_max = 0, ratio_min_min = INFINITY, ratio_max_max = 0;
  double min_angle_min = INFINITY;
  double max_volume_change = 0;  // max |V / V0 - 1|
  double sphere_error_max = 0;   // over the period ends
  double centroid_offset_max = 0;
  double aspect_error_max = 0;  // max |aspect - 1| over the period ends
  int valence_min = 99, valence_max = 0;
  std::int64_t nodes_min = INT64_MAX, nodes_max = 0;
  long not_converged = 0;  // restructurings that hit their pass cap

  void add(const Sample& s) {
    ++samples;
    ratio_std_max = std::max(ratio_std_max, s.ratio_std);
    ratio_min_min = std::min(ratio_min_min, s.ratio_min);
    ratio_max_max = std::max(ratio_max_max, s.ratio_max);
    min_angle_min = std::min(min_angle_min, s.min_angle);
    max_volume_change = std::max(max_volume_change, std::abs(s.volume_change));
    if (std::isfinite(s.sphere_error)) {
      sphere_error_max = std::max(sphere_error_max, s.sphere_error);
      centroid_offset_max = std::max(centroid_offset_max, s.centroid_offset);
      aspect_error_max = std::max(aspect_error_max, std::abs(s.aspect - 1));
    }
    valence_min = std::min(valence_min, s.valence_min);
    valence_max = std::max(valence_max, s.valence_max);
    nodes_min = std::min(nodes_min, s.nodes);
    nodes_max = std::max(nodes_max, s.nodes);
  }
};

inline bool check(asm_status st, const char* what, std::string* error) {
  if (st == ASM_OK) return true;
  if (error) *error = std::string(what) + ": " + asm_status_string(st) + ": " + asm_last_error();
  return false;
}

/// Measures m (quality at the params' alpha, volume against v0).
inline bool measure(Sample& s, const asm_mesh* m, const asm_params* p, double v0,
                    std::string* error) {
  asm_quality q{};
  q.struct_size = sizeof q;
  double v = 0;
  if (!check(asm_mesh_quality(&q, m, p), "asm_mesh_quality", error) ||
      !check(asm_mesh_volume(&v, m, ASM_ALL_SURFACES), "asm_mesh_volume", error) ||
      !check(asm_mesh_time(&s.time, m), "asm_mesh_time", error))
    return false;
  s.nodes = q.vertices;
  s.ratio_mean = q.edge_ratio_mean;
  s.ratio_std = q.edge_ratio_std;
  s.ratio_min = q.edge_ratio_min;
  s.ratio_max = q.edge_ratio_max;
  s.min_angle = q.min_angle_deg;
  s.max_angle = q.max_angle_deg;
  s.valence_min = ASM_VALENCE_BINS;
  s.valence_max = 0;
  for (int k = 0; k < ASM_VALENCE_BINS; ++k) {
    s.valence[k] = q.valence[k];
    if (q.valence[k] > 0) {
      s.valence_min = std::min(s.valence_min, k);
      s.valence_max = std::max(s.valence_max, k);
    }
  }
  s.volume_change = v / v0 - 1;
  return true;
}

/// The surface against the unit sphere: Sample::sphere_error, centroid_offset, aspect.
inline bool sphere_error(Sample& s, const asm_mesh* m, std::string* error) {
  size_t n = 0;
  double c[3];
  if (!check(asm_mesh_vertex_count(&n, m), "asm_mesh_vertex_count", error) ||
      !check(asm_mesh_centroid(c, m, ASM_ALL_SURFACES), "asm_mesh_centroid", error))
    return false;
  std::vector<double> xyz(3 * n);
  if (!check(asm_mesh_get_vertices(xyz.data(), n, m), "asm_mesh_get_vertices", error)) return false;
  double e = 0, lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (size_t i = 0; i < n; ++i) {
    const double* x = &xyz[3 * i];
    e = std::max(e, std::abs(std::hypot(x[0] - c[0], x[1] - c[1], x[2] - c[2]) - 1));
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], x[k]);
      hi[k] = std::max(hi[k], x[k]);
    }
  }
  s.sphere_error = e;
  s.centroid_offset = std::hypot(c[0], c[1], c[2]);
  s.aspect = (hi[2] - lo[2]) / (hi[0] - lo[0]);
  return true;
}

/// Prints the header of print_sample's rows.
inline void print_header(std::FILE* f) {
  std::fprintf(f, "%7s %9s %6s %7s %7s %7s %7s %7s %7s  %-24s %11s %9s %9s %9s\n", "step", "time",
               "nodes", "l/l0", "std", "min", "max", "minang", "maxang", "valence 3 4 5 6 7 8 9",
               "dV/V", "|x-c|-1", "|c|", "aspect-1");
}

inline void print_sample(std::FILE* f, const Sample& s) {
  char val[64];
  std::snprintf(val, sizeof val, "%lld %lld %lld %lld %lld %lld %lld",
                static_cast<long long>(s.valence[3]), static_cast<long long>(s.valence[4]),
                static_cast<long long>(s.valence[5]), static_cast<long long>(s.valence[6]),
                static_cast<long long>(s.valence[7]), static_cast<long long>(s.valence[8]),
                static_cast<long long>(s.valence[9]));
  std::fprintf(f,
               "%7ld %9.4f %6lld %7.4f %7.4f %7.4f %7.4f %7.2f %7.2f  %-24s %+11.3e %9.2e %9.2e "
               "%+9.2e\n",
               s.step, s.time, static_cast<long long>(s.nodes), s.ratio_mean, s.ratio_std,
               s.ratio_min, s.ratio_max, s.min_angle, s.max_angle, val, s.volume_change,
               s.sphere_error, s.centroid_offset, s.aspect - 1);
  std::fflush(f);
}

inline void print_envelope(std::FILE* f, const char* name, const Envelope& e) {
  std::fprintf(f,
               "%s: %ld samples; nodes %lld..%lld; std l/l0 max %.4f; l/l0 %.4f..%.4f; "
               "min angle %.2f deg; valence %d..%d; max |dV/V| %.3e; at period ends max "
               "| |x-c|-1 | %.3e, |c| %.3e, |aspect-1| %.3e; restructurings not converged %ld\n",
               name, e.samples, static_cast<long long>(e.nodes_min),
               static_cast<long long>(e.nodes_max), e.ratio_std_max, e.ratio_min_min,
               e.ratio_max_max, e.min_angle_min, e.valence_min, e.valence_max, e.max_volume_change,
               e.sphere_error_max, e.centroid_offset_max, e.aspect_error_max, e.not_converged);
  std::fflush(f);
}

// --------------------------------------------------------------- scenarios ---

constexpr double kCyclePeriod = 2.5;
constexpr double kCycleDt = 0.01;
constexpr long kCycleStepsPerPeriod = 250;  // kCyclePeriod / kCycleDt

inline int cycle_velocity(double* out, const double* xyz, size_t n, double t, void*) {
  const double s = std::sin(2 * M_PI * t / kCyclePeriod);
  for (size_t i = 0; i < n; ++i) {
    out[3 * i] = -0.5 * s * xyz[3 * i];
    out[3 * i + 1] = -0.5 * s * xyz[3 * i + 1];
    out[3 * i + 2] = s * xyz[3 * i + 2];
  }
  return 0;
}

/// The handles of one scenario, destroyed with it.
struct Handles {
  asm_params* p = nullptr;
  asm_mesh* m = nullptr;
  asm_velocity* u = nullptr;
  Handles() = default;
  Handles(const Handles&) = delete;
  Handles& operator=(const Handles&) = delete;
  ~Handles() {
    asm_velocity_destroy(u);
    asm_mesh_destroy(m);
    asm_params_destroy(p);
  }
};

/// The volume at the start (v0) and the sample of step 0.
inline bool start(const Handles& h, double& v0, Sample& s, std::string* error) {
  return check(asm_mesh_volume(&v0, h.m, ASM_ALL_SURFACES), "volume", error) &&
         measure(s, h.m, h.p, v0, error);
}

/// Calls sample(s) after step 0 and after every `every`-th step; probe(s)
/// (quality only, for the envelope) every `probe` steps. Returns false with
/// *error on a failure.
/// normal_velocity: ASM_PARAM_NORMAL_VELOCITY (0 in the soak: the nodes move
/// with u, tangential motion included; 1 moves them with n (n . u)).
template <class OnSample, class OnProbe>
bool run_strain_cycle(long steps, long every, long probe, OnSample&& on_sample, OnProbe&& on_probe,
                      long* not_converged, std::string* error, int normal_velocity = 0) {
  Handles h;
  asm_params*& p = h.p;
  asm_mesh*& m = h.m;
  asm_velocity*& u = h.u;
  bool ok = check(asm_params_create(&p), "params", error) &&
            check(asm_params_set_double(p, ASM_PARAM_ALPHA, 0.3), "alpha", error) &&
            check(asm_params_set_int(p, ASM_PARAM_NORMAL_VELOCITY, normal_velocity),
                  "normal_velocity", error) &&
            check(asm_mesh_create_sphere(&m, 2, 1.0, nullptr), "sphere", error) &&
            check(asm_velocity_create_callback(&u, cycle_velocity, nullptr), "velocity", error) &&
            check(asm_restructure(m, p, nullptr), "initial restructure", error);
  double v0 = 0;
  Sample s;
  ok = ok && start(h, v0, s, error) && sphere_error(s, m, error);
  if (ok) on_sample(s);
  for (long k = 1; ok && k <= steps; ++k) {
    asm_step_report r{};
    r.struct_size = sizeof r;
    ok = check(asm_step(m, p, u, kCycleDt, &r), "asm_step", error);
    if (!ok) break;
    if (!r.restructure_converged) ++*not_converged;
    const bool at_sample = k % every == 0 || k == steps;
    if (!at_sample && (probe <= 0 || k % probe != 0)) continue;
    Sample q;
    q.step = k;
    ok = measure(q, m, p, v0, error);
    if (ok && k % kCycleStepsPerPeriod == 0) ok = sphere_error(q, m, error);
    if (!ok) break;
    on_probe(q);
    if (at_sample) on_sample(q);
  }
  return ok;
}

template <class OnSample>
bool run_fixed_point(long repeats, long every, OnSample&& on_sample, long* not_converged,
                     std::string* error) {
  Handles h;
  asm_params*& p = h.p;
  asm_mesh*& m = h.m;
  asm_velocity*& u = h.u;
  double g[9];
  asm_step_report sr{};
  sr.struct_size = sizeof sr;
  bool ok = check(asm_params_create(&p), "params", error) &&
            check(asm_params_set_double(p, ASM_PARAM_ALPHA, 0.3), "alpha", error) &&
            check(asm_params_set_int(p, ASM_PARAM_NORMAL_VELOCITY, 0), "normal_velocity", error) &&
            check(asm_mesh_create_sphere(&m, 2, 1.0, nullptr), "sphere", error) &&
            check(asm_flow_gradient(g, ASM_FLOW_AXISYMMETRIC_STRAIN), "gradient", error) &&
            check(asm_velocity_create_linear(&u, g, nullptr), "velocity", error) &&
            check(asm_restructure(m, p, nullptr), "initial restructure", error) &&
            check(asm_advance(m, p, u, 0.8, 100000, &sr), "advance", error);
  double v0 = 0;
  Sample s;
  ok = ok && start(h, v0, s, error);
  if (ok) on_sample(s);
  for (long k = 1; ok && k <= repeats; ++k) {
    const asm_status st = asm_restructure(m, p, nullptr);
    if (st == ASM_E_NOT_CONVERGED)
      ++*not_converged;
    else if (!check(st, "asm_restructure", error))
      ok = false;
    if (ok && (k % every == 0 || k == repeats)) {
      Sample q;
      q.step = k;
      ok = measure(q, m, p, v0, error);
      if (ok) on_sample(q);
    }
  }
  return ok;
}

template <class OnSample>
bool run_drop_shear(long steps, long every, OnSample&& on_sample, long* not_converged,
                    std::string* error) {
  Handles h;
  asm_params*& p = h.p;
  asm_mesh*& m = h.m;
  asm_velocity*& u = h.u;
  double g[9];
  bool ok = check(asm_params_create(&p), "params", error) &&
            check(asm_params_set_double(p, ASM_PARAM_ALPHA, 0.2), "alpha", error) &&
            check(asm_params_set_double(p, ASM_PARAM_TIME_STEP_FACTOR, 0.1), "dt factor", error) &&
            check(asm_params_set_int(p, ASM_PARAM_NORMAL_VELOCITY, 1), "normal_velocity", error) &&
            check(asm_params_set_int(p, ASM_PARAM_MAX_THREADS, 1), "max_threads", error) &&
            check(asm_mesh_create_sphere(&m, 3, 1.0, nullptr), "sphere", error) &&
            check(asm_flow_gradient(g, ASM_FLOW_SHEAR), "gradient", error) &&
            check(asm_velocity_create_drops(&u, g, 0.3, 1.0), "velocity", error) &&
            check(asm_restructure(m, p, nullptr), "initial restructure", error);
  double v0 = 0;
  Sample s;
  ok = ok && start(h, v0, s, error);
  if (ok) on_sample(s);
  for (long k = 1; ok && k <= steps; ++k) {
    asm_step_report r{};
    r.struct_size = sizeof r;
    ok = check(asm_step(m, p, u, 0.0, &r), "asm_step", error);
    if (ok && !r.restructure_converged) ++*not_converged;
    if (ok && (k % every == 0 || k == steps)) {
      Sample q;
      q.step = k;
      ok = measure(q, m, p, v0, error);
      if (ok) on_sample(q);
    }
  }
  return ok;
}

}  // namespace soak
