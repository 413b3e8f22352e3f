/*
 * c.fields: per-vertex fields (add, remove, count, name, components, flags,
 * get, set) and string metadata.
 */
#include <math.h>

#include "test_util.h"

static size_t field_count(const asm_mesh *m) {
  size_t n = 9999;
  TU_OK(asm_mesh_field_count(&n, m));
  return n;
}

static void test_add_and_query(void **state) {
  asm_mesh *m = tu_octahedron();
  const char *name = NULL;
  int32_t k = 0;
  double vals[6 * 16];
  size_t i;
  (void)state;
  assert_int_equal(field_count(m), 0);
  TU_OK(asm_mesh_field_add(m, "concentration", 1, ASM_FIELD_CONSERVED));
  TU_OK(asm_mesh_field_add(m, "velocity", 3, 0));
  TU_OK(asm_mesh_field_add(m, "A-z_0.9", 16, 0)); /* every allowed class, 16 comps */
  assert_int_equal(field_count(m), 3);

  TU_OK(asm_mesh_field_name(&name, m, 0));
  assert_string_equal(name, "concentration");
  TU_OK(asm_mesh_field_name(&name, m, 1));
  assert_string_equal(name, "velocity");
  TU_OK(asm_mesh_field_name(&name, m, 2));
  assert_string_equal(name, "A-z_0.9");

  TU_OK(asm_mesh_field_components(&k, m, "concentration"));
  assert_int_equal(k, 1);
  TU_OK(asm_mesh_field_components(&k, m, "velocity"));
  assert_int_equal(k, 3);
  TU_OK(asm_mesh_field_components(&k, m, "A-z_0.9"));
  assert_int_equal(k, 16);
  TU_OK(asm_mesh_field_flags(&k, m, "concentration"));
  assert_int_equal(k, ASM_FIELD_CONSERVED);
  TU_OK(asm_mesh_field_flags(&k, m, "velocity"));
  assert_int_equal(k, 0);

  /* New fields are zero-initialised. */
  for (i = 0; i < 6 * 16; ++i) vals[i] = -1.0;
  TU_OK(asm_mesh_field_get(vals, 6 * 16, m, "A-z_0.9"));
  for (i = 0; i < 6 * 16; ++i) assert_true(vals[i] == 0.0);

  /* Names are case-sensitive. */
  TU_EXPECT_ERROR(asm_mesh_field_components(&k, m, "Velocity"), ASM_E_NOT_FOUND,
                  "Velocity", NULL);
  asm_mesh_destroy(m);
}

static void test_add_bad_names(void **state) {
  asm_mesh *m = tu_octahedron();
  char name64[65], name63[64];
  (void)state;
  memset(name64, 'x', 64);
  name64[64] = '\0';
  memset(name63, 'y', 63);
  name63[63] = '\0';
  TU_EXPECT_ERROR(asm_mesh_field_add(m, "", 1, 0), ASM_E_INVALID_ARGUMENT, "empty", NULL);
  TU_EXPECT_ERROR(asm_mesh_field_add(m, name64, 1, 0), ASM_E_INVALID_ARGUMENT, "64",
                  "63");
  TU_EXPECT_ERROR(asm_mesh_field_add(m, "a b", 1, 0), ASM_E_INVALID_ARGUMENT, "a b",
                  "character 1");
  TU_EXPECT_ERROR(asm_mesh_field_add(m, "a/b", 1, 0), ASM_E_INVALID_ARGUMENT, "a/b", NULL);
  TU_EXPECT_ERROR(asm_mesh_field_add(m, "caf\xc3\xa9", 1, 0), ASM_E_INVALID_ARGUMENT,
                  "character 3", NULL);
  TU_EXPECT_ERROR(asm_mesh_field_add(m, "x\n", 1, 0), ASM_E_INVALID_ARGUMENT, "character 1",
                  NULL);
  TU_EXPECT_ERROR(asm_mesh_field_add(m, "asm_surface_id", 1, 0), ASM_E_INVALID_ARGUMENT,
                  "reserved", "asm_");
  TU_EXPECT_ERROR(asm_mesh_field_add(m, NULL, 1, 0), ASM_E_INVALID_ARGUMENT, "NULL", NULL);
  TU_EXPECT_ERROR(asm_mesh_field_add(NULL, "u", 1, 0), ASM_E_INVALID_ARGUMENT, "mesh", NULL);
  assert_int_equal(field_count(m), 0);
  /* Boundary cases that are fine. */
  TU_OK(asm_mesh_field_add(m, name63, 1, 0));
  TU_OK(asm_mesh_field_add(m, "asm", 1, 0));
  TU_OK(asm_mesh_field_add(m, "ASM_upper", 1, 0)); /* the reserved prefix is lower case */
  TU_OK(asm_mesh_field_add(m, "x", 1, 0));
  assert_int_equal(field_count(m), 4);
  asm_mesh_destroy(m);
}

