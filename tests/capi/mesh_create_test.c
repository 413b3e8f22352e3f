/*
 * c.mesh_create: asm_mesh_create's input validation. Every rejected input
 * must give the right status, a message naming the offending element, a
 * NULL *out, and leave the caller's arrays untouched.
 */
#include <math.h>

#include "test_util.h"

/* Calls asm_mesh_create on copies-checked arrays and checks the contract
 * for failures: status, *out == NULL, arrays unchanged, message parts. */
static void expect_create_fails_(const char *file, int line, const double *xyz,
                                 size_t nv, const int32_t *tri, size_t nt,
                                 asm_status want, const char *part1,
                                 const char *part2) {
  asm_mesh *out = (asm_mesh *)TU_POISON;
  const size_t xyz_bytes = xyz ? 3 * nv * sizeof(double) : 0;
  const size_t tri_bytes = tri ? 3 * nt * sizeof(int32_t) : 0;
  void *xyz_copy = xyz ? tu_dup(xyz, xyz_bytes) : NULL;
  void *tri_copy = tri ? tu_dup(tri, tri_bytes) : NULL;
  const asm_status st = asm_mesh_create(&out, xyz, nv, tri, nt);
  if (st == ASM_OK) asm_mesh_destroy(out);
  tu_expect_error_(file, line, st, want, part1, part2, (const char *)NULL);
  if (out != NULL) fail_msg("%s:%d: *out is not NULL after a failure", file, line);
  /* memcmp, not ==: NaN coordinates must compare equal bit for bit. */
  if (xyz && memcmp(xyz, xyz_copy, xyz_bytes) != 0)
    fail_msg("%s:%d: the xyz array was modified", file, line);
  if (tri && memcmp(tri, tri_copy, tri_bytes) != 0)
    fail_msg("%s:%d: the triangle array was modified", file, line);
  free(xyz_copy);
  free(tri_copy);
}
#define EXPECT_CREATE_FAILS(xyz, nv, tri, nt, want, p1, p2) \
  expect_create_fails_(__FILE__, __LINE__, xyz, nv, tri, nt, want, p1, p2)

/* Writable copies of the octahedron. */
typedef struct {
  double xyz[3 * 8];
  int32_t tri[3 * 10];
} octa_buf;

static void octa_copy(octa_buf *b) {
  memcpy(b->xyz, tu_octa_xyz, sizeof tu_octa_xyz);
  memcpy(b->tri, tu_octa_tri, sizeof tu_octa_tri);
}

/* ---------------------------------------------------------------------- */

static void test_valid_octahedron(void **state) {
  asm_mesh *m = NULL;
  size_t n = 0;
  double v = 0;
  (void)state;
  TU_OK(asm_mesh_create(&m, tu_octa_xyz, 6, tu_octa_tri, 8));
  assert_non_null(m);
  TU_OK(asm_mesh_vertex_count(&n, m));
  assert_int_equal(n, 6);
  TU_OK(asm_mesh_triangle_count(&n, m));
  assert_int_equal(n, 8);
  TU_OK(asm_mesh_surface_count(&n, m));
  assert_int_equal(n, 1);
  TU_OK(asm_mesh_volume(&v, m, 0));
  assert_true(fabs(v - 4.0 / 3.0) < 1e-14);
  asm_mesh_destroy(m);

  TU_OK(asm_mesh_create(&m, tu_tet_xyz, 4, tu_tet_tri, 4));
  TU_OK(asm_mesh_volume(&v, m, ASM_ALL_SURFACES));
  assert_true(fabs(v - 1.0 / 6.0) < 1e-15);
  asm_mesh_destroy(m);
}

static void test_arrays_are_copied(void **state) {
  octa_buf b;
  asm_mesh *m = NULL;
  double got[18];
  int32_t tri[24];
  (void)state;
  octa_copy(&b);
  TU_OK(asm_mesh_create(&m, b.xyz, 6, b.tri, 8));
  /* The caller's arrays may be reused at once. */
  memset(b.xyz, 0, sizeof b.xyz);
  memset(b.tri, 0, sizeof b.tri);
  TU_OK(asm_mesh_get_vertices(got, 6, m));
  TU_OK(asm_mesh_get_triangles(tri, 8, m));
  assert_memory_equal(got, tu_octa_xyz, sizeof tu_octa_xyz);
  assert_memory_equal(tri, tu_octa_tri, sizeof tu_octa_tri);
  asm_mesh_destroy(m);
}

