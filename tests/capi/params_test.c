/*
 * c.params: the params object (create/clone/destroy), defaults for every
 * key, typed setters and getters, bounds, names and types.
 */
#include <math.h>

#include "test_util.h"

/* The documented defaults (asmesh.h; the paper's values). */
typedef struct {
  int32_t key;
  const char *name;
  int32_t type;
  double def;
} key_info;

static const key_info keys[] = {
    {ASM_PARAM_ALPHA, "alpha", ASM_PARAM_TYPE_DOUBLE, 0.2},
    {ASM_PARAM_MAX_LENGTH, "max_length", ASM_PARAM_TYPE_DOUBLE, 0.0},
    {ASM_PARAM_EPSILON, "epsilon", ASM_PARAM_TYPE_DOUBLE, 0.05},
    {ASM_PARAM_RELAX_STEP, "relax_step", ASM_PARAM_TYPE_DOUBLE, 0.25},
    {ASM_PARAM_GAP_COEFFICIENT, "gap_coefficient", ASM_PARAM_TYPE_DOUBLE, 0.0},
    {ASM_PARAM_MAX_PASSES, "max_passes", ASM_PARAM_TYPE_INT, 100},
    {ASM_PARAM_MAX_THREADS, "max_threads", ASM_PARAM_TYPE_INT, 0},
    {ASM_PARAM_MAX_VERTICES, "max_vertices", ASM_PARAM_TYPE_INT, 20000000},
    {ASM_PARAM_DRACO_BITS, "draco_bits", ASM_PARAM_TYPE_INT, 0},
    {ASM_PARAM_DRACO_SPEED, "draco_speed", ASM_PARAM_TYPE_INT, 5},
    {ASM_PARAM_PLY_ASCII, "ply_ascii", ASM_PARAM_TYPE_INT, 0},
    /* time stepping: measured defaults, docs/evolve.md */
    {ASM_PARAM_TIME_STEP_FACTOR, "time_step_factor", ASM_PARAM_TYPE_DOUBLE, 0.5},
    {ASM_PARAM_BEM_TOLERANCE, "bem_tolerance", ASM_PARAM_TYPE_DOUBLE, 1e-8},
    {ASM_PARAM_BEM_MAX_ITERATIONS, "bem_max_iterations", ASM_PARAM_TYPE_INT, 200},
    {ASM_PARAM_NORMAL_VELOCITY, "normal_velocity", ASM_PARAM_TYPE_INT, 1},
    {ASM_PARAM_FEATURES, "features", ASM_PARAM_TYPE_INT, 0},
    {ASM_PARAM_VALENCE_BAND, "valence_band", ASM_PARAM_TYPE_DOUBLE, 0.25},
};
#define N_KEYS (sizeof keys / sizeof keys[0])

static const int32_t unknown_keys[] = {0, ASM_PARAM_COUNT_, ASM_PARAM_COUNT_ + 1, -1, 999,
                                       INT32_MIN, INT32_MAX};
#define N_UNKNOWN (sizeof unknown_keys / sizeof unknown_keys[0])

static void check_defaults(const asm_params *p) {
  size_t i;
  for (i = 0; i < N_KEYS; ++i) {
    if (keys[i].type == ASM_PARAM_TYPE_DOUBLE) {
      double v = -1;
      TU_OK(asm_params_get_double(&v, p, keys[i].key));
      if (v != keys[i].def) fail_msg("%s = %g, expected %g", keys[i].name, v, keys[i].def);
    } else {
      int64_t v = -1;
      TU_OK(asm_params_get_int(&v, p, keys[i].key));
      if (v != (int64_t)keys[i].def)
        fail_msg("%s = %lld, expected %g", keys[i].name, (long long)v, keys[i].def);
    }
  }
}

static void test_every_key_is_listed(void **state) {
  /* The table above covers every key 1..ASM_PARAM_COUNT_-1. */
  (void)state;
  assert_int_equal(N_KEYS, ASM_PARAM_COUNT_ - 1);
}