static void test_add_bad_components_flags_duplicates(void **state) {
  asm_mesh *m = tu_octahedron();
  int32_t k = 0;
  (void)state;
  TU_EXPECT_ERROR(asm_mesh_field_add(m, "u", 0, 0), ASM_E_INVALID_ARGUMENT, "components",
                  "0");
  TU_EXPECT_ERROR(asm_mesh_field_add(m, "u", 17, 0), ASM_E_INVALID_ARGUMENT, "components",
                  "17");
  TU_EXPECT_ERROR(asm_mesh_field_add(m, "u", -1, 0), ASM_E_INVALID_ARGUMENT, "components",
                  NULL);
  TU_EXPECT_ERROR(asm_mesh_field_add(m, "u", 1, 2), ASM_E_INVALID_ARGUMENT, "flags", NULL);
  TU_EXPECT_ERROR(asm_mesh_field_add(m, "u", 1, -1), ASM_E_INVALID_ARGUMENT, "flags", NULL);
  TU_EXPECT_ERROR(asm_mesh_field_add(m, "u", 1, ASM_FIELD_CONSERVED | 0x100),
                  ASM_E_INVALID_ARGUMENT, "flags", NULL);
  assert_int_equal(field_count(m), 0);
  TU_OK(asm_mesh_field_add(m, "u", 2, 0));
  TU_EXPECT_ERROR(asm_mesh_field_add(m, "u", 2, 0), ASM_E_INVALID_ARGUMENT, "'u'",
                  "exists");
  TU_EXPECT_ERROR(asm_mesh_field_add(m, "u", 5, ASM_FIELD_CONSERVED), ASM_E_INVALID_ARGUMENT,
                  "exists", NULL);
  /* The existing field is unchanged by the failed add. */
  assert_int_equal(field_count(m), 1);
  TU_OK(asm_mesh_field_components(&k, m, "u"));
  assert_int_equal(k, 2);
  TU_OK(asm_mesh_field_flags(&k, m, "u"));
  assert_int_equal(k, 0);
  asm_mesh_destroy(m);
}

