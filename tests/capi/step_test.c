/*
 * c.step: the Evolution section of asmesh.h -- imposed flows, velocity
 * sources, the mesh time, asm_mesh_velocities, asm_step and asm_advance:
 * arguments, host callbacks with user_data, failures that leave the mesh
 * unchanged bit for bit, the report struct, landing on t_end, the step cap,
 * a restructuring pass cap that only warns, and a relaxing drop end to end
 * (its P2 amplitude against the small-deformation rate, VALIDATION.md).
 */
#include <math.h>

#include "test_util.h"

/* ---------------------------------------------------------------- helpers */

/* Snapshot of everything a failed call must leave alone. */
typedef struct {
  double *xyz;
  int32_t *tri;
  size_t nv, nt;
  double time;
} snapshot;

static snapshot take(const asm_mesh *m) {
  snapshot s;
  tu_arrays(m, &s.xyz, &s.nv, &s.tri, &s.nt);
  TU_OK(asm_mesh_time(&s.time, m));
  return s;
}

static void expect_same(const asm_mesh *m, snapshot *s) {
  snapshot t = take(m);
  assert_int_equal(t.nv, s->nv);
  assert_int_equal(t.nt, s->nt);
  assert_memory_equal(t.xyz, s->xyz, 3 * s->nv * sizeof(double));
  assert_memory_equal(t.tri, s->tri, 3 * s->nt * sizeof(int32_t));
  assert_memory_equal(&t.time, &s->time, sizeof(double));
  free(t.xyz);
  free(t.tri);
  free(s->xyz);
  free(s->tri);
}

static asm_params *params_alpha(double alpha) {
  asm_params *p = NULL;
  TU_OK(asm_params_create(&p));
  TU_OK(asm_params_set_double(p, ASM_PARAM_ALPHA, alpha));
  return p;
}

/* A 162-node sphere restructured at alpha = 0.3 (161 nodes wanted), so that
 * the restructuring after a step has little to do. */
static asm_mesh *drop162(const asm_params *p) {
  asm_mesh *m = tu_sphere(2, 1.0, NULL);
  asm_status st = asm_restructure(m, p, NULL);
  if (st != ASM_OK && st != ASM_E_NOT_CONVERGED) TU_OK(st);
  return m;
}

typedef struct {
  int calls;
  double times[8];
  size_t n;
  int fail_on_call; /* return 7 on this call (0-based), -1 never */
  long nan_point;   /* NaN at this point on the second call, -1 never */
  double u0[3];     /* u = u0 */
} host_flow;

static int host_velocity(double *out, const double *xyz, size_t n, double t, void *user) {
  host_flow *h = (host_flow *)user;
  size_t i;
  const int call = h->calls++;
  (void)xyz;
  if (call < 8) h->times[call] = t;
  h->n = n;
  if (call == h->fail_on_call) return 7;
  for (i = 0; i < n; ++i) {
    out[3 * i] = h->u0[0];
    out[3 * i + 1] = h->u0[1];
    out[3 * i + 2] = h->u0[2];
  }
  if (call == 1 && h->nan_point >= 0) out[3 * h->nan_point + 2] = NAN;
  return 0;
}

static host_flow make_host(void) {
  host_flow h;
  memset(&h, 0, sizeof h);
  h.fail_on_call = -1;
  h.nan_point = -1;
  return h;
}

/* ------------------------------------------------------------------ flows */

static void test_flow_gradients(void **state) {
  double g[9];
  int i;
  (void)state;
  TU_OK(asm_flow_gradient(g, ASM_FLOW_NONE));
  for (i = 0; i < 9; ++i) assert_true(g[i] == 0.0);
  TU_OK(asm_flow_gradient(g, ASM_FLOW_SHEAR)); /* u = y e_x: G_01 = 1 */
  for (i = 0; i < 9; ++i) assert_true(g[i] == (i == 1 ? 1.0 : 0.0));
  TU_OK(asm_flow_gradient(g, ASM_FLOW_AXISYMMETRIC_STRAIN));
  assert_true(g[0] == -0.5 && g[4] == -0.5 && g[8] == 1.0);
  assert_true(g[1] == 0 && g[2] == 0 && g[3] == 0 && g[5] == 0 && g[6] == 0 && g[7] == 0);
  TU_OK(asm_flow_gradient(g, ASM_FLOW_PLANAR_EXTENSION));
  assert_true(g[0] == 1.0 && g[4] == -1.0 && g[8] == 0.0);
  TU_EXPECT_ERROR(asm_flow_gradient(g, 4), ASM_E_INVALID_ARGUMENT, "flow = 4");
  TU_EXPECT_ERROR(asm_flow_gradient(g, -1), ASM_E_INVALID_ARGUMENT, "flow = -1");
  TU_EXPECT_ERROR(asm_flow_gradient(NULL, 0), ASM_E_INVALID_ARGUMENT, "'out'");
}