static void test_create_defaults_destroy(void **state) {
  asm_params *p = NULL;
  (void)state;
  TU_OK(asm_params_create(&p));
  assert_non_null(p);
  check_defaults(p);
  asm_params_destroy(p);
  asm_params_destroy(NULL);
  TU_EXPECT_ERROR(asm_params_create(NULL), ASM_E_INVALID_ARGUMENT, "out", NULL);
}

static void test_null_params_means_defaults(void **state) {
  (void)state;
  check_defaults(NULL);
}

static void test_names_and_types(void **state) {
  size_t i, j;
  (void)state;
  for (i = 0; i < N_KEYS; ++i) {
    int32_t t = -1;
    const char *name = asm_param_name(keys[i].key);
    assert_non_null(name);
    assert_string_equal(name, keys[i].name);
    TU_OK(asm_param_type(&t, keys[i].key));
    assert_int_equal(t, keys[i].type);
    for (j = 0; j < i; ++j) assert_string_not_equal(name, asm_param_name(keys[j].key));
  }
  for (i = 0; i < N_UNKNOWN; ++i) {
    int32_t t = 1234;
    assert_null(asm_param_name(unknown_keys[i]));
    TU_EXPECT_ERROR(asm_param_type(&t, unknown_keys[i]), ASM_E_INVALID_ARGUMENT,
                    "unknown parameter", NULL);
    TU_EXPECT_NUMBER(unknown_keys[i]);
    assert_int_equal(t, 1234);
  }
  TU_EXPECT_ERROR(asm_param_type(NULL, ASM_PARAM_ALPHA), ASM_E_INVALID_ARGUMENT, "out", NULL);
}

static void test_bounds(void **state) {
  size_t i;
  double lo = 0, hi = 0;
  (void)state;
  for (i = 0; i < N_KEYS; ++i) {
    TU_OK(asm_params_bounds(&lo, &hi, keys[i].key));
    assert_true(lo <= keys[i].def && keys[i].def <= hi);
    assert_true(lo < hi);
    if (keys[i].type == ASM_PARAM_TYPE_INT) {
      assert_true(lo == floor(lo));
      assert_true(hi == floor(hi));
    }
  }
  TU_OK(asm_params_bounds(&lo, &hi, ASM_PARAM_ALPHA));
  assert_true(lo > 0.0 && hi >= 1.0);
  TU_OK(asm_params_bounds(&lo, &hi, ASM_PARAM_PLY_ASCII));
  assert_true(lo == 0.0 && hi == 1.0);
  TU_OK(asm_params_bounds(&lo, &hi, ASM_PARAM_DRACO_BITS));
  assert_true(lo == 0.0 && hi == 24.0);
  TU_OK(asm_params_bounds(&lo, &hi, ASM_PARAM_DRACO_SPEED));
  assert_true(lo == 0.0 && hi == 10.0);
  for (i = 0; i < N_UNKNOWN; ++i) {
    lo = hi = 77.0;
    TU_EXPECT_ERROR(asm_params_bounds(&lo, &hi, unknown_keys[i]), ASM_E_INVALID_ARGUMENT,
                    "unknown parameter", NULL);
    assert_true(lo == 77.0 && hi == 77.0);
  }
  TU_EXPECT_ERROR(asm_params_bounds(NULL, &hi, ASM_PARAM_ALPHA), ASM_E_INVALID_ARGUMENT,
                  "out_min", NULL);
  TU_EXPECT_ERROR(asm_params_bounds(&lo, NULL, ASM_PARAM_ALPHA), ASM_E_INVALID_ARGUMENT,
                  "out_max", NULL);
}