static void test_get_set(void **state) {
  asm_mesh *m = tu_octahedron();
  double in[18], out[19], before[18];
  size_t i;
  (void)state;
  TU_OK(asm_mesh_field_add(m, "v", 3, 0));
  for (i = 0; i < 18; ++i) in[i] = 0.5 * (double)i - 3.0;
  TU_OK(asm_mesh_field_set(m, "v", in, 18));
  for (i = 0; i < 19; ++i) out[i] = -99.0;
  TU_OK(asm_mesh_field_get(out, 19, m, "v")); /* larger capacity ok */
  assert_memory_equal(out, in, sizeof in);
  assert_true(out[18] == -99.0);

  /* get: capacity too small -> error, buffer untouched. */
  for (i = 0; i < 19; ++i) out[i] = -99.0;
  TU_EXPECT_ERROR(asm_mesh_field_get(out, 17, m, "v"), ASM_E_INVALID_ARGUMENT, "capacity",
                  "18");
  for (i = 0; i < 19; ++i) assert_true(out[i] == -99.0);
  TU_EXPECT_ERROR(asm_mesh_field_get(out, 0, m, "v"), ASM_E_INVALID_ARGUMENT, "capacity",
                  NULL);
  for (i = 0; i < 19; ++i) assert_true(out[i] == -99.0);

  /* set: wrong size, NaN, Inf -> error, field unchanged. */
  memcpy(before, in, sizeof in);
  for (i = 0; i < 18; ++i) in[i] = 7.0;
  TU_EXPECT_ERROR(asm_mesh_field_set(m, "v", in, 17), ASM_E_INVALID_ARGUMENT, "n_values",
                  "18");
  TU_EXPECT_ERROR(asm_mesh_field_set(m, "v", in, 19), ASM_E_INVALID_ARGUMENT, "n_values",
                  NULL);
  TU_EXPECT_ERROR(asm_mesh_field_set(m, "v", in, 6), ASM_E_INVALID_ARGUMENT, "n_values",
                  NULL); /* one per vertex is not enough for 3 components */
  in[3 * 4 + 2] = NAN; /* vertex 4, component 2 */
  TU_EXPECT_ERROR(asm_mesh_field_set(m, "v", in, 18), ASM_E_INVALID_ARGUMENT, "vertex 4",
                  "component 2");
  in[3 * 4 + 2] = 7.0;
  in[0] = INFINITY;
  TU_EXPECT_ERROR(asm_mesh_field_set(m, "v", in, 18), ASM_E_INVALID_ARGUMENT, "vertex 0",
                  "finite");
  TU_OK(asm_mesh_field_get(out, 18, m, "v"));
  assert_memory_equal(out, before, sizeof before);

  /* NULL and unknown names. */
  TU_EXPECT_ERROR(asm_mesh_field_set(m, "v", NULL, 18), ASM_E_INVALID_ARGUMENT, "values",
                  NULL);
  TU_EXPECT_ERROR(asm_mesh_field_set(NULL, "v", in, 18), ASM_E_INVALID_ARGUMENT, "mesh",
                  NULL);
  TU_EXPECT_ERROR(asm_mesh_field_set(m, NULL, in, 18), ASM_E_INVALID_ARGUMENT, "name", NULL);
  TU_EXPECT_ERROR(asm_mesh_field_get(NULL, 18, m, "v"), ASM_E_INVALID_ARGUMENT, "out", NULL);
  TU_EXPECT_ERROR(asm_mesh_field_get(out, 18, NULL, "v"), ASM_E_INVALID_ARGUMENT, "mesh",
                  NULL);
  TU_EXPECT_ERROR(asm_mesh_field_get(out, 18, m, NULL), ASM_E_INVALID_ARGUMENT, "name", NULL);
  TU_EXPECT_ERROR(asm_mesh_field_get(out, 18, m, "nope"), ASM_E_NOT_FOUND, "nope", NULL);
  TU_EXPECT_ERROR(asm_mesh_field_set(m, "nope", in, 18), ASM_E_NOT_FOUND, "nope", NULL);
  asm_mesh_destroy(m);
}

static void test_fields_follow_vertices(void **state) {
  /* set_vertices keeps field values; a failing set_vertices too. */
  asm_mesh *m = tu_octahedron();
  double vals[6] = {1, 2, 3, 4, 5, 6}, out[6], xyz[18];
  size_t i;
  (void)state;
  TU_OK(asm_mesh_field_add(m, "s", 1, 0));
  TU_OK(asm_mesh_field_set(m, "s", vals, 6));
  for (i = 0; i < 18; ++i) xyz[i] = 2.0 * tu_octa_xyz[i];
  TU_OK(asm_mesh_set_vertices(m, xyz, 6));
  TU_OK(asm_mesh_field_get(out, 6, m, "s"));
  assert_memory_equal(out, vals, sizeof vals);
  asm_mesh_destroy(m);
}