static void test_null_pointers(void **state) {
  asm_mesh *out = (asm_mesh *)TU_POISON;
  (void)state;
  TU_EXPECT_ERROR(asm_mesh_create(NULL, tu_octa_xyz, 6, tu_octa_tri, 8),
                  ASM_E_INVALID_ARGUMENT, "out", "NULL");
  EXPECT_CREATE_FAILS(NULL, 6, tu_octa_tri, 8, ASM_E_INVALID_ARGUMENT, "xyz", "NULL");
  EXPECT_CREATE_FAILS(tu_octa_xyz, 6, NULL, 8, ASM_E_INVALID_ARGUMENT, "triangles",
                      "NULL");
  /* Both NULL with zero counts is still an error (and names xyz first). */
  TU_EXPECT_ERROR(asm_mesh_create(&out, NULL, 0, NULL, 0), ASM_E_INVALID_ARGUMENT,
                  "xyz");
  assert_null(out);
}

static void test_empty_input(void **state) {
  (void)state;
  EXPECT_CREATE_FAILS(tu_octa_xyz, 0, tu_octa_tri, 8, ASM_E_INVALID_MESH, "no vertices",
                      NULL);
  EXPECT_CREATE_FAILS(tu_octa_xyz, 6, tu_octa_tri, 0, ASM_E_INVALID_MESH, "no triangles",
                      NULL);
  EXPECT_CREATE_FAILS(tu_octa_xyz, 0, tu_octa_tri, 0, ASM_E_INVALID_MESH, "no ", NULL);
  /* Too small to be closed: 3 vertices / 3 triangles. */
  EXPECT_CREATE_FAILS(tu_octa_xyz, 3, tu_octa_tri, 1, ASM_E_INVALID_MESH, "at least 4",
                      NULL);
  EXPECT_CREATE_FAILS(tu_tet_xyz, 4, tu_tet_tri, 3, ASM_E_INVALID_MESH, "at least 4",
                      NULL);
}

static void test_index_out_of_range(void **state) {
  octa_buf b;
  (void)state;
  octa_copy(&b);
  b.tri[3 * 2 + 1] = 6; /* triangle 2, corner 1: one past the last vertex */
  EXPECT_CREATE_FAILS(b.xyz, 6, b.tri, 8, ASM_E_INVALID_MESH, "triangle 2", "vertex 6");
  TU_EXPECT_NUMBER(6);

  octa_copy(&b);
  b.tri[3 * 5 + 2] = 1000000;
  EXPECT_CREATE_FAILS(b.xyz, 6, b.tri, 8, ASM_E_INVALID_MESH, "triangle 5",
                      "vertex 1000000");

  octa_copy(&b);
  b.tri[3 * 4 + 0] = -1;
  EXPECT_CREATE_FAILS(b.xyz, 6, b.tri, 8, ASM_E_INVALID_MESH, "triangle 4", "-1");

  octa_copy(&b);
  b.tri[3 * 7 + 1] = INT32_MIN;
  EXPECT_CREATE_FAILS(b.xyz, 6, b.tri, 8, ASM_E_INVALID_MESH, "triangle 7",
                      "-2147483648");
}

static void test_non_finite_coordinates(void **state) {
  octa_buf b;
  (void)state;
  octa_copy(&b);
  b.xyz[3 * 3 + 1] = NAN;
  EXPECT_CREATE_FAILS(b.xyz, 6, b.tri, 8, ASM_E_INVALID_MESH, "vertex 3", "finite");

  octa_copy(&b);
  b.xyz[3 * 5 + 2] = INFINITY;
  EXPECT_CREATE_FAILS(b.xyz, 6, b.tri, 8, ASM_E_INVALID_MESH, "vertex 5", "finite");

  octa_copy(&b);
  b.xyz[0] = -INFINITY;
  EXPECT_CREATE_FAILS(b.xyz, 6, b.tri, 8, ASM_E_INVALID_MESH, "vertex 0", "finite");
}

