/*
 * c.errors: status strings, the thread-local last error, the log callback,
 * versions, asm_free and destroy(NULL).
 */
#define _POSIX_C_SOURCE 200809L

#include <pthread.h>

#include "test_util.h"

static void test_status_strings(void **state) {
  static const struct {
    asm_status code;
    const char *name;
  } codes[] = {
      {ASM_OK, "ASM_OK"},
      {ASM_E_INVALID_ARGUMENT, "ASM_E_INVALID_ARGUMENT"},
      {ASM_E_INVALID_MESH, "ASM_E_INVALID_MESH"},
      {ASM_E_IO, "ASM_E_IO"},
      {ASM_E_FORMAT, "ASM_E_FORMAT"},
      {ASM_E_OUT_OF_MEMORY, "ASM_E_OUT_OF_MEMORY"},
      {ASM_E_CALLBACK, "ASM_E_CALLBACK"},
      {ASM_E_NOT_CONVERGED, "ASM_E_NOT_CONVERGED"},
      {ASM_E_UNSUPPORTED, "ASM_E_UNSUPPORTED"},
      {ASM_E_INTERNAL, "ASM_E_INTERNAL"},
      {ASM_E_LIMIT, "ASM_E_LIMIT"},
      {ASM_E_NOT_FOUND, "ASM_E_NOT_FOUND"},
  };
  static const asm_status unknown[] = {1, 2, -12, -100, 1000, INT32_MIN, INT32_MAX};
  size_t i, j;
  (void)state;
  assert_int_equal(ASM_OK, 0);
  for (i = 0; i < sizeof codes / sizeof codes[0]; ++i) {
    const char *s = asm_status_string(codes[i].code);
    assert_non_null(s);
    assert_string_equal(s, codes[i].name);
    if (codes[i].code != ASM_OK) assert_true(codes[i].code < 0); /* negative errors */
    for (j = 0; j < i; ++j) assert_int_not_equal(codes[i].code, codes[j].code);
  }
  for (i = 0; i < sizeof unknown / sizeof unknown[0]; ++i) {
    const char *s = asm_status_string(unknown[i]);
    assert_non_null(s);
    assert_true(strlen(s) > 0);
    for (j = 0; j < sizeof codes / sizeof codes[0]; ++j)
      assert_string_not_equal(s, codes[j].name);
  }
}

/* ---- last error ------------------------------------------------------- */

typedef struct {
  char first[256]; /* asm_last_error() at thread start */
  char own[256];
  asm_status status;
} thread_result;

static void *fresh_thread(void *arg) {
  thread_result *r = (thread_result *)arg;
  asm_mesh *m = NULL;
  snprintf(r->first, sizeof r->first, "%s", asm_last_error());
  /* Fails in this thread: a sphere with a negative radius. */
  r->status = asm_mesh_create_sphere(&m, 1, -3.0, NULL);
  snprintf(r->own, sizeof r->own, "%s", asm_last_error());
  return NULL;
}

static void test_last_error_never_null(void **state) {
  asm_mesh *m = NULL;
  (void)state;
  assert_non_null(asm_last_error());
  TU_EXPECT_ERROR(asm_mesh_create(&m, NULL, 0, NULL, 0), ASM_E_INVALID_ARGUMENT,
                  "asm_mesh_create", NULL);
  assert_non_null(asm_last_error());
  assert_true(strlen(asm_last_error()) > 0);
}

static void test_last_error_is_thread_local(void **state) {
  pthread_t th;
  thread_result r;
  char mine[256];
  asm_params *p = NULL;
  (void)state;
  TU_OK(asm_params_create(&p));
  TU_EXPECT_ERROR(asm_params_set_double(p, ASM_PARAM_ALPHA, 99.0), ASM_E_INVALID_ARGUMENT,
                  "alpha", NULL);
  snprintf(mine, sizeof mine, "%s", asm_last_error());

  memset(&r, 0, sizeof r);
  assert_int_equal(pthread_create(&th, NULL, fresh_thread, &r), 0);
  assert_int_equal(pthread_join(th, NULL), 0);
  /* A new thread starts with "" and sees only its own failure. */
  assert_string_equal(r.first, "");
  assert_int_equal(r.status, ASM_E_INVALID_ARGUMENT);
  assert_non_null(strstr(r.own, "radius"));
  assert_null(strstr(r.own, "alpha"));
  /* The main thread's message is untouched. */
  assert_string_equal(asm_last_error(), mine);
  asm_params_destroy(p);
}