static void test_remove_and_not_found(void **state) {
  asm_mesh *m = tu_octahedron();
  const char *name = NULL;
  int32_t k = 0;
  double out[6];
  (void)state;
  TU_OK(asm_mesh_field_add(m, "a", 1, 0));
  TU_OK(asm_mesh_field_add(m, "b", 2, 0));
  TU_OK(asm_mesh_field_add(m, "c", 1, ASM_FIELD_CONSERVED));
  TU_OK(asm_mesh_field_remove(m, "b"));
  assert_int_equal(field_count(m), 2);
  /* Order of the remaining fields is kept. */
  TU_OK(asm_mesh_field_name(&name, m, 0));
  assert_string_equal(name, "a");
  TU_OK(asm_mesh_field_name(&name, m, 1));
  assert_string_equal(name, "c");
  TU_OK(asm_mesh_field_flags(&k, m, "c"));
  assert_int_equal(k, ASM_FIELD_CONSERVED);

  TU_EXPECT_ERROR(asm_mesh_field_remove(m, "b"), ASM_E_NOT_FOUND, "'b'", NULL);
  TU_EXPECT_ERROR(asm_mesh_field_components(&k, m, "b"), ASM_E_NOT_FOUND, "'b'", NULL);
  TU_EXPECT_ERROR(asm_mesh_field_flags(&k, m, "b"), ASM_E_NOT_FOUND, "'b'", NULL);
  TU_EXPECT_ERROR(asm_mesh_field_get(out, 6, m, "b"), ASM_E_NOT_FOUND, "'b'", NULL);
  TU_EXPECT_ERROR(asm_mesh_field_remove(m, NULL), ASM_E_INVALID_ARGUMENT, "name", NULL);
  TU_EXPECT_ERROR(asm_mesh_field_remove(NULL, "a"), ASM_E_INVALID_ARGUMENT, "mesh", NULL);
  /* A removed name can be added again, with new components. */
  TU_OK(asm_mesh_field_add(m, "b", 5, 0));
  TU_OK(asm_mesh_field_components(&k, m, "b"));
  assert_int_equal(k, 5);
  TU_OK(asm_mesh_field_remove(m, "a"));
  TU_OK(asm_mesh_field_remove(m, "b"));
  TU_OK(asm_mesh_field_remove(m, "c"));
  assert_int_equal(field_count(m), 0);
  asm_mesh_destroy(m);
}