static int never_called(double *out, const double *xyz, size_t n, double t, void *user) {
  (void)out, (void)xyz, (void)n, (void)t, (void)user;
  return 1;
}

static void test_velocity_constructors(void **state) {
  const double g[9] = {0, 1, 0, 0, 0, 0, 0, 0, 0};
  const double trace[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  double bad[9] = {0, 1, 0, 0, 0, 0, 0, 0, 0};
  const double u0_bad[3] = {0, INFINITY, 0};
  asm_velocity *v = (asm_velocity *)TU_POISON;
  (void)state;
  bad[5] = NAN;
  TU_EXPECT_ERROR(asm_velocity_create_linear(&v, NULL, NULL), ASM_E_INVALID_ARGUMENT,
                  "'gradient'");
  assert_null(v);
  v = (asm_velocity *)TU_POISON;
  TU_EXPECT_ERROR(asm_velocity_create_linear(&v, bad, NULL), ASM_E_INVALID_ARGUMENT,
                  "not finite");
  assert_null(v);
  TU_EXPECT_ERROR(asm_velocity_create_linear(&v, g, u0_bad), ASM_E_INVALID_ARGUMENT, "u0");
  TU_EXPECT_ERROR(asm_velocity_create_linear(NULL, g, NULL), ASM_E_INVALID_ARGUMENT, "'out'");
  TU_EXPECT_ERROR(asm_velocity_create_callback(&v, NULL, NULL), ASM_E_INVALID_ARGUMENT, "'fn'");
  TU_EXPECT_ERROR(asm_velocity_create_drops(&v, NULL, 0.0, 0.0), ASM_E_INVALID_ARGUMENT,
                  "viscosity ratio");
  TU_EXPECT_ERROR(asm_velocity_create_drops(&v, NULL, 0.0, -2.0), ASM_E_INVALID_ARGUMENT,
                  "viscosity ratio");
  TU_EXPECT_ERROR(asm_velocity_create_drops(&v, NULL, 0.0, INFINITY), ASM_E_INVALID_ARGUMENT,
                  "viscosity ratio");
  TU_EXPECT_ERROR(asm_velocity_create_drops(&v, g, NAN, 1.0), ASM_E_INVALID_ARGUMENT,
                  "capillary number");
  TU_EXPECT_ERROR(asm_velocity_create_drops(&v, trace, 0.1, 1.0), ASM_E_INVALID_ARGUMENT,
                  "incompressible");
  TU_EXPECT_ERROR(asm_velocity_create_drops(&v, bad, 0.1, 1.0), ASM_E_INVALID_ARGUMENT,
                  "not finite");
  assert_null(v);
  TU_OK(asm_velocity_create_linear(&v, g, NULL));
  asm_velocity_destroy(v);
  TU_OK(asm_velocity_create_callback(&v, never_called, NULL));
  asm_velocity_destroy(v);
  TU_OK(asm_velocity_create_drops(&v, g, 0.2, 3.0));
  asm_velocity_destroy(v);
  TU_OK(asm_velocity_create_drops(&v, NULL, 0.0, 1.0));
  asm_velocity_destroy(v);
  asm_velocity_destroy(NULL);
}

/* ------------------------------------------------------------------- time */

static void test_time_and_clone(void **state) {
  asm_mesh *m = tu_sphere(1, 1.0, NULL), *c = NULL;
  double t = -1;
  (void)state;
  TU_OK(asm_mesh_time(&t, m));
  assert_true(t == 0.0);
  TU_OK(asm_mesh_set_time(m, 2.5));
  TU_EXPECT_ERROR(asm_mesh_set_time(m, NAN), ASM_E_INVALID_ARGUMENT, "time");
  TU_EXPECT_ERROR(asm_mesh_set_time(m, -INFINITY), ASM_E_INVALID_ARGUMENT, "time");
  TU_EXPECT_ERROR(asm_mesh_time(NULL, m), ASM_E_INVALID_ARGUMENT, "'out'");
  TU_EXPECT_ERROR(asm_mesh_time(&t, NULL), ASM_E_INVALID_ARGUMENT, "'mesh'");
  TU_OK(asm_mesh_time(&t, m));
  assert_true(t == 2.5);
  TU_OK(asm_mesh_clone(&c, m));
  TU_OK(asm_mesh_time(&t, c));
  assert_true(t == 2.5);
  asm_mesh_destroy(c);
  asm_mesh_destroy(m);
}

/* ------------------------------------------------------------- velocities */

static void test_mesh_velocities_equal_the_source(void **state) {
  const double g[9] = {0.1, 0.5, 0, -0.3, 0.2, 0.4, 0, 0.7, -0.3};
  const double u0[3] = {1.0, -2.0, 0.5};
  asm_mesh *m = tu_sphere(2, 1.0, NULL);
  asm_velocity *v = NULL;
  host_flow h = make_host();
  double *xyz, *u;
  int32_t *tri;
  size_t nv, nt, i;
  int a, b;
  (void)state;
  tu_arrays(m, &xyz, &nv, &tri, &nt);
  u = (double *)malloc(3 * nv * sizeof(double));
  TU_OK(asm_mesh_set_time(m, 4.0));

  TU_OK(asm_velocity_create_linear(&v, g, u0));
  TU_OK(asm_mesh_velocities(u, nv, m, NULL, v));
  for (i = 0; i < nv; ++i)
    for (a = 0; a < 3; ++a) {
      double e = u0[a];
      for (b = 0; b < 3; ++b) e += g[3 * a + b] * xyz[3 * i + b];
      assert_true(fabs(u[3 * i + a] - e) < 1e-15);
    }
  TU_EXPECT_ERROR(asm_mesh_velocities(u, nv - 1, m, NULL, v), ASM_E_INVALID_ARGUMENT,
                  "capacity");
  TU_EXPECT_ERROR(asm_mesh_velocities(u, nv, m, NULL, NULL), ASM_E_INVALID_ARGUMENT,
                  "'velocity'");
  asm_velocity_destroy(v);

  /* A callback gets every vertex once, at the mesh's time. */
  h.u0[0] = 0.25;
  TU_OK(asm_velocity_create_callback(&v, host_velocity, &h));
  TU_OK(asm_mesh_velocities(u, nv, m, NULL, v));
  assert_int_equal(h.calls, 1);
  assert_int_equal(h.n, nv);
  assert_true(h.times[0] == 4.0);
  for (i = 0; i < nv; ++i) assert_true(u[3 * i] == 0.25 && u[3 * i + 1] == 0 && u[3 * i + 2] == 0);
  asm_velocity_destroy(v);

  /* A spherical drop at rest: zero up to the O(1/N) discretisation error
   * (evolve_drops_test measures the order). */
  TU_OK(asm_velocity_create_drops(&v, NULL, 0.0, 1.0));
  TU_OK(asm_mesh_velocities(u, nv, m, NULL, v));
  for (i = 0; i < 3 * nv; ++i) assert_true(fabs(u[i]) < 1e-3);
  asm_velocity_destroy(v);
  /* At lambda = 1 a sphere (uniform traction) in Ca G x moves with the
   * imposed flow, u = Ca G x (eq. 17; the gradient is row-major). */
  {
    const double shear_like[9] = {0, 1, 0, 0, 0, 0.5, 0, 0, 0};
    TU_OK(asm_velocity_create_drops(&v, shear_like, 0.3, 1.0));
    TU_OK(asm_mesh_velocities(u, nv, m, NULL, v));
    for (i = 0; i < nv; ++i) {
      assert_true(fabs(u[3 * i] - 0.3 * xyz[3 * i + 1]) < 1e-3);
      assert_true(fabs(u[3 * i + 1] - 0.15 * xyz[3 * i + 2]) < 1e-3);
      assert_true(fabs(u[3 * i + 2]) < 1e-3);
    }
    asm_velocity_destroy(v);
  }
  free(u);
  free(xyz);
  free(tri);
  asm_mesh_destroy(m);
}

/* ------------------------------------------------------------------- step */

static void test_step_with_host_callback(void **state) {
  asm_params *p = params_alpha(0.3);
  asm_mesh *m = drop162(p);
  asm_velocity *v = NULL;
  host_flow h = make_host();
  asm_step_report r;
  double t = 0, vol = 0;
  size_t nv = 0;
  (void)state;
  h.u0[0] = 0.5;
  h.u0[2] = -1.0;
  TU_OK(asm_velocity_create_callback(&v, host_velocity, &h));
  TU_OK(asm_mesh_set_time(m, 1.0));
  TU_OK(asm_mesh_vertex_count(&nv, m));
  memset(&r, 0xab, sizeof r);
  r.struct_size = sizeof r;
  TU_OK(asm_step(m, p, v, 0.2, &r));
  /* Two stages, at t and t + dt, on the calling thread with user_data. */
  assert_int_equal(h.calls, 2);
  assert_int_equal(h.n, nv);
  assert_true(h.times[0] == 1.0);
  assert_true(h.times[1] == 1.2);
  TU_OK(asm_mesh_time(&t, m));
  assert_true(t == 1.2);
  /* A translation: every node is on the unit sphere about u0 dt = (0.1, 0,
   * -0.2). The step itself is exact; the restructuring after it places its
   * nodes on the local parabolic fits, 2e-3 off the sphere at 162 nodes. */
  {
    double *xyz;
    int32_t *tri;
    size_t n1, nt1, i;
    tu_arrays(m, &xyz, &n1, &tri, &nt1);
    for (i = 0; i < n1; ++i) {
      const double dx = xyz[3 * i] - 0.1, dy = xyz[3 * i + 1], dz = xyz[3 * i + 2] + 0.2;
      assert_true(fabs(sqrt(dx * dx + dy * dy + dz * dz) - 1.0) < 5e-3);
    }
    free(xyz);
    free(tri);
  }
  /* The report. */
  TU_OK(asm_mesh_vertex_count(&nv, m));
  TU_OK(asm_mesh_volume(&vol, m, ASM_ALL_SURFACES));
  assert_int_equal(r.struct_size, sizeof r);
  assert_true(r.time == 1.2);
  assert_true(r.dt == 0.2);
  assert_int_equal(r.steps, 1);
  assert_int_equal(r.vertices, (int64_t)nv);
  assert_int_equal(r.iterations, 0);
  assert_true(r.residual == 0.0);
  assert_true(fabs(r.max_speed - sqrt(1.25)) < 1e-15);
  assert_true(r.volume == vol);
  assert_true(r.nodes_added >= 0 && r.nodes_removed >= 0 && r.flips >= 0);
  assert_int_equal(r.restructure_converged, 1);
  assert_true(r.seconds_velocity >= 0 && r.seconds_restructure >= 0);
  /* report may be NULL; dt = 0 is the automatic step. */
  TU_OK(asm_step(m, p, v, 0.0, NULL));
  asm_velocity_destroy(v);
  asm_mesh_destroy(m);
  asm_params_destroy(p);
}

static void test_step_failures_leave_the_mesh_unchanged(void **state) {
  asm_params *p = params_alpha(0.3);
  asm_mesh *m = drop162(p);
  asm_velocity *v = NULL, *shrink = NULL;
  host_flow h = make_host();
  const double minus_identity[9] = {-1, 0, 0, 0, -1, 0, 0, 0, -1};
  asm_step_report r;
  snapshot s;
  (void)state;
  TU_OK(asm_mesh_set_time(m, 0.5));
  s = take(m);
  TU_OK(asm_velocity_create_callback(&v, host_velocity, &h));

  /* The callback fails on its second call (second stage). */
  h.fail_on_call = 1;
  TU_EXPECT_ERROR(asm_step(m, p, v, 0.1, NULL), ASM_E_CALLBACK, "returned 7");
  /* A NaN velocity, named by its vertex. */
  h = make_host();
  h.nan_point = 42;
  TU_EXPECT_ERROR(asm_step(m, p, v, 0.1, NULL), ASM_E_CALLBACK, "vertex 42 ", "non-finite");
  /* Bad steps. */
  h = make_host();
  TU_EXPECT_ERROR(asm_step(m, p, v, -0.1, NULL), ASM_E_INVALID_ARGUMENT, "dt = -0.1");
  TU_EXPECT_ERROR(asm_step(m, p, v, NAN, NULL), ASM_E_INVALID_ARGUMENT, "dt = ");
  TU_EXPECT_ERROR(asm_step(m, p, v, INFINITY, NULL), ASM_E_INVALID_ARGUMENT, "dt = ");
  assert_int_equal(h.calls, 0);
  TU_EXPECT_ERROR(asm_step(NULL, p, v, 0.1, NULL), ASM_E_INVALID_ARGUMENT, "'mesh'");
  TU_EXPECT_ERROR(asm_step(m, p, NULL, 0.1, NULL), ASM_E_INVALID_ARGUMENT, "'velocity'");
  /* A report whose struct_size is not set is refused before anything moves. */
  r.struct_size = 3;
  TU_EXPECT_ERROR(asm_step(m, p, v, 0.1, &r), ASM_E_INVALID_ARGUMENT, "struct_size");
  assert_int_equal(h.calls, 0);
  /* A fold: u = -x with dt = 1.5 turns the drop inside out. */
  TU_OK(asm_velocity_create_linear(&shrink, minus_identity, NULL));
  TU_EXPECT_ERROR(asm_step(m, p, shrink, 1.5, NULL), ASM_E_INVALID_MESH, "take a smaller dt");
  expect_same(m, &s);
  asm_velocity_destroy(shrink);
  asm_velocity_destroy(v);
  asm_mesh_destroy(m);
  asm_params_destroy(p);
}

static void test_short_report_struct(void **state) {
  /* A host compiled against a shorter struct: only struct_size bytes are
   * written. */
  asm_params *p = params_alpha(0.3);
  asm_mesh *m = drop162(p);
  asm_velocity *v = NULL;
  const double u0[3] = {0.1, 0, 0};
  const double zero[9] = {0};
  asm_step_report r;
  const size_t short_size = offsetof(asm_step_report, steps);
  unsigned char *bytes = (unsigned char *)&r;
  size_t i;
  (void)state;
  TU_OK(asm_velocity_create_linear(&v, zero, u0));
  memset(&r, 0xcd, sizeof r);
  r.struct_size = short_size;
  TU_OK(asm_step(m, p, v, 0.25, &r));
  assert_int_equal(r.struct_size, short_size);
  assert_true(r.time == 0.25 && r.dt == 0.25);
  for (i = short_size; i < sizeof r; ++i) assert_int_equal(bytes[i], 0xcd);
  asm_velocity_destroy(v);
  asm_mesh_destroy(m);
  asm_params_destroy(p);
}

/* A pass cap of 1 on a mesh that needs many passes: the step succeeds, the
 * report says restructure_converged = 0 and a warning is logged. */
static int g_warnings;
static void count_warnings(int32_t level, const char *message, void *user) {
  (void)user;
  if (level == ASM_LOG_WARNING && strstr(message, "asm_step") && strstr(message, "pass cap"))
    ++g_warnings;
}

static void test_restructure_pass_cap_only_warns(void **state) {
  asm_params *p = params_alpha(0.3);
  asm_mesh *m = tu_sphere(4, 1.0, NULL); /* 2562 nodes, 161 wanted */
  asm_velocity *v = NULL;
  const double zero[9] = {0};
  const double u0[3] = {0, 0, 0.1};
  asm_step_report r;
  double t = 0;
  size_t nv = 0;
  (void)state;
  TU_OK(asm_params_set_int(p, ASM_PARAM_MAX_PASSES, 1));
  TU_OK(asm_velocity_create_linear(&v, zero, u0));
  g_warnings = 0;
  asm_set_log_callback(count_warnings, ASM_LOG_WARNING, NULL);
  r.struct_size = sizeof r;
  TU_OK(asm_step(m, p, v, 0.01, &r));
  asm_set_log_callback(NULL, 0, NULL);
  assert_int_equal(r.restructure_converged, 0);
  assert_int_equal(g_warnings, 1);
  TU_OK(asm_mesh_time(&t, m));
  assert_true(t == 0.01);
  TU_OK(asm_mesh_vertex_count(&nv, m));
  assert_int_equal(r.vertices, (int64_t)nv);
  assert_true(nv < 2562); /* it did restructure */
  asm_velocity_destroy(v);
  asm_mesh_destroy(m);
  asm_params_destroy(p);
}

/* ---------------------------------------------------------------- advance */

static void test_advance_lands_on_t_end(void **state) {
  asm_params *p = params_alpha(0.3);
  asm_mesh *m = drop162(p);
  asm_velocity *v = NULL;
  const double zero[9] = {0};
  const double u0[3] = {0, 0.2, 0};
  asm_step_report r;
  double t = 0, c = 0;
  (void)state;
  TU_OK(asm_params_set_double(p, ASM_PARAM_TIME_STEP_FACTOR, 1.0));
  TU_OK(asm_params_get_double(&c, p, ASM_PARAM_TIME_STEP_FACTOR));
  TU_OK(asm_velocity_create_linear(&v, zero, u0));
  memset(&r, 0, sizeof r);
  r.struct_size = sizeof r;
  TU_OK(asm_advance(m, p, v, 0.77, 1000, &r));
  TU_OK(asm_mesh_time(&t, m));
  assert_true(t == 0.77); /* exactly */
  assert_true(r.time == 0.77);
  /* l_min of a 162-node unit sphere is about 0.2: dt ~ 0.2, a few steps,
   * the last one shortened. */
  assert_true(r.steps >= 3 && r.steps <= 8);
  assert_true(r.dt > 0 && r.dt <= 0.77);
  assert_int_equal(r.restructure_converged, 1);

  /* t_end at or before the mesh time: nothing to do. */
  memset(&r, 0, sizeof r);
  r.struct_size = sizeof r;
  TU_OK(asm_advance(m, p, v, 0.77, 1000, &r));
  assert_int_equal(r.steps, 0);
  assert_true(r.time == 0.77);
  TU_OK(asm_advance(m, p, v, -5.0, 0, &r));
  assert_int_equal(r.steps, 0);

  /* The step cap: ASM_E_LIMIT, the mesh valid at the time reached. */
  memset(&r, 0, sizeof r);
  r.struct_size = sizeof r;
  TU_EXPECT_ERROR(asm_advance(m, p, v, 100.0, 2, &r), ASM_E_LIMIT, "max_steps = 2");
  assert_int_equal(r.steps, 2);
  TU_OK(asm_mesh_time(&t, m));
  assert_true(t > 0.77 && t < 100.0);
  assert_true(r.time == t);

  TU_EXPECT_ERROR(asm_advance(m, p, v, NAN, 10, &r), ASM_E_INVALID_ARGUMENT, "t_end");
  TU_EXPECT_ERROR(asm_advance(m, p, v, 1e3, -1, &r), ASM_E_INVALID_ARGUMENT, "max_steps");
  asm_velocity_destroy(v);
  asm_mesh_destroy(m);
  asm_params_destroy(p);
}

static void test_advance_error_reports_progress(void **state) {
  /* The callback fails on the 5th call (third step): two steps are kept. */
  asm_params *p = params_alpha(0.3);
  asm_mesh *m = drop162(p);
  asm_velocity *v = NULL;
  host_flow h = make_host();
  asm_step_report r;
  double t0 = 0, t = 0;
  (void)state;
  h.fail_on_call = 4;
  TU_OK(asm_velocity_create_callback(&v, host_velocity, &h));
  memset(&r, 0, sizeof r);
  r.struct_size = sizeof r;
  TU_EXPECT_ERROR(asm_advance(m, p, v, 50.0, 100, &r), ASM_E_CALLBACK, "returned 7");
  assert_int_equal(r.steps, 2);
  TU_OK(asm_mesh_time(&t, m));
  assert_true(t > t0);
  assert_true(r.time == t);
  assert_true(h.times[2] == h.times[1]); /* step 2 starts where step 1's stage 2 was */
  asm_velocity_destroy(v);
  asm_mesh_destroy(m);
  asm_params_destroy(p);
}

/* ----------------------------------------------------- drop, end to end */

static double g_eps = 0.02;
static int p2_radius(double *r, const double *d, size_t n, void *user) {
  size_t i;
  (void)user;
  for (i = 0; i < n; ++i) r[i] = 1.0 + g_eps * 0.5 * (3 * d[3 * i + 2] * d[3 * i + 2] - 1);
  return 0;
}

/* P2 amplitude: least squares of |x - c| on {1, P2(cos theta)}, node areas
 * as weights. */
static double p2_amplitude(const asm_mesh *m) {
  double *xyz, c[3], s11 = 0, s12 = 0, s22 = 0, b1 = 0, b2 = 0, *w;
  int32_t *tri;
  size_t nv, nt, i;
  int k;
  tu_arrays(m, &xyz, &nv, &tri, &nt);
  TU_OK(asm_mesh_centroid(c, m, ASM_ALL_SURFACES));
  w = (double *)calloc(nv, sizeof(double));
  for (i = 0; i < nt; ++i) {
    const double *a = xyz + 3 * tri[3 * i], *b = xyz + 3 * tri[3 * i + 1],
                 *e = xyz + 3 * tri[3 * i + 2];
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    const double v[3] = {e[0] - a[0], e[1] - a[1], e[2] - a[2]};
    const double x = u[1] * v[2] - u[2] * v[1], y = u[2] * v[0] - u[0] * v[2],
                 z = u[0] * v[1] - u[1] * v[0];
    for (k = 0; k < 3; ++k) w[tri[3 * i + k]] += sqrt(x * x + y * y + z * z) / 6;
  }
  for (i = 0; i < nv; ++i) {
    const double dx = xyz[3 * i] - c[0], dy = xyz[3 * i + 1] - c[1], dz = xyz[3 * i + 2] - c[2];
    const double r = sqrt(dx * dx + dy * dy + dz * dz), q = 0.5 * (3 * dz * dz / (r * r) - 1);
    s11 += w[i];
    s12 += w[i] * q;
    s22 += w[i] * q * q;
    b1 += w[i] * r;
    b2 += w[i] * r * q;
  }
  free(w);
  free(xyz);
  free(tri);
  return (s11 * b2 - s12 * b1) / (s11 * s22 - s12 * s12);
}

static void test_relaxing_drop_end_to_end(void **state) {
  /* r = 1 + 0.02 P2 at lambda = 1, alpha = 0.2 (about 370 nodes), automatic
   * steps with restructuring: the amplitude decays as exp(-t / tau),
   * tau = 35/16 (Taylor; VALIDATION.md), and the volume is conserved.
   * Measured over t in [0, 1] (14 steps): the rate is 1.3 % slow, about
   * the O(eps) nonlinear correction at eps = 0.02 (1.4 %; evolve_drops_test
   * and docs/evolve.md separate it from the O(1/N) discretisation); the time
   * error at the default step is 0.04 %. */
  asm_params *p = params_alpha(0.2);
  asm_mesh *m = NULL;
  asm_velocity *v = NULL;
  asm_step_report r;
  double a0, a1, v0, v1, rate;
  asm_status st;
  (void)state;
  TU_OK(asm_mesh_create_star(&m, 3, p2_radius, NULL, NULL));
  st = asm_restructure(m, p, NULL);
  if (st != ASM_OK && st != ASM_E_NOT_CONVERGED) TU_OK(st);
  a0 = p2_amplitude(m);
  TU_OK(asm_mesh_volume(&v0, m, ASM_ALL_SURFACES));
  TU_OK(asm_velocity_create_drops(&v, NULL, 0.0, 1.0));
  r.struct_size = sizeof r;
  TU_OK(asm_advance(m, p, v, 1.0, 1000, &r));
  a1 = p2_amplitude(m);
  TU_OK(asm_mesh_volume(&v1, m, ASM_ALL_SURFACES));
  rate = -log(a1 / a0) / 1.0;
  print_message("relaxation through asm_advance: %lld steps, %lld nodes, rate %.4f (exact %.4f), "
                "volume drift %.2e\n",
                (long long)r.steps, (long long)r.vertices, rate, 16.0 / 35.0, v1 / v0 - 1);
  assert_true(fabs(rate * 35.0 / 16.0 - 1.0) < 0.05);
  assert_true(fabs(v1 / v0 - 1.0) < 5e-4);
  assert_int_equal(r.iterations, 0); /* lambda = 1 is explicit */
  asm_velocity_destroy(v);
  asm_mesh_destroy(m);
  asm_params_destroy(p);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_flow_gradients),
      cmocka_unit_test(test_velocity_constructors),
      cmocka_unit_test(test_time_and_clone),
      cmocka_unit_test(test_mesh_velocities_equal_the_source),
      cmocka_unit_test(test_step_with_host_callback),
      cmocka_unit_test(test_step_failures_leave_the_mesh_unchanged),
      cmocka_unit_test(test_short_report_struct),
      cmocka_unit_test(test_restructure_pass_cap_only_warns),
      cmocka_unit_test(test_advance_lands_on_t_end),
      cmocka_unit_test(test_advance_error_reports_progress),
      cmocka_unit_test(test_relaxing_drop_end_to_end),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
