/*
 * c.threads: distinct handles used from distinct threads at once (header,
 * "Thread safety"). Eight threads, each with its own meshes, restructure
 * and step concurrently; every result must equal, bit for bit, the result
 * of the same calls made on one thread beforehand. Meanwhile one thread
 * fails calls repeatedly and another succeeds: each sees only its own last
 * error. Also built with ThreadSanitizer (tools/run-tsan-tests.sh).
 */
#define _POSIX_C_SOURCE 200809L

#include <math.h>
#include <pthread.h>

#include "test_util.h"

#define N_WORKERS 8
#define N_STEPS 2

/* One unit of work: restructure a sphere, then step a drop in shear. The
 * parameters vary with `variant` so that threads do not all compute the
 * same thing. */
typedef struct {
  int variant;
  asm_status status;
  char message[512];
  size_t n_restructured, n_stepped;
  double *restructured; /* xyz after asm_restructure */
  double *stepped;      /* xyz after N_STEPS asm_step */
  double time;
} work;

static void record_failure(work *w, asm_status st, const char *what) {
  if (w->status != ASM_OK) return;
  w->status = st;
  snprintf(w->message, sizeof w->message, "%s: %s: %s", what, asm_status_string(st),
           asm_last_error());
}

static double *copy_vertices(asm_mesh *m, size_t *n) {
  double *xyz;
  if (asm_mesh_vertex_count(n, m) != ASM_OK) return NULL;
  xyz = malloc(3 * *n * sizeof *xyz);
  if (xyz && asm_mesh_get_vertices(xyz, *n, m) != ASM_OK) {
    free(xyz);
    return NULL;
  }
  return xyz;
}

static void do_work(work *w) {
  asm_params *p = NULL;
  asm_mesh *m = NULL;
  asm_velocity *v = NULL;
  double g[9];
  asm_status st;
  int k;
  const double alpha = w->variant % 2 ? 0.3 : 0.25;
  const double ca = 0.1 + 0.05 * (w->variant % 4);

  w->status = ASM_OK;
  if ((st = asm_params_create(&p)) != ASM_OK) {
    record_failure(w, st, "asm_params_create");
    return;
  }
  if ((st = asm_params_set_double(p, ASM_PARAM_ALPHA, alpha)) != ASM_OK)
    record_failure(w, st, "set alpha");
  if (w->status == ASM_OK && (st = asm_mesh_create_sphere(&m, 3, 1.0, NULL)) != ASM_OK)
    record_failure(w, st, "create sphere");
  if (w->status == ASM_OK && (st = asm_restructure(m, p, NULL)) != ASM_OK)
    record_failure(w, st, "asm_restructure");
  if (w->status == ASM_OK) w->restructured = copy_vertices(m, &w->n_restructured);
  asm_mesh_destroy(m);
  m = NULL;

  if (w->status == ASM_OK && (st = asm_flow_gradient(g, ASM_FLOW_SHEAR)) != ASM_OK)
    record_failure(w, st, "asm_flow_gradient");
  if (w->status == ASM_OK && (st = asm_velocity_create_drops(&v, g, ca, 1.0)) != ASM_OK)
    record_failure(w, st, "asm_velocity_create_drops");
  if (w->status == ASM_OK && (st = asm_mesh_create_sphere(&m, 2, 1.0, NULL)) != ASM_OK)
    record_failure(w, st, "create sphere");
  for (k = 0; k < N_STEPS && w->status == ASM_OK; ++k)
    if ((st = asm_step(m, p, v, 0.02, NULL)) != ASM_OK) record_failure(w, st, "asm_step");
  if (w->status == ASM_OK) {
    w->stepped = copy_vertices(m, &w->n_stepped);
    if ((st = asm_mesh_time(&w->time, m)) != ASM_OK) record_failure(w, st, "asm_mesh_time");
  }
  asm_mesh_destroy(m);
  asm_velocity_destroy(v);
  asm_params_destroy(p);
}

static void *worker(void *arg) {
  do_work((work *)arg);
  return NULL;
}

static void free_work(work *w) {
  free(w->restructured);
  free(w->stepped);
}

static void test_concurrent_restructure_and_step_match_serial(void **state) {
  work ref[4], par[N_WORKERS];
  pthread_t th[N_WORKERS];
  int i;
  (void)state;
  memset(ref, 0, sizeof ref);
  memset(par, 0, sizeof par);
  for (i = 0; i < 4; ++i) {
    ref[i].variant = i;
    do_work(&ref[i]);
    if (ref[i].status != ASM_OK) fail_msg("serial variant %d: %s", i, ref[i].message);
  }
  for (i = 0; i < N_WORKERS; ++i) {
    par[i].variant = i % 4;
    assert_int_equal(pthread_create(&th[i], NULL, worker, &par[i]), 0);
  }
  for (i = 0; i < N_WORKERS; ++i) assert_int_equal(pthread_join(th[i], NULL), 0);
  for (i = 0; i < N_WORKERS; ++i) {
    const work *r = &ref[i % 4];
    if (par[i].status != ASM_OK) fail_msg("thread %d: %s", i, par[i].message);
    assert_int_equal(par[i].n_restructured, r->n_restructured);
    assert_memory_equal(par[i].restructured, r->restructured,
                        3 * r->n_restructured * sizeof(double));
    assert_int_equal(par[i].n_stepped, r->n_stepped);
    assert_memory_equal(par[i].stepped, r->stepped, 3 * r->n_stepped * sizeof(double));
    assert_true(par[i].time == r->time);
  }
  /* The variants really differ (the comparison above is not trivially true). */
  assert_true(ref[0].n_restructured != ref[1].n_restructured);
  for (i = 0; i < 4; ++i) free_work(&ref[i]);
  for (i = 0; i < N_WORKERS; ++i) free_work(&par[i]);
}

/* ---- the last error is per thread ---------------------------------------- */

#define N_ROUNDS 2000

typedef struct {
  int failing;
  int wrong; /* rounds in which the thread saw a message not its own */
} error_job;

static void *error_worker(void *arg) {
  error_job *job = arg;
  const double xyz[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  const int32_t bad[12] = {0, 2, 1, 0, 1, 77, 0, 3, 2, 1, 2, 3}; /* vertex 77 */
  int r;
  for (r = 0; r < N_ROUNDS; ++r) {
    if (job->failing) {
      asm_mesh *m = NULL;
      if (asm_mesh_create(&m, xyz, 4, bad, 4) != ASM_E_INVALID_MESH ||
          strstr(asm_last_error(), "77") == NULL)
        ++job->wrong;
    } else {
      size_t n = 0;
      asm_mesh *m = NULL;
      if (asm_mesh_create_sphere(&m, 0, 1.0, NULL) != ASM_OK ||
          asm_mesh_vertex_count(&n, m) != ASM_OK || n != 12 || asm_last_error()[0] != '\0')
        ++job->wrong;
      asm_mesh_destroy(m);
    }
  }
  return NULL;
}

static void test_last_error_is_thread_local_under_contention(void **state) {
  error_job jobs[2] = {{1, 0}, {0, 0}};
  pthread_t th[2];
  int i;
  (void)state;
  for (i = 0; i < 2; ++i) assert_int_equal(pthread_create(&th[i], NULL, error_worker, &jobs[i]), 0);
  for (i = 0; i < 2; ++i) assert_int_equal(pthread_join(th[i], NULL), 0);
  assert_int_equal(jobs[0].wrong, 0);
  assert_int_equal(jobs[1].wrong, 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_concurrent_restructure_and_step_match_serial),
      cmocka_unit_test(test_last_error_is_thread_local_under_contention),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