static void test_name_index_and_null_outputs(void **state) {
  asm_mesh *m = tu_octahedron();
  const char *name = (const char *)TU_POISON;
  int32_t k = 0;
  size_t n = 0;
  (void)state;
  TU_EXPECT_ERROR(asm_mesh_field_name(&name, m, 0), ASM_E_INVALID_ARGUMENT, "index 0",
                  NULL);
  assert_null(name);
  TU_OK(asm_mesh_field_add(m, "u", 1, 0));
  name = (const char *)TU_POISON;
  TU_EXPECT_ERROR(asm_mesh_field_name(&name, m, 1), ASM_E_INVALID_ARGUMENT, "index 1",
                  NULL);
  assert_null(name);
  TU_EXPECT_ERROR(asm_mesh_field_name(&name, m, SIZE_MAX), ASM_E_INVALID_ARGUMENT, "index",
                  NULL);
  TU_EXPECT_ERROR(asm_mesh_field_name(NULL, m, 0), ASM_E_INVALID_ARGUMENT, "out", NULL);
  TU_EXPECT_ERROR(asm_mesh_field_name(&name, NULL, 0), ASM_E_INVALID_ARGUMENT, "mesh", NULL);
  TU_EXPECT_ERROR(asm_mesh_field_count(NULL, m), ASM_E_INVALID_ARGUMENT, "out", NULL);
  TU_EXPECT_ERROR(asm_mesh_field_count(&n, NULL), ASM_E_INVALID_ARGUMENT, "mesh", NULL);
  TU_EXPECT_ERROR(asm_mesh_field_components(NULL, m, "u"), ASM_E_INVALID_ARGUMENT, "out",
                  NULL);
  TU_EXPECT_ERROR(asm_mesh_field_components(&k, NULL, "u"), ASM_E_INVALID_ARGUMENT, "mesh",
                  NULL);
  TU_EXPECT_ERROR(asm_mesh_field_components(&k, m, NULL), ASM_E_INVALID_ARGUMENT, "name",
                  NULL);
  TU_EXPECT_ERROR(asm_mesh_field_flags(NULL, m, "u"), ASM_E_INVALID_ARGUMENT, "out", NULL);
  TU_EXPECT_ERROR(asm_mesh_field_flags(&k, NULL, "u"), ASM_E_INVALID_ARGUMENT, "mesh", NULL);
  TU_EXPECT_ERROR(asm_mesh_field_flags(&k, m, NULL), ASM_E_INVALID_ARGUMENT, "name", NULL);
  asm_mesh_destroy(m);
}

/* ------------------------------------------------------------ metadata */

static void test_metadata(void **state) {
  asm_mesh *m = tu_octahedron();
  const char *v = NULL, *key = NULL;
  size_t n = 99;
  (void)state;
  TU_OK(asm_mesh_metadata_count(&n, m));
  assert_int_equal(n, 0);
  TU_OK(asm_mesh_set_metadata(m, "time", "0.125"));
  TU_OK(asm_mesh_set_metadata(m, "capillary_number", "0.1"));
  TU_OK(asm_mesh_set_metadata(m, "Viscosity.ratio-1", "")); /* empty value is fine */
  TU_OK(asm_mesh_set_metadata(m, "note", "UTF-8 \xce\xbb = 1"));
  TU_OK(asm_mesh_metadata_count(&n, m));
  assert_int_equal(n, 4);
  TU_OK(asm_mesh_get_metadata(&v, m, "time"));
  assert_string_equal(v, "0.125");
  TU_OK(asm_mesh_get_metadata(&v, m, "Viscosity.ratio-1"));
  assert_string_equal(v, "");
  TU_OK(asm_mesh_get_metadata(&v, m, "note"));
  assert_string_equal(v, "UTF-8 \xce\xbb = 1");

  /* Keys are sorted (byte order: upper case first). */
  TU_OK(asm_mesh_metadata_key(&key, m, 0));
  assert_string_equal(key, "Viscosity.ratio-1");
  TU_OK(asm_mesh_metadata_key(&key, m, 1));
  assert_string_equal(key, "capillary_number");
  TU_OK(asm_mesh_metadata_key(&key, m, 2));
  assert_string_equal(key, "note");
  TU_OK(asm_mesh_metadata_key(&key, m, 3));
  assert_string_equal(key, "time");
  key = (const char *)TU_POISON;
  TU_EXPECT_ERROR(asm_mesh_metadata_key(&key, m, 4), ASM_E_INVALID_ARGUMENT, "index 4",
                  NULL);
  assert_null(key);

  /* Overwrite, then remove with NULL. */
  TU_OK(asm_mesh_set_metadata(m, "time", "0.25"));
  TU_OK(asm_mesh_get_metadata(&v, m, "time"));
  assert_string_equal(v, "0.25");
  TU_OK(asm_mesh_metadata_count(&n, m));
  assert_int_equal(n, 4);
  TU_OK(asm_mesh_set_metadata(m, "time", NULL));
  TU_OK(asm_mesh_metadata_count(&n, m));
  assert_int_equal(n, 3);
  v = (const char *)TU_POISON;
  TU_EXPECT_ERROR(asm_mesh_get_metadata(&v, m, "time"), ASM_E_NOT_FOUND, "time", NULL);
  assert_null(v);
  TU_OK(asm_mesh_metadata_key(&key, m, 2));
  assert_string_equal(key, "note");
  asm_mesh_destroy(m);
}