static void test_open_surface(void **state) {
  /* An icosahedral sphere with its last triangle removed: the three edges of
   * that triangle are now boundary edges. */
  asm_mesh *s = tu_sphere(2, 1.0, NULL);
  double *xyz;
  int32_t *tri;
  size_t nv, nt;
  char edge[64];
  int32_t a, b, c, lo, hi;
  (void)state;
  tu_arrays(s, &xyz, &nv, &tri, &nt);
  a = tri[3 * (nt - 1)];
  b = tri[3 * (nt - 1) + 1];
  c = tri[3 * (nt - 1) + 2];
  /* The first edge the library reports is not specified; check that the
   * message is about an open boundary and names an edge of the hole. */
  EXPECT_CREATE_FAILS(xyz, nv, tri, nt - 1, ASM_E_INVALID_MESH, "not closed", "edge");
  {
    const char *msg = asm_last_error();
    int found = 0;
    int32_t e[3][2];
    int k;
    e[0][0] = a; e[0][1] = b;
    e[1][0] = b; e[1][1] = c;
    e[2][0] = c; e[2][1] = a;
    for (k = 0; k < 3; ++k) {
      lo = e[k][0] < e[k][1] ? e[k][0] : e[k][1];
      hi = e[k][0] < e[k][1] ? e[k][1] : e[k][0];
      snprintf(edge, sizeof edge, "(%d, %d)", (int)lo, (int)hi);
      if (strstr(msg, edge)) found = 1;
      snprintf(edge, sizeof edge, "(%d, %d)", (int)hi, (int)lo);
      if (strstr(msg, edge)) found = 1;
    }
    if (!found) fail_msg("\"%s\" names no edge of the removed triangle %d %d %d", msg,
                         (int)a, (int)b, (int)c);
  }
  free(xyz);
  free(tri);
  asm_mesh_destroy(s);
}

static void test_non_manifold_edge(void **state) {
  /* The octahedron plus a fin (0, 2, 6) on its edge (0, 2): that edge now
   * has three triangles. */
  octa_buf b;
  (void)state;
  octa_copy(&b);
  b.xyz[18] = 1;
  b.xyz[19] = 1;
  b.xyz[20] = 1;
  b.tri[24] = 0;
  b.tri[25] = 2;
  b.tri[26] = 6;
  EXPECT_CREATE_FAILS(b.xyz, 7, b.tri, 9, ASM_E_INVALID_MESH, "non-manifold", "(0, 2)");
  assert_non_null(strstr(asm_last_error(), "3 triangles"));
}

static void test_non_manifold_vertex(void **state) {
  /* Two tetrahedra touching at vertex 0 only (the second is the first
   * reflected through the origin, with reversed triangles). Every edge has
   * two triangles, but the star of vertex 0 is two fans. */
  static const double xyz[21] = {0, 0, 0,  1, 0, 0,  0, 1, 0,  0, 0, 1,
                                 -1, 0, 0, 0, -1, 0, 0, 0, -1};
  static const int32_t tri[24] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3,
                                  0, 4, 5, 0, 6, 4, 0, 5, 6, 4, 6, 5};
  asm_mesh *m = NULL;
  (void)state;
  /* Sanity: the second tetrahedron alone is a valid outward mesh. */
  {
    static const double xyz2[12] = {0, 0, 0, -1, 0, 0, 0, -1, 0, 0, 0, -1};
    static const int32_t tri2[12] = {0, 1, 2, 0, 3, 1, 0, 2, 3, 1, 3, 2};
    TU_OK(asm_mesh_create(&m, xyz2, 4, tri2, 4));
    asm_mesh_destroy(m);
  }
  EXPECT_CREATE_FAILS(xyz, 7, tri, 8, ASM_E_INVALID_MESH, "vertex 0", "non-manifold");
}

static void test_degenerate_repeated_index(void **state) {
  octa_buf b;
  (void)state;
  octa_copy(&b);
  b.tri[3 * 3 + 1] = b.tri[3 * 3]; /* triangle 3 = (1, 1, 4) */
  EXPECT_CREATE_FAILS(b.xyz, 6, b.tri, 8, ASM_E_INVALID_MESH, "triangle 3", "degenerate");

  octa_copy(&b);
  b.tri[3 * 6 + 2] = b.tri[3 * 6]; /* triangle 6 = (0, 3, 0) */
  EXPECT_CREATE_FAILS(b.xyz, 6, b.tri, 8, ASM_E_INVALID_MESH, "triangle 6", "degenerate");
}

