// Failure atomicity (issue #6, item 6): failures forced at every point of
// asm_restructure and asm_step -- allocation failures through an injecting
// global operator new, and host callbacks failing at each of their calls --
// must leave the mesh valid and equal to its state before the call, and give
// a status (ASM_E_OUT_OF_MEMORY, ASM_E_CALLBACK), never a crash.
//
// The injector: this executable replaces the global operator new. Armed on
// the calling thread with a countdown k, the k-th allocation made on that
// thread throws std::bad_alloc; armed for the workers, the k-th allocation
// made on any other thread (the OpenMP workers of the call) throws. Every k
// from 1 up to the call's allocation count is tried for the smaller calls;
// for the larger ones a dense prefix and an even sample of the rest.
//
// The worker cases run the calls with two OpenMP threads. The meshes are
// below the size at which most of the library's loops go parallel (4096
// nodes), but the vertex fits (compute_vertex_geometry) always run as a team,
// and each worker allocates its workspace there: those allocations fail, on
// the worker, and must come back to the caller as ASM_E_OUT_OF_MEMORY
// (core/parallel.hpp) instead of terminating the process.
#include <gtest/gtest.h>
#include <omp.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <new>
#include <string>
#include <vector>

#include "asmesh/asmesh.h"
#include "test_support.hpp"

namespace {

thread_local long g_countdown = 0;  // 0 = disarmed
thread_local long g_allocations = 0;
// The test's own thread; every other thread is a worker of the library's calls.
thread_local bool t_caller = false;
std::atomic<long> g_worker_countdown{0};  // 0 = disarmed
std::atomic<long> g_worker_allocations{0};
std::atomic<bool> g_worker_fired{false};

void* allocate(std::size_t n) {
  ++g_allocations;
  if (g_countdown > 0 && --g_countdown == 0) throw std::bad_alloc();
  if (!t_caller) {
    g_worker_allocations.fetch_add(1, std::memory_order_relaxed);
    if (g_worker_countdown.load(std::memory_order_relaxed) > 0 &&
        g_worker_countdown.fetch_sub(1, std::memory_order_relaxed) == 1) {
      g_worker_fired = true;
      throw std::bad_alloc();
    }
  }
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}

}  // namespace