static void test_set_get(void **state) {
  asm_params *p = NULL;
  double d = 0, lo, hi;
  int64_t k = 0;
  size_t i;
  (void)state;
  TU_OK(asm_params_create(&p));
  TU_OK(asm_params_set_double(p, ASM_PARAM_ALPHA, 0.1));
  TU_OK(asm_params_get_double(&d, p, ASM_PARAM_ALPHA));
  assert_true(d == 0.1);
  TU_OK(asm_params_set_double(p, ASM_PARAM_EPSILON, 0.01));
  TU_OK(asm_params_get_double(&d, p, ASM_PARAM_EPSILON));
  assert_true(d == 0.01);
  TU_OK(asm_params_set_int(p, ASM_PARAM_MAX_PASSES, 7));
  TU_OK(asm_params_get_int(&k, p, ASM_PARAM_MAX_PASSES));
  assert_int_equal(k, 7);
  TU_OK(asm_params_set_int(p, ASM_PARAM_DRACO_BITS, 12));
  TU_OK(asm_params_get_int(&k, p, ASM_PARAM_DRACO_BITS));
  assert_int_equal(k, 12);
  /* The defaults (NULL) are not affected by an object's changes. */
  TU_OK(asm_params_get_double(&d, NULL, ASM_PARAM_ALPHA));
  assert_true(d == 0.2);

  /* Each key accepts both of its bounds exactly. */
  for (i = 0; i < N_KEYS; ++i) {
    TU_OK(asm_params_bounds(&lo, &hi, keys[i].key));
    if (keys[i].type == ASM_PARAM_TYPE_DOUBLE) {
      TU_OK(asm_params_set_double(p, keys[i].key, lo));
      TU_OK(asm_params_get_double(&d, p, keys[i].key));
      assert_true(d == lo);
      TU_OK(asm_params_set_double(p, keys[i].key, hi));
      TU_OK(asm_params_get_double(&d, p, keys[i].key));
      assert_true(d == hi);
    } else {
      TU_OK(asm_params_set_int(p, keys[i].key, (int64_t)lo));
      TU_OK(asm_params_get_int(&k, p, keys[i].key));
      assert_int_equal(k, (int64_t)lo);
      TU_OK(asm_params_set_int(p, keys[i].key, (int64_t)hi));
      TU_OK(asm_params_get_int(&k, p, keys[i].key));
      assert_int_equal(k, (int64_t)hi);
    }
  }
  asm_params_destroy(p);
}

static void test_type_mismatch_and_unknown(void **state) {
  asm_params *p = NULL;
  double d = 5.0;
  int64_t k = 5;
  size_t i;
  (void)state;
  TU_OK(asm_params_create(&p));
  TU_EXPECT_ERROR(asm_params_set_double(p, ASM_PARAM_MAX_PASSES, 10.0),
                  ASM_E_INVALID_ARGUMENT, "max_passes", "asm_params_set_int");
  TU_EXPECT_ERROR(asm_params_set_int(p, ASM_PARAM_ALPHA, 1), ASM_E_INVALID_ARGUMENT, "alpha",
                  "asm_params_set_double");
  TU_EXPECT_ERROR(asm_params_get_double(&d, p, ASM_PARAM_DRACO_BITS), ASM_E_INVALID_ARGUMENT,
                  "draco_bits", "asm_params_get_int");
  TU_EXPECT_ERROR(asm_params_get_int(&k, p, ASM_PARAM_EPSILON), ASM_E_INVALID_ARGUMENT,
                  "epsilon", "asm_params_get_double");
  TU_EXPECT_ERROR(asm_params_get_int(&k, NULL, ASM_PARAM_EPSILON), ASM_E_INVALID_ARGUMENT,
                  "epsilon", NULL);
  assert_true(d == 5.0);
  assert_int_equal(k, 5);
  for (i = 0; i < N_UNKNOWN; ++i) {
    TU_EXPECT_ERROR(asm_params_set_double(p, unknown_keys[i], 0.0), ASM_E_INVALID_ARGUMENT,
                    "unknown parameter", NULL);
    TU_EXPECT_ERROR(asm_params_set_int(p, unknown_keys[i], 0), ASM_E_INVALID_ARGUMENT,
                    "unknown parameter", NULL);
    TU_EXPECT_ERROR(asm_params_get_double(&d, p, unknown_keys[i]), ASM_E_INVALID_ARGUMENT,
                    "unknown parameter", NULL);
    TU_EXPECT_ERROR(asm_params_get_int(&k, NULL, unknown_keys[i]), ASM_E_INVALID_ARGUMENT,
                    "unknown parameter", NULL);
  }
  assert_true(d == 5.0);
  assert_int_equal(k, 5);
  check_defaults(p); /* nothing above changed the object */
  asm_params_destroy(p);
}