static void test_degenerate_collinear(void **state) {
  /* Moving +z (vertex 4) to the midpoint of +x and +y makes triangle 0 =
   * (0, 2, 4) collinear; the topology stays valid. */
  octa_buf b;
  (void)state;
  octa_copy(&b);
  b.xyz[3 * 4 + 0] = 0.5;
  b.xyz[3 * 4 + 1] = 0.5;
  b.xyz[3 * 4 + 2] = 0.0;
  EXPECT_CREATE_FAILS(b.xyz, 6, b.tri, 8, ASM_E_INVALID_MESH, "triangle 0", "degenerate");
  assert_non_null(strstr(asm_last_error(), "area"));

  /* Two coincident vertices: +z moved onto +x makes triangles 0 and 2 have
   * zero area (no index repeats). */
  octa_copy(&b);
  b.xyz[3 * 4 + 0] = 1.0;
  b.xyz[3 * 4 + 1] = 0.0;
  b.xyz[3 * 4 + 2] = 0.0;
  EXPECT_CREATE_FAILS(b.xyz, 6, b.tri, 8, ASM_E_INVALID_MESH, "triangle 0", "degenerate");
}

static void test_duplicate_triangles(void **state) {
  octa_buf b;
  (void)state;
  octa_copy(&b);
  /* Triangle 8 repeats triangle 5 (1, 2, 5), rotated. */
  b.tri[24] = 2;
  b.tri[25] = 5;
  b.tri[26] = 1;
  EXPECT_CREATE_FAILS(b.xyz, 6, b.tri, 9, ASM_E_INVALID_MESH, "duplicate", "5");
  TU_EXPECT_NUMBER(8);

  /* Same vertices, opposite orientation: still a duplicate. */
  b.tri[24] = 5;
  b.tri[25] = 2;
  b.tri[26] = 1;
  EXPECT_CREATE_FAILS(b.xyz, 6, b.tri, 9, ASM_E_INVALID_MESH, "duplicate", "8");
}

static void flip(int32_t *t) {
  const int32_t x = t[1];
  t[1] = t[2];
  t[2] = x;
}

static void test_inconsistent_orientation(void **state) {
  octa_buf b;
  asm_mesh *s;
  double *xyz;
  int32_t *tri;
  size_t nv, nt;
  (void)state;
  octa_copy(&b);
  flip(b.tri + 3 * 5);
  EXPECT_CREATE_FAILS(b.xyz, 6, b.tri, 8, ASM_E_INVALID_MESH, "inconsistently oriented",
                      NULL);
  TU_EXPECT_NUMBER(5);

  /* The same on a larger sphere, flipping a triangle in the middle. */
  s = tu_sphere(2, 1.0, NULL);
  tu_arrays(s, &xyz, &nv, &tri, &nt);
  flip(tri + 3 * 77);
  EXPECT_CREATE_FAILS(xyz, nv, tri, nt, ASM_E_INVALID_MESH, "inconsistently oriented",
                      NULL);
  TU_EXPECT_NUMBER(77);
  free(xyz);
  free(tri);
  asm_mesh_destroy(s);
}

static void test_inward_orientation(void **state) {
  octa_buf b;
  int t;
  (void)state;
  octa_copy(&b);
  for (t = 0; t < 8; ++t) flip(b.tri + 3 * t);
  EXPECT_CREATE_FAILS(b.xyz, 6, b.tri, 8, ASM_E_INVALID_MESH, "surface 0", "inward");
  assert_non_null(strstr(asm_last_error(), "negative"));
}

static void test_unused_vertex(void **state) {
  octa_buf b;
  (void)state;
  octa_copy(&b);
  b.xyz[18] = 5;
  b.xyz[19] = 5;
  b.xyz[20] = 5;
  EXPECT_CREATE_FAILS(b.xyz, 7, b.tri, 8, ASM_E_INVALID_MESH, "vertex 6", "not used");

  /* An unused vertex in the middle: renumber so that vertex 2 is unused. */
  {
    static const double xyz[21] = {1, 0, 0, -1, 0, 0, 9, 9, 9, 0, 1, 0,
                                   0, -1, 0, 0, 0, 1, 0, 0, -1};
    int32_t tri[24];
    int k;
    for (k = 0; k < 24; ++k) tri[k] = tu_octa_tri[k] >= 2 ? tu_octa_tri[k] + 1 : tu_octa_tri[k];
    EXPECT_CREATE_FAILS(xyz, 7, tri, 8, ASM_E_INVALID_MESH, "vertex 2", "not used");
  }
}

/* Counts beyond the cap, with arrays that are much shorter than the counts
 * claim: the library must refuse before reading them. */