static void test_success_keeps_last_error(void **state) {
  /* Documented: the message stays valid until the next *failing* call. */
  char before[256];
  asm_mesh *m = NULL;
  size_t n = 0;
  (void)state;
  TU_EXPECT_ERROR(asm_mesh_vertex_count(&n, NULL), ASM_E_INVALID_ARGUMENT, "mesh", NULL);
  snprintf(before, sizeof before, "%s", asm_last_error());
  m = tu_octahedron();
  TU_OK(asm_mesh_vertex_count(&n, m));
  assert_string_equal(asm_last_error(), before);
  asm_mesh_destroy(m);
}

static void test_message_names_function(void **state) {
  size_t n = 0;
  double d = 0;
  (void)state;
  TU_EXPECT_ERROR(asm_mesh_triangle_count(&n, NULL), ASM_E_INVALID_ARGUMENT,
                  "asm_mesh_triangle_count", "'mesh'");
  TU_EXPECT_ERROR(asm_params_get_double(&d, NULL, 0), ASM_E_INVALID_ARGUMENT,
                  "asm_params_get_double", NULL);
}

/* ---- log callback ----------------------------------------------------- */

typedef struct {
  int calls;
  int32_t level;
  char message[512];
} log_state;

static void record_log(int32_t level, const char *message, void *user_data) {
  log_state *s = (log_state *)user_data;
  s->calls++;
  s->level = level;
  assert_non_null(message);
  snprintf(s->message, sizeof s->message, "%s", message);
}

static void test_log_callback(void **state) {
  log_state s;
  asm_mesh *m = NULL;
  (void)state;
  memset(&s, 0, sizeof s);
  asm_set_log_callback(record_log, ASM_LOG_DEBUG, &s);
  TU_EXPECT_ERROR(asm_mesh_create_sphere(&m, 1, 0.0, NULL), ASM_E_INVALID_ARGUMENT, "radius",
                  NULL);
  /* The failure is logged at ASM_LOG_DEBUG with the same text. */
  assert_int_equal(s.calls, 1);
  assert_int_equal(s.level, ASM_LOG_DEBUG);
  assert_string_equal(s.message, asm_last_error());

  /* Below the installed level: not delivered. */
  memset(&s, 0, sizeof s);
  asm_set_log_callback(record_log, ASM_LOG_WARNING, &s);
  TU_EXPECT_ERROR(asm_mesh_create_sphere(&m, 1, 0.0, NULL), ASM_E_INVALID_ARGUMENT, "radius",
                  NULL);
  assert_int_equal(s.calls, 0);

  /* Removed: nothing more arrives. */
  memset(&s, 0, sizeof s);
  asm_set_log_callback(record_log, ASM_LOG_DEBUG, &s);
  asm_set_log_callback(NULL, ASM_LOG_DEBUG, NULL);
  TU_EXPECT_ERROR(asm_mesh_create_sphere(&m, 1, 0.0, NULL), ASM_E_INVALID_ARGUMENT, "radius",
                  NULL);
  m = tu_octahedron();
  asm_mesh_destroy(m);
  assert_int_equal(s.calls, 0);
}

static pthread_t g_main_thread;
static int g_wrong_thread;

static void thread_checking_log(int32_t level, const char *message, void *user_data) {
  (void)level;
  (void)message;
  if (!pthread_equal(pthread_self(), g_main_thread)) g_wrong_thread = 1;
  ++*(int *)user_data;
}

static void *fail_in_thread(void *arg) {
  asm_mesh *m = NULL;
  (void)arg;
  g_main_thread = pthread_self();
  (void)asm_mesh_create_sphere(&m, -1, 1.0, NULL);
  return NULL;
}

static void test_log_on_calling_thread(void **state) {
  /* The callback runs on the thread that called the library. */
  pthread_t th;
  int calls = 0;
  (void)state;
  g_wrong_thread = 0;
  asm_set_log_callback(thread_checking_log, ASM_LOG_DEBUG, &calls);
  assert_int_equal(pthread_create(&th, NULL, fail_in_thread, NULL), 0);
  assert_int_equal(pthread_join(th, NULL), 0);
  asm_set_log_callback(NULL, 0, NULL);
  assert_int_equal(calls, 1);
  assert_false(g_wrong_thread);
}