static void test_out_of_bounds_and_nan(void **state) {
  asm_params *p = NULL;
  (void)state;
  TU_OK(asm_params_create(&p));
  /* The message names the parameter and its bounds. */
  TU_EXPECT_ERROR(asm_params_set_double(p, ASM_PARAM_ALPHA, 5.0), ASM_E_INVALID_ARGUMENT,
                  "'alpha'", "bounds [0.001, 2]");
  TU_EXPECT_ERROR(asm_params_set_double(p, ASM_PARAM_ALPHA, 0.0), ASM_E_INVALID_ARGUMENT,
                  "'alpha'", "bounds");
  TU_EXPECT_ERROR(asm_params_set_double(p, ASM_PARAM_ALPHA, -0.2), ASM_E_INVALID_ARGUMENT,
                  "'alpha'", "bounds");
  TU_EXPECT_ERROR(asm_params_set_double(p, ASM_PARAM_RELAX_STEP, 0.75),
                  ASM_E_INVALID_ARGUMENT, "'relax_step'", "0.5]");
  TU_EXPECT_ERROR(asm_params_set_double(p, ASM_PARAM_EPSILON, NAN), ASM_E_INVALID_ARGUMENT,
                  "'epsilon'", "bounds");
  TU_EXPECT_ERROR(asm_params_set_double(p, ASM_PARAM_EPSILON, INFINITY),
                  ASM_E_INVALID_ARGUMENT, "'epsilon'", "bounds");
  TU_EXPECT_ERROR(asm_params_set_double(p, ASM_PARAM_MAX_LENGTH, -INFINITY),
                  ASM_E_INVALID_ARGUMENT, "'max_length'", "bounds");
  TU_EXPECT_ERROR(asm_params_set_double(p, ASM_PARAM_GAP_COEFFICIENT, -1e-300),
                  ASM_E_INVALID_ARGUMENT, "'gap_coefficient'", "bounds");
  TU_EXPECT_ERROR(asm_params_set_int(p, ASM_PARAM_MAX_PASSES, 0), ASM_E_INVALID_ARGUMENT,
                  "'max_passes'", "[1, 1000000]");
  TU_EXPECT_ERROR(asm_params_set_int(p, ASM_PARAM_MAX_THREADS, -1), ASM_E_INVALID_ARGUMENT,
                  "'max_threads'", "bounds");
  TU_EXPECT_ERROR(asm_params_set_int(p, ASM_PARAM_MAX_VERTICES, 3), ASM_E_INVALID_ARGUMENT,
                  "'max_vertices'", "bounds");
  TU_EXPECT_ERROR(asm_params_set_int(p, ASM_PARAM_MAX_VERTICES, INT64_MAX),
                  ASM_E_INVALID_ARGUMENT, "'max_vertices'", "bounds");
  TU_EXPECT_ERROR(asm_params_set_int(p, ASM_PARAM_MAX_VERTICES, INT64_MIN),
                  ASM_E_INVALID_ARGUMENT, "'max_vertices'", "bounds");
  /* A large value that is exact neither in double nor near the bound:
   * 2^53 + 1 must not round into the bounds. */
  TU_EXPECT_ERROR(asm_params_set_int(p, ASM_PARAM_MAX_PASSES, 9007199254740993LL),
                  ASM_E_INVALID_ARGUMENT, "'max_passes'", NULL);
  TU_EXPECT_ERROR(asm_params_set_int(p, ASM_PARAM_PLY_ASCII, 2), ASM_E_INVALID_ARGUMENT,
                  "'ply_ascii'", "[0, 1]");
  TU_EXPECT_ERROR(asm_params_set_int(p, ASM_PARAM_DRACO_SPEED, 11), ASM_E_INVALID_ARGUMENT,
                  "'draco_speed'", "[0, 10]");
  TU_EXPECT_ERROR(asm_params_set_int(p, ASM_PARAM_DRACO_BITS, 25), ASM_E_INVALID_ARGUMENT,
                  "'draco_bits'", "24");
  /* draco_bits 1..7 are inside [0, 24] but not allowed (0 or 8..24). */
  TU_EXPECT_ERROR(asm_params_set_int(p, ASM_PARAM_DRACO_BITS, 5), ASM_E_INVALID_ARGUMENT,
                  "draco_bits", "8");
  TU_EXPECT_ERROR(asm_params_set_int(p, ASM_PARAM_DRACO_BITS, 7), ASM_E_INVALID_ARGUMENT,
                  "draco_bits", NULL);
  TU_OK(asm_params_set_int(p, ASM_PARAM_DRACO_BITS, 8));
  TU_OK(asm_params_set_int(p, ASM_PARAM_DRACO_BITS, 0));
  /* Every failure above left the object as it was. */
  check_defaults(p);
  TU_EXPECT_ERROR(asm_params_set_double(NULL, ASM_PARAM_ALPHA, 0.3), ASM_E_INVALID_ARGUMENT,
                  "params", NULL);
  TU_EXPECT_ERROR(asm_params_set_int(NULL, ASM_PARAM_MAX_PASSES, 3), ASM_E_INVALID_ARGUMENT,
                  "params", NULL);
  TU_EXPECT_ERROR(asm_params_get_double(NULL, p, ASM_PARAM_ALPHA), ASM_E_INVALID_ARGUMENT,
                  "out", NULL);
  TU_EXPECT_ERROR(asm_params_get_int(NULL, p, ASM_PARAM_MAX_PASSES), ASM_E_INVALID_ARGUMENT,
                  "out", NULL);
  asm_params_destroy(p);
}