static void expect_limit_(const char *file, int line, size_t nv, size_t nt, const char *part) {
  asm_mesh *out = (asm_mesh *)TU_POISON;
  const asm_status st = asm_mesh_create(&out, tu_octa_xyz, nv, tu_octa_tri, nt);
  if (st == ASM_OK) asm_mesh_destroy(out);
  tu_expect_error_(file, line, st, ASM_E_LIMIT, part, (const char *)NULL);
  if (out != NULL) fail_msg("%s:%d: *out is not NULL after a failure", file, line);
}
#define EXPECT_LIMIT(nv, nt, part) expect_limit_(__FILE__, __LINE__, nv, nt, part)

static void test_counts_over_the_cap(void **state) {
  /* The default node cap is 2e7 (ASM_PARAM_MAX_VERTICES). */
  int64_t cap = 0;
  (void)state;
  TU_OK(asm_params_get_int(&cap, NULL, ASM_PARAM_MAX_VERTICES));
  assert_int_equal(cap, 20000000);
  EXPECT_LIMIT((size_t)cap + 1, 8, "n_vertices");
  assert_non_null(strstr(asm_last_error(), "20000001"));
  EXPECT_LIMIT(6, (size_t)4 * (size_t)cap, "n_triangles");
  EXPECT_LIMIT(SIZE_MAX, 8, "n_vertices");
  EXPECT_LIMIT(SIZE_MAX / 3 + 1, 8, "n_vertices"); /* 3 * n overflows size_t */
  EXPECT_LIMIT(6, SIZE_MAX, "n_triangles");
  EXPECT_LIMIT(6, SIZE_MAX / 3 + 1, "n_triangles");
  /* Both arrays unchanged (they are const static here; a write would crash). */
}

static void test_two_surfaces_and_numbering(void **state) {
  /* Two octahedra in one call; surfaces numbered by lowest vertex. The
   * second block of vertices comes first in the triangle list. */
  double xyz[36];
  int32_t tri[48], ids[12];
  asm_mesh *m = NULL;
  size_t n = 0;
  int k;
  (void)state;
  for (k = 0; k < 18; ++k) {
    xyz[k] = tu_octa_xyz[k];
    xyz[18 + k] = tu_octa_xyz[k] + (k % 3 == 0 ? 5.0 : 0.0);
  }
  for (k = 0; k < 24; ++k) {
    tri[k] = tu_octa_tri[k] + 6;
    tri[24 + k] = tu_octa_tri[k];
  }
  TU_OK(asm_mesh_create(&m, xyz, 12, tri, 16));
  TU_OK(asm_mesh_surface_count(&n, m));
  assert_int_equal(n, 2);
  TU_OK(asm_mesh_get_surface_ids(ids, 12, m));
  for (k = 0; k < 12; ++k) assert_int_equal(ids[k], k < 6 ? 0 : 1);
  asm_mesh_destroy(m);

  /* One of the two surfaces inward: the message names that surface. */
  for (k = 0; k < 8; ++k) flip(tri + 24 + 3 * k); /* octahedron at vertex 0.. */
  EXPECT_CREATE_FAILS(xyz, 12, tri, 16, ASM_E_INVALID_MESH, "surface 0", "inward");
  for (k = 0; k < 8; ++k) flip(tri + 24 + 3 * k);
  for (k = 0; k < 8; ++k) flip(tri + 3 * k); /* octahedron at vertex 6.. */
  EXPECT_CREATE_FAILS(xyz, 12, tri, 16, ASM_E_INVALID_MESH, "surface 1", "inward");
  TU_EXPECT_NUMBER(6);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_valid_octahedron),
      cmocka_unit_test(test_arrays_are_copied),
      cmocka_unit_test(test_null_pointers),
      cmocka_unit_test(test_empty_input),
      cmocka_unit_test(test_index_out_of_range),
      cmocka_unit_test(test_non_finite_coordinates),
      cmocka_unit_test(test_open_surface),
      cmocka_unit_test(test_non_manifold_edge),
      cmocka_unit_test(test_non_manifold_vertex),
      cmocka_unit_test(test_degenerate_repeated_index),
      cmocka_unit_test(test_degenerate_collinear),
      cmocka_unit_test(test_duplicate_triangles),
      cmocka_unit_test(test_inconsistent_orientation),
      cmocka_unit_test(test_inward_orientation),
      cmocka_unit_test(test_unused_vertex),
      cmocka_unit_test(test_counts_over_the_cap),
      cmocka_unit_test(test_two_surfaces_and_numbering),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