/* ---- distinct handles on distinct threads at once ---------------------- */

#define N_WORKERS 4
#define N_ROUNDS 20

typedef struct {
  int id;
  int failures; /* checks that went wrong in this thread */
} worker_state;

static void *worker(void *arg) {
  worker_state *w = (worker_state *)arg;
  int round;
  for (round = 0; round < N_ROUNDS; ++round) {
    asm_mesh *m = NULL, *c = NULL, *d = NULL;
    void *buf = NULL;
    size_t n = 0, size = 0;
    char bad[64], want[80];
    const double center[3] = {(double)w->id, 0.0, 0.0};
    if (asm_mesh_create_sphere(&m, 2, 1.0 + w->id, center) != ASM_OK) {
      w->failures++;
      continue;
    }
    if (asm_mesh_clone(&c, m) != ASM_OK || asm_mesh_field_add(c, "u", 2, 0) != ASM_OK)
      w->failures++;
    if (asm_mesh_encode(&buf, &size, c, NULL) != ASM_OK ||
        asm_mesh_decode(&d, buf, size, NULL) != ASM_OK ||
        asm_mesh_vertex_count(&n, d) != ASM_OK || n != 162)
      w->failures++;
    /* A failure whose message is specific to this thread and round. */
    snprintf(bad, sizeof bad, "bad name %d %d", w->id, round);
    snprintf(want, sizeof want, "'%s'", bad);
    if (asm_mesh_field_add(m, bad, 1, 0) != ASM_E_INVALID_ARGUMENT ||
        strstr(asm_last_error(), want) == NULL)
      w->failures++;
    asm_free(buf);
    asm_mesh_destroy(d);
    asm_mesh_destroy(c);
    asm_mesh_destroy(m);
  }
  return NULL;
}

static void test_distinct_handles_in_parallel(void **state) {
  pthread_t th[N_WORKERS];
  worker_state w[N_WORKERS];
  int i;
  (void)state;
  for (i = 0; i < N_WORKERS; ++i) {
    w[i].id = i;
    w[i].failures = 0;
    assert_int_equal(pthread_create(&th[i], NULL, worker, &w[i]), 0);
  }
  for (i = 0; i < N_WORKERS; ++i) assert_int_equal(pthread_join(th[i], NULL), 0);
  for (i = 0; i < N_WORKERS; ++i)
    if (w[i].failures) fail_msg("thread %d: %d checks failed", i, w[i].failures);
}

/* ---- versions, memory, destroy(NULL) ---------------------------------- */

static void test_versions(void **state) {
  char buf[64];
  (void)state;
  assert_int_equal(asm_version(), (uint32_t)ASM_VERSION);
  assert_int_equal(ASM_VERSION,
                   ASM_VERSION_MAJOR * 10000 + ASM_VERSION_MINOR * 100 + ASM_VERSION_PATCH);
  assert_non_null(asm_version_string());
  assert_string_equal(asm_version_string(), ASM_VERSION_STRING);
  snprintf(buf, sizeof buf, "%d.%d.%d", ASM_VERSION_MAJOR, ASM_VERSION_MINOR,
           ASM_VERSION_PATCH);
  assert_string_equal(asm_version_string(), buf);
}

static void test_free_and_destroy_null(void **state) {
  (void)state;
  asm_free(NULL);
  asm_mesh_destroy(NULL);
  asm_params_destroy(NULL);
  asm_series_destroy(NULL);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_status_strings),
      cmocka_unit_test(test_last_error_never_null),
      cmocka_unit_test(test_last_error_is_thread_local),
      cmocka_unit_test(test_success_keeps_last_error),
      cmocka_unit_test(test_message_names_function),
      cmocka_unit_test(test_log_callback),
      cmocka_unit_test(test_log_on_calling_thread),
      cmocka_unit_test(test_distinct_handles_in_parallel),
      cmocka_unit_test(test_versions),
      cmocka_unit_test(test_free_and_destroy_null),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