static void test_clone(void **state) {
  asm_params *p = NULL, *q = NULL;
  double d = 0;
  int64_t k = 0;
  (void)state;
  TU_OK(asm_params_create(&p));
  TU_OK(asm_params_set_double(p, ASM_PARAM_ALPHA, 0.3));
  TU_OK(asm_params_set_int(p, ASM_PARAM_MAX_THREADS, 2));
  TU_OK(asm_params_clone(&q, p));
  assert_non_null(q);
  assert_ptr_not_equal(p, q);
  TU_OK(asm_params_get_double(&d, q, ASM_PARAM_ALPHA));
  assert_true(d == 0.3);
  TU_OK(asm_params_get_int(&k, q, ASM_PARAM_MAX_THREADS));
  assert_int_equal(k, 2);
  /* Independent copies. */
  TU_OK(asm_params_set_double(q, ASM_PARAM_ALPHA, 0.4));
  TU_OK(asm_params_get_double(&d, p, ASM_PARAM_ALPHA));
  assert_true(d == 0.3);
  asm_params_destroy(p);
  TU_OK(asm_params_get_double(&d, q, ASM_PARAM_ALPHA));
  assert_true(d == 0.4);
  asm_params_destroy(q);

  q = (asm_params *)TU_POISON;
  TU_EXPECT_ERROR(asm_params_clone(&q, NULL), ASM_E_INVALID_ARGUMENT, "params", NULL);
  assert_null(q);
  TU_EXPECT_ERROR(asm_params_clone(NULL, NULL), ASM_E_INVALID_ARGUMENT, "out", NULL);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_every_key_is_listed),
      cmocka_unit_test(test_create_defaults_destroy),
      cmocka_unit_test(test_null_params_means_defaults),
      cmocka_unit_test(test_names_and_types),
      cmocka_unit_test(test_bounds),
      cmocka_unit_test(test_set_get),
      cmocka_unit_test(test_type_mismatch_and_unknown),
      cmocka_unit_test(test_out_of_bounds_and_nan),
      cmocka_unit_test(test_clone),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