void* operator new(std::size_t n) { return allocate(n); }
void* operator new[](std::size_t n) { return allocate(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  try {
    return allocate(n);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  try {
    return allocate(n);
  } catch (...) {
    return nullptr;
  }
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace {

// Everything observable of a mesh through the C API.
struct Snapshot {
  std::vector<double> xyz;
  std::vector<int32_t> tri, surf;
  std::vector<std::string> field_names;
  std::vector<std::vector<double>> field_values;
  double time = 0;

  bool operator==(const Snapshot& o) const {
    return xyz == o.xyz && tri == o.tri && surf == o.surf && field_names == o.field_names &&
           field_values == o.field_values && time == o.time;
  }
};

Snapshot snapshot(const asm_mesh* m) {
  Snapshot s;
  size_t nv = 0, nt = 0, nf = 0;
  EXPECT_EQ(asm_mesh_vertex_count(&nv, m), ASM_OK);
  EXPECT_EQ(asm_mesh_triangle_count(&nt, m), ASM_OK);
  s.xyz.resize(3 * nv);
  s.tri.resize(3 * nt);
  s.surf.resize(nv);
  EXPECT_EQ(asm_mesh_get_vertices(s.xyz.data(), nv, m), ASM_OK);
  EXPECT_EQ(asm_mesh_get_triangles(s.tri.data(), nt, m), ASM_OK);
  EXPECT_EQ(asm_mesh_get_surface_ids(s.surf.data(), nv, m), ASM_OK);
  EXPECT_EQ(asm_mesh_field_count(&nf, m), ASM_OK);
  for (size_t i = 0; i < nf; ++i) {
    const char* name = nullptr;
    int32_t comps = 0;
    EXPECT_EQ(asm_mesh_field_name(&name, m, i), ASM_OK);
    EXPECT_EQ(asm_mesh_field_components(&comps, m, name), ASM_OK);
    s.field_names.emplace_back(name);
    std::vector<double> v(nv * static_cast<size_t>(comps));
    EXPECT_EQ(asm_mesh_field_get(v.data(), v.size(), m, name), ASM_OK);
    s.field_values.push_back(std::move(v));
  }
  EXPECT_EQ(asm_mesh_time(&s.time, m), ASM_OK);
  return s;
}

// A mesh that passes validation again from its own arrays is valid.
void expect_valid(const asm_mesh* m) {
  const Snapshot s = snapshot(m);
  asm_mesh* copy = nullptr;
  EXPECT_EQ(asm_mesh_create(&copy, s.xyz.data(), s.xyz.size() / 3, s.tri.data(), s.tri.size() / 3),
            ASM_OK)
      << asm_last_error();
  asm_mesh_destroy(copy);
}

asm_mesh* sphere_with_field(int level) {
  asm_mesh* m = nullptr;
  EXPECT_EQ(asm_mesh_create_sphere(&m, level, 1.0, nullptr), ASM_OK);
  size_t nv = 0;
  EXPECT_EQ(asm_mesh_vertex_count(&nv, m), ASM_OK);
  std::vector<double> xyz(3 * nv), c(nv);
  EXPECT_EQ(asm_mesh_get_vertices(xyz.data(), nv, m), ASM_OK);
  for (size_t i = 0; i < nv; ++i) c[i] = 1.0 + 0.5 * xyz[3 * i + 2];
  EXPECT_EQ(asm_mesh_field_add(m, "surfactant", 1, ASM_FIELD_CONSERVED), ASM_OK);
  EXPECT_EQ(asm_mesh_field_set(m, "surfactant", c.data(), c.size()), ASM_OK);
  return m;
}

// The countdowns to try for a call that makes `total` allocations.
std::vector<long> countdowns(long total, long dense, long samples) {
  std::vector<long> ks;
  for (long k = 1; k <= std::min(total, dense); ++k) ks.push_back(k);
  if (total > dense)
    for (long s = 1; s <= samples; ++s) ks.push_back(dense + (total - dense) * s / (samples + 1));
  return ks;
}

enum class Where { kCaller, kWorkers };

using ::test::Threads;

// Runs `call` on clones of `base` with every countdown, on the calling
// thread's allocations or on the workers'; each failure must be
// ASM_E_OUT_OF_MEMORY with the clone unchanged and valid. Returns how many
// injected failures were seen.
template <class Call>
long inject_allocation_failures(const asm_mesh* base, Call call, long dense, long samples,
                                Where where = Where::kCaller) {
  t_caller = true;
  // Count the allocations of one clean call, after a first one: a first
  // call also makes the one-time allocations of the process (OpenMP's
  // thread pool, static tables), which later calls do not repeat.
  asm_mesh* probe = nullptr;
  EXPECT_EQ(asm_mesh_clone(&probe, base), ASM_OK);
  EXPECT_EQ(call(probe), ASM_OK) << asm_last_error();
  asm_mesh_destroy(probe);
  EXPECT_EQ(asm_mesh_clone(&probe, base), ASM_OK);
  g_allocations = 0;
  g_worker_allocations = 0;
  const asm_status clean = call(probe);
  const long total = where == Where::kCaller ? g_allocations : g_worker_allocations.load();
  asm_mesh_destroy(probe);
  EXPECT_EQ(clean, ASM_OK) << asm_last_error();
  EXPECT_GT(total, where == Where::kCaller ? 10 : 0);
  ::testing::Test::RecordProperty(where == Where::kCaller ? "allocations" : "worker_allocations",
                                  std::to_string(total));

  const Snapshot before = snapshot(base);
  long failures = 0;
  for (long k : countdowns(total, dense, samples)) {
    asm_mesh* m = nullptr;
    EXPECT_EQ(asm_mesh_clone(&m, base), ASM_OK);
    g_worker_fired = false;
    if (where == Where::kCaller)
      g_countdown = k;
    else
      g_worker_countdown = k;
    const asm_status st = call(m);
    const bool fired = where == Where::kCaller ? g_countdown == 0 : g_worker_fired.load();
    g_countdown = 0;
    g_worker_countdown = 0;
    if (st != ASM_OK) {
      ++failures;
      EXPECT_TRUE(fired) << "k = " << k
                         << ": failed without an injected fault: " << asm_last_error();
      EXPECT_EQ(st, ASM_E_OUT_OF_MEMORY) << "k = " << k << ": " << asm_last_error();
      EXPECT_TRUE(snapshot(m) == before) << "k = " << k << ": mesh changed by a failed call";
      expect_valid(m);
    }
    asm_mesh_destroy(m);
  }
  return failures;
}

TEST(FailureInjection, RestructureSurvivesEveryAllocationFailure) {
  asm_mesh* base = sphere_with_field(1);  // 42 nodes -> ~190 at alpha 0.3: adds, flips, relaxes
  asm_params* p = nullptr;
  ASSERT_EQ(asm_params_create(&p), ASM_OK);
  ASSERT_EQ(asm_params_set_double(p, ASM_PARAM_ALPHA, 0.3), ASM_OK);
  const long failures = inject_allocation_failures(
      base, [&](asm_mesh* m) { return asm_restructure(m, p, nullptr); }, 120, 180);
  EXPECT_GT(failures, 250);
  asm_params_destroy(p);
  asm_mesh_destroy(base);
}

TEST(FailureInjection, StepSurvivesEveryAllocationFailure) {
  asm_mesh* base = sphere_with_field(1);
  double g[9];
  ASSERT_EQ(asm_flow_gradient(g, ASM_FLOW_SHEAR), ASM_OK);
  asm_velocity* v = nullptr;
  ASSERT_EQ(asm_velocity_create_drops(&v, g, 0.2, 3.0), ASM_OK);  // lambda != 1: iterative path
  asm_params* p = nullptr;
  ASSERT_EQ(asm_params_create(&p), ASM_OK);
  ASSERT_EQ(asm_params_set_double(p, ASM_PARAM_ALPHA, 0.4), ASM_OK);
  const long failures = inject_allocation_failures(
      base, [&](asm_mesh* m) { return asm_step(m, p, v, 0.01, nullptr); }, 120, 180);
  EXPECT_GT(failures, 250);
  asm_params_destroy(p);
  asm_velocity_destroy(v);
  asm_mesh_destroy(base);
}

// The same with two OpenMP threads, failing the allocations of the workers.
TEST(FailureInjection, RestructureSurvivesAllocationFailuresOnWorkerThreads) {
  const Threads threads(2);
  asm_mesh* base = sphere_with_field(1);
  asm_params* p = nullptr;
  ASSERT_EQ(asm_params_create(&p), ASM_OK);
  ASSERT_EQ(asm_params_set_double(p, ASM_PARAM_ALPHA, 0.3), ASM_OK);
  const long failures = inject_allocation_failures(
      base, [&](asm_mesh* m) { return asm_restructure(m, p, nullptr); }, 120, 180, Where::kWorkers);
  EXPECT_GT(failures, 0);
  ::testing::Test::RecordProperty("worker_failures", std::to_string(failures));
  asm_params_destroy(p);
  asm_mesh_destroy(base);
}

TEST(FailureInjection, StepSurvivesAllocationFailuresOnWorkerThreads) {
  const Threads threads(2);
  asm_mesh* base = sphere_with_field(1);
  double g[9];
  ASSERT_EQ(asm_flow_gradient(g, ASM_FLOW_SHEAR), ASM_OK);
  asm_velocity* v = nullptr;
  ASSERT_EQ(asm_velocity_create_drops(&v, g, 0.2, 3.0), ASM_OK);
  asm_params* p = nullptr;
  ASSERT_EQ(asm_params_create(&p), ASM_OK);
  ASSERT_EQ(asm_params_set_double(p, ASM_PARAM_ALPHA, 0.4), ASM_OK);
  const long failures = inject_allocation_failures(
      base, [&](asm_mesh* m) { return asm_step(m, p, v, 0.01, nullptr); }, 120, 180,
      Where::kWorkers);
  EXPECT_GT(failures, 0);
  ::testing::Test::RecordProperty("worker_failures", std::to_string(failures));
  asm_params_destroy(p);
  asm_velocity_destroy(v);
  asm_mesh_destroy(base);
}

// ---- callbacks failing at each of their calls ------------------------------

struct CallbackPlan {
  int fail_at = 0;  // 1-based call number that fails; 0 = never
  int calls = 0;
};

int length_cb(double* out, const asm_mesh*, const double* xyz, const double*, const double*,
              size_t n, void* ud) {
  auto* plan = static_cast<CallbackPlan*>(ud);
  if (++plan->calls == plan->fail_at) return 7;
  for (size_t i = 0; i < n; ++i) out[i] = xyz[3 * i + 2] > 0 ? 0.3 : INFINITY;
  return 0;
}

int velocity_cb(double* out, const double* xyz, size_t n, double, void* ud) {
  auto* plan = static_cast<CallbackPlan*>(ud);
  if (++plan->calls == plan->fail_at) return 3;
  for (size_t i = 0; i < n; ++i) {  // axisymmetric strain
    out[3 * i] = -0.5 * xyz[3 * i];
    out[3 * i + 1] = -0.5 * xyz[3 * i + 1];
    out[3 * i + 2] = xyz[3 * i + 2];
  }
  return 0;
}

TEST(FailureInjection, StepSurvivesEachCallbackFailing) {
  asm_params* p = nullptr;
  ASSERT_EQ(asm_params_create(&p), ASM_OK);
  ASSERT_EQ(asm_params_set_double(p, ASM_PARAM_ALPHA, 0.3), ASM_OK);
  // Count the calls of one clean step: the velocity callback once per stage,
  // the length callback once per restructuring.
  CallbackPlan vplan, lplan;
  asm_velocity* v = nullptr;
  ASSERT_EQ(asm_velocity_create_callback(&v, velocity_cb, &vplan), ASM_OK);
  asm_mesh* base = sphere_with_field(2);
  ASSERT_EQ(asm_mesh_add_length_scale(base, length_cb, &lplan), ASM_OK);
  {
    asm_mesh* m = nullptr;
    ASSERT_EQ(asm_mesh_clone(&m, base), ASM_OK);
    ASSERT_EQ(asm_step(m, p, v, 0.02, nullptr), ASM_OK) << asm_last_error();
    asm_mesh_destroy(m);
  }
  const int vcalls = vplan.calls, lcalls = lplan.calls;
  EXPECT_GE(vcalls, 2);  // second order: at least two velocity evaluations
  EXPECT_GE(lcalls, 1);
  const Snapshot before = snapshot(base);
  for (int which = 0; which < 2; ++which) {
    const int n = which == 0 ? vcalls : lcalls;
    for (int k = 1; k <= n; ++k) {
      vplan = {};
      lplan = {};
      (which == 0 ? vplan : lplan).fail_at = k;
      asm_mesh* m = nullptr;
      ASSERT_EQ(asm_mesh_clone(&m, base), ASM_OK);
      EXPECT_EQ(asm_step(m, p, v, 0.02, nullptr), ASM_E_CALLBACK)
          << (which == 0 ? "velocity" : "length") << " callback failing at call " << k;
      EXPECT_TRUE(snapshot(m) == before);
      expect_valid(m);
      asm_mesh_destroy(m);
    }
  }
  asm_velocity_destroy(v);
  asm_mesh_destroy(base);
  asm_params_destroy(p);
}

}  // namespace