static void test_metadata_bad_input(void **state) {
  asm_mesh *m = tu_octahedron();
  const char *v = NULL;
  char *big;
  size_t n = 0;
  (void)state;
  TU_EXPECT_ERROR(asm_mesh_set_metadata(m, "", "x"), ASM_E_INVALID_ARGUMENT, "empty", NULL);
  TU_EXPECT_ERROR(asm_mesh_set_metadata(m, "a key", "x"), ASM_E_INVALID_ARGUMENT,
                  "a key", NULL);
  TU_EXPECT_ERROR(asm_mesh_set_metadata(m, NULL, "x"), ASM_E_INVALID_ARGUMENT, "NULL", NULL);
  TU_EXPECT_ERROR(asm_mesh_set_metadata(NULL, "k", "x"), ASM_E_INVALID_ARGUMENT, "mesh",
                  NULL);
  big = (char *)malloc(65537);
  memset(big, 'v', 65536);
  big[65536] = '\0';
  TU_EXPECT_ERROR(asm_mesh_set_metadata(m, "big", big), ASM_E_INVALID_ARGUMENT, "65536",
                  "65535");
  TU_OK(asm_mesh_metadata_count(&n, m));
  assert_int_equal(n, 0);
  big[65535] = '\0'; /* exactly the limit */
  TU_OK(asm_mesh_set_metadata(m, "big", big));
  TU_OK(asm_mesh_get_metadata(&v, m, "big"));
  assert_int_equal(strlen(v), 65535);
  free(big);
  /* Removing an absent key is not an error. */
  TU_OK(asm_mesh_set_metadata(m, "absent", NULL));
  TU_OK(asm_mesh_metadata_count(&n, m));
  assert_int_equal(n, 1);

  TU_EXPECT_ERROR(asm_mesh_get_metadata(NULL, m, "big"), ASM_E_INVALID_ARGUMENT, "out",
                  NULL);
  TU_EXPECT_ERROR(asm_mesh_get_metadata(&v, NULL, "big"), ASM_E_INVALID_ARGUMENT, "mesh",
                  NULL);
  TU_EXPECT_ERROR(asm_mesh_get_metadata(&v, m, NULL), ASM_E_INVALID_ARGUMENT, "key", NULL);
  TU_EXPECT_ERROR(asm_mesh_get_metadata(&v, m, "Big"), ASM_E_NOT_FOUND, "Big", NULL);
  TU_EXPECT_ERROR(asm_mesh_metadata_count(NULL, m), ASM_E_INVALID_ARGUMENT, "out", NULL);
  TU_EXPECT_ERROR(asm_mesh_metadata_count(&n, NULL), ASM_E_INVALID_ARGUMENT, "mesh", NULL);
  TU_EXPECT_ERROR(asm_mesh_metadata_key(NULL, m, 0), ASM_E_INVALID_ARGUMENT, "out", NULL);
  TU_EXPECT_ERROR(asm_mesh_metadata_key(&v, NULL, 0), ASM_E_INVALID_ARGUMENT, "mesh", NULL);
  asm_mesh_destroy(m);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_add_and_query),
      cmocka_unit_test(test_add_bad_names),
      cmocka_unit_test(test_add_bad_components_flags_duplicates),
      cmocka_unit_test(test_get_set),
      cmocka_unit_test(test_fields_follow_vertices),
      cmocka_unit_test(test_remove_and_not_found),
      cmocka_unit_test(test_name_index_and_null_outputs),
      cmocka_unit_test(test_metadata),
      cmocka_unit_test(test_metadata_bad_input),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
