/*
 * c.mesh: generators, clone, merge, counts and copy-outs, set_vertices and
 * the measures (area, volume, centroid).
 */
#include <math.h>

#include "test_util.h"

#define PI 3.14159265358979323846

static double dist3(const double *a, const double *b) {
  const double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
  return sqrt(dx * dx + dy * dy + dz * dz);
}

/* ------------------------------------------------------------ generators */

static void test_sphere_counts(void **state) {
  static const size_t nv[5] = {12, 42, 162, 642, 2562};
  int32_t level;
  (void)state;
  for (level = 0; level <= 4; ++level) {
    asm_mesh *m = tu_sphere(level, 1.0, NULL);
    size_t n = 0;
    TU_OK(asm_mesh_vertex_count(&n, m));
    assert_int_equal(n, nv[level]);
    TU_OK(asm_mesh_triangle_count(&n, m));
    assert_int_equal(n, 2 * nv[level] - 4); /* closed genus 0: F = 2V - 4 */
    TU_OK(asm_mesh_surface_count(&n, m));
    assert_int_equal(n, 1);
    asm_mesh_destroy(m);
  }
}

static void test_sphere_radius_and_center(void **state) {
  const double c[3] = {1.5, -2.0, 0.25};
  const double r = 0.75;
  asm_mesh *m = tu_sphere(3, r, c);
  double *xyz, cen[3], vol, area;
  int32_t *tri;
  size_t nv, nt, i;
  (void)state;
  tu_arrays(m, &xyz, &nv, &tri, &nt);
  for (i = 0; i < nv; ++i) assert_true(fabs(dist3(xyz + 3 * i, c) - r) < 1e-12);
  TU_OK(asm_mesh_centroid(cen, m, 0));
  assert_true(dist3(cen, c) < 1e-12);
  TU_OK(asm_mesh_volume(&vol, m, 0));
  TU_OK(asm_mesh_area(&area, m, 0));
  /* Inscribed polyhedron: slightly less than the sphere, within 2 %. */
  assert_true(vol < 4.0 / 3.0 * PI * r * r * r);
  assert_true(vol > 0.98 * 4.0 / 3.0 * PI * r * r * r);
  assert_true(area < 4.0 * PI * r * r);
  assert_true(area > 0.98 * 4.0 * PI * r * r);
  free(xyz);
  free(tri);
  asm_mesh_destroy(m);

  /* center NULL means the origin. */
  m = tu_sphere(1, 2.0, NULL);
  tu_arrays(m, &xyz, &nv, &tri, &nt);
  {
    const double o[3] = {0, 0, 0};
    for (i = 0; i < nv; ++i) assert_true(fabs(dist3(xyz + 3 * i, o) - 2.0) < 1e-12);
  }
  free(xyz);
  free(tri);
  asm_mesh_destroy(m);
}

static void test_sphere_bad_input(void **state) {
  asm_mesh *m = (asm_mesh *)TU_POISON;
  const double bad_c[3] = {0, NAN, 0};
  (void)state;
  TU_EXPECT_ERROR(asm_mesh_create_sphere(&m, -1, 1.0, NULL), ASM_E_INVALID_ARGUMENT,
                  "subdivisions", "-1");
  assert_null(m);
  m = (asm_mesh *)TU_POISON;
  TU_EXPECT_ERROR(asm_mesh_create_sphere(&m, 10, 1.0, NULL), ASM_E_INVALID_ARGUMENT,
                  "subdivisions", "10");
  assert_null(m);
  TU_EXPECT_ERROR(asm_mesh_create_sphere(&m, INT32_MAX, 1.0, NULL),
                  ASM_E_INVALID_ARGUMENT, "subdivisions", NULL);
  m = (asm_mesh *)TU_POISON;
  TU_EXPECT_ERROR(asm_mesh_create_sphere(&m, 1, 0.0, NULL), ASM_E_INVALID_ARGUMENT,
                  "radius", NULL);
  assert_null(m);
  TU_EXPECT_ERROR(asm_mesh_create_sphere(&m, 1, -1.0, NULL), ASM_E_INVALID_ARGUMENT,
                  "radius", NULL);
  TU_EXPECT_ERROR(asm_mesh_create_sphere(&m, 1, NAN, NULL), ASM_E_INVALID_ARGUMENT,
                  "radius", NULL);
  TU_EXPECT_ERROR(asm_mesh_create_sphere(&m, 1, INFINITY, NULL), ASM_E_INVALID_ARGUMENT,
                  "radius", NULL);
  TU_EXPECT_ERROR(asm_mesh_create_sphere(&m, 1, 1.0, bad_c), ASM_E_INVALID_ARGUMENT,
                  "center", NULL);
  assert_null(m);
  TU_EXPECT_ERROR(asm_mesh_create_sphere(NULL, 1, 1.0, NULL), ASM_E_INVALID_ARGUMENT,
                  "out", NULL);
}

static void test_ellipsoid(void **state) {
  const double c[3] = {0.5, 0.0, -1.0};
  asm_mesh *m = NULL;
  double *xyz;
  int32_t *tri;
  size_t nv, nt, i;
  double vol;
  (void)state;
  TU_OK(asm_mesh_create_ellipsoid(&m, 3, 2.0, 1.0, 0.5, c));
  tu_arrays(m, &xyz, &nv, &tri, &nt);
  assert_int_equal(nv, 642);
  for (i = 0; i < nv; ++i) {
    const double x = (xyz[3 * i] - c[0]) / 2.0, y = (xyz[3 * i + 1] - c[1]) / 1.0,
                 z = (xyz[3 * i + 2] - c[2]) / 0.5;
    assert_true(fabs(x * x + y * y + z * z - 1.0) < 1e-12);
  }
  TU_OK(asm_mesh_volume(&vol, m, 0));
  assert_true(vol > 0.98 * 4.0 / 3.0 * PI * 2.0 * 1.0 * 0.5);
  free(xyz);
  free(tri);
  asm_mesh_destroy(m);
}

static void test_ellipsoid_bad_axes(void **state) {
  asm_mesh *m = (asm_mesh *)TU_POISON;
  (void)state;
  TU_EXPECT_ERROR(asm_mesh_create_ellipsoid(&m, 1, 0.0, 1.0, 1.0, NULL),
                  ASM_E_INVALID_ARGUMENT, "semi-axis a", NULL);
  assert_null(m);
  m = (asm_mesh *)TU_POISON;
  TU_EXPECT_ERROR(asm_mesh_create_ellipsoid(&m, 1, 1.0, -2.0, 1.0, NULL),
                  ASM_E_INVALID_ARGUMENT, "semi-axis b", NULL);
  assert_null(m);
  TU_EXPECT_ERROR(asm_mesh_create_ellipsoid(&m, 1, 1.0, 1.0, NAN, NULL),
                  ASM_E_INVALID_ARGUMENT, "semi-axis c", NULL);
  TU_EXPECT_ERROR(asm_mesh_create_ellipsoid(&m, 1, 1.0, INFINITY, 1.0, NULL),
                  ASM_E_INVALID_ARGUMENT, "semi-axis b", NULL);
  TU_EXPECT_ERROR(asm_mesh_create_ellipsoid(&m, -3, 1.0, 1.0, 1.0, NULL),
                  ASM_E_INVALID_ARGUMENT, "subdivisions", NULL);
  TU_EXPECT_ERROR(asm_mesh_create_ellipsoid(NULL, 1, 1.0, 1.0, 1.0, NULL),
                  ASM_E_INVALID_ARGUMENT, "out", NULL);
  assert_null(m);
}

/* Star callbacks. */
typedef struct {
  int calls;
  size_t n;
  int bad_index;   /* direction that gets a bad radius, or -1 */
  double bad_value;
  int rc;          /* value to return */
  int dirs_unit;   /* all directions had unit length */
} star_state;

static int star_radius(double *out_r, const double *dirs, size_t n, void *user_data) {
  star_state *s = (star_state *)user_data;
  size_t i;
  s->calls++;
  s->n = n;
  s->dirs_unit = 1;
  for (i = 0; i < n; ++i) {
    const double *d = dirs + 3 * i;
    if (fabs(sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) - 1.0) > 1e-12) s->dirs_unit = 0;
    out_r[i] = 1.0 + 0.25 * d[2] * d[2];
  }
  if (s->bad_index >= 0) out_r[s->bad_index] = s->bad_value;
  return s->rc;
}

static void test_star(void **state) {
  const double c[3] = {0.0, 1.0, 2.0};
  star_state s = {0, 0, -1, 0.0, 0, 0};
  asm_mesh *m = NULL;
  double *xyz;
  int32_t *tri;
  size_t nv, nt, i;
  (void)state;
  TU_OK(asm_mesh_create_star(&m, 2, star_radius, c, &s));
  assert_int_equal(s.calls, 1); /* once, with all directions */
  assert_int_equal(s.n, 162);
  assert_true(s.dirs_unit);
  tu_arrays(m, &xyz, &nv, &tri, &nt);
  assert_int_equal(nv, 162);
  for (i = 0; i < nv; ++i) {
    const double dx = xyz[3 * i] - c[0], dy = xyz[3 * i + 1] - c[1], dz = xyz[3 * i + 2] - c[2];
    const double r = sqrt(dx * dx + dy * dy + dz * dz);
    const double dzu = dz / r;
    assert_true(fabs(r - (1.0 + 0.25 * dzu * dzu)) < 1e-12);
  }
  free(xyz);
  free(tri);
  asm_mesh_destroy(m);
}

static void test_star_callback_fails(void **state) {
  star_state s = {0, 0, -1, 0.0, 7, 0};
  asm_mesh *m = (asm_mesh *)TU_POISON;
  (void)state;
  TU_EXPECT_ERROR(asm_mesh_create_star(&m, 1, star_radius, NULL, &s), ASM_E_CALLBACK,
                  "callback", "7");
  assert_null(m);
  assert_int_equal(s.calls, 1);
  s.rc = -1;
  m = (asm_mesh *)TU_POISON;
  TU_EXPECT_ERROR(asm_mesh_create_star(&m, 1, star_radius, NULL, &s), ASM_E_CALLBACK,
                  "-1", NULL);
  assert_null(m);
}

static void test_star_bad_radii(void **state) {
  star_state s = {0, 0, 5, NAN, 0, 0};
  asm_mesh *m = (asm_mesh *)TU_POISON;
  (void)state;
  TU_EXPECT_ERROR(asm_mesh_create_star(&m, 1, star_radius, NULL, &s),
                  ASM_E_INVALID_ARGUMENT, "direction 5", NULL);
  assert_null(m);
  s.bad_index = 17;
  s.bad_value = -0.5;
  TU_EXPECT_ERROR(asm_mesh_create_star(&m, 1, star_radius, NULL, &s),
                  ASM_E_INVALID_ARGUMENT, "direction 17", NULL);
  s.bad_index = 0;
  s.bad_value = 0.0;
  TU_EXPECT_ERROR(asm_mesh_create_star(&m, 1, star_radius, NULL, &s),
                  ASM_E_INVALID_ARGUMENT, "direction 0", NULL);
  s.bad_index = 41;
  s.bad_value = INFINITY;
  TU_EXPECT_ERROR(asm_mesh_create_star(&m, 1, star_radius, NULL, &s),
                  ASM_E_INVALID_ARGUMENT, "direction 41", NULL);
  assert_null(m);
  /* Missing callback, bad level. */
  TU_EXPECT_ERROR(asm_mesh_create_star(&m, 1, NULL, NULL, NULL), ASM_E_INVALID_ARGUMENT,
                  "radius", NULL);
  s.bad_index = -1;
  s.calls = 0;
  TU_EXPECT_ERROR(asm_mesh_create_star(&m, 12, star_radius, NULL, &s),
                  ASM_E_INVALID_ARGUMENT, "subdivisions", NULL);
  assert_int_equal(s.calls, 0);
  assert_null(m);
}

/* ------------------------------------------------------------ clone */

static void test_clone_is_deep(void **state) {
  asm_mesh *a = tu_sphere(2, 1.0, NULL), *b = NULL;
  double *xa, *xb, *x0;
  int32_t *ta, *tb;
  size_t nv, nt, n, i;
  const char *val = NULL;
  (void)state;
  TU_OK(asm_mesh_field_add(a, "u", 2, 0));
  TU_OK(asm_mesh_set_metadata(a, "time", "1.5"));
  TU_OK(asm_mesh_clone(&b, a));
  assert_non_null(b);
  assert_ptr_not_equal(a, b);

  tu_arrays(a, &xa, &nv, &ta, &nt);
  tu_arrays(b, &xb, &nv, &tb, &nt);
  assert_memory_equal(xa, xb, 3 * nv * sizeof(double));
  assert_memory_equal(ta, tb, 3 * nt * sizeof(int32_t));
  TU_OK(asm_mesh_field_count(&n, b));
  assert_int_equal(n, 1);
  TU_OK(asm_mesh_get_metadata(&val, b, "time"));
  assert_string_equal(val, "1.5");

  /* Change everything in the clone; the original stays. */
  x0 = (double *)tu_dup(xa, 3 * nv * sizeof(double));
  for (i = 0; i < 3 * nv; ++i) xb[i] *= 2.0;
  TU_OK(asm_mesh_set_vertices(b, xb, nv));
  {
    double *vals = (double *)calloc(2 * nv, sizeof(double));
    for (i = 0; i < 2 * nv; ++i) vals[i] = (double)i;
    TU_OK(asm_mesh_field_set(b, "u", vals, 2 * nv));
    TU_OK(asm_mesh_field_get(vals, 2 * nv, a, "u"));
    for (i = 0; i < 2 * nv; ++i) assert_true(vals[i] == 0.0);
    free(vals);
  }
  TU_OK(asm_mesh_field_add(b, "w", 1, 0));
  TU_OK(asm_mesh_set_metadata(b, "time", "2.5"));
  TU_OK(asm_mesh_set_metadata(b, "extra", "x"));

  TU_OK(asm_mesh_get_vertices(xa, nv, a));
  assert_memory_equal(xa, x0, 3 * nv * sizeof(double));
  TU_OK(asm_mesh_field_count(&n, a));
  assert_int_equal(n, 1);
  TU_OK(asm_mesh_get_metadata(&val, a, "time"));
  assert_string_equal(val, "1.5");
  TU_OK(asm_mesh_metadata_count(&n, a));
  assert_int_equal(n, 1);

  /* Destroying the original leaves the clone usable. */
  asm_mesh_destroy(a);
  TU_OK(asm_mesh_get_metadata(&val, b, "time"));
  assert_string_equal(val, "2.5");
  TU_OK(asm_mesh_vertex_count(&n, b));
  assert_int_equal(n, nv);
  asm_mesh_destroy(b);
  free(xa);
  free(xb);
  free(x0);
  free(ta);
  free(tb);
}

static void test_clone_bad_input(void **state) {
  asm_mesh *out = (asm_mesh *)TU_POISON;
  asm_mesh *m = tu_octahedron();
  (void)state;
  TU_EXPECT_ERROR(asm_mesh_clone(&out, NULL), ASM_E_INVALID_ARGUMENT, "mesh", NULL);
  assert_null(out);
  TU_EXPECT_ERROR(asm_mesh_clone(NULL, m), ASM_E_INVALID_ARGUMENT, "out", NULL);
  asm_mesh_destroy(m);
}

/* ------------------------------------------------------------ merge */

typedef struct {
  int warnings;
  char all[2048]; /* every warning, one per line */
} log_capture;

static void capture_log(int32_t level, const char *message, void *user_data) {
  log_capture *c = (log_capture *)user_data;
  if (level == ASM_LOG_WARNING) {
    const size_t used = strlen(c->all);
    c->warnings++;
    snprintf(c->all + used, sizeof c->all - used, "%s\n", message);
  }
}

static void test_merge_two_spheres(void **state) {
  const double ca[3] = {0, 0, 0}, cb[3] = {3.0, 1.0, -0.5};
  asm_mesh *a = tu_sphere(2, 1.0, ca), *b = tu_sphere(1, 0.5, cb), *m = NULL;
  size_t na, nb, n, i;
  int32_t *ids;
  double va, vb, v0, v1, vall, aa, ab, a0, a1, aall, c0[3], c1[3], call[3];
  (void)state;
  TU_OK(asm_mesh_vertex_count(&na, a));
  TU_OK(asm_mesh_vertex_count(&nb, b));
  TU_OK(asm_mesh_merge(&m, a, b));
  TU_OK(asm_mesh_surface_count(&n, m));
  assert_int_equal(n, 2);
  TU_OK(asm_mesh_vertex_count(&n, m));
  assert_int_equal(n, na + nb);
  TU_OK(asm_mesh_triangle_count(&n, m));
  assert_int_equal(n, 2 * na - 4 + 2 * nb - 4);

  ids = (int32_t *)malloc((na + nb) * sizeof(int32_t));
  TU_OK(asm_mesh_get_surface_ids(ids, na + nb, m));
  for (i = 0; i < na + nb; ++i) assert_int_equal(ids[i], i < na ? 0 : 1);
  free(ids);

  TU_OK(asm_mesh_volume(&va, a, 0));
  TU_OK(asm_mesh_volume(&vb, b, 0));
  TU_OK(asm_mesh_volume(&v0, m, 0));
  TU_OK(asm_mesh_volume(&v1, m, 1));
  TU_OK(asm_mesh_volume(&vall, m, ASM_ALL_SURFACES));
  assert_true(fabs(v0 - va) < 1e-12 * va);
  assert_true(fabs(v1 - vb) < 1e-12 * vb);
  assert_true(fabs(vall - (va + vb)) < 1e-12 * (va + vb));
  TU_OK(asm_mesh_area(&aa, a, 0));
  TU_OK(asm_mesh_area(&ab, b, 0));
  TU_OK(asm_mesh_area(&a0, m, 0));
  TU_OK(asm_mesh_area(&a1, m, 1));
  TU_OK(asm_mesh_area(&aall, m, ASM_ALL_SURFACES));
  assert_true(fabs(a0 - aa) < 1e-12 * aa);
  assert_true(fabs(a1 - ab) < 1e-12 * ab);
  assert_true(fabs(aall - (aa + ab)) < 1e-12 * (aa + ab));
  TU_OK(asm_mesh_centroid(c0, m, 0));
  TU_OK(asm_mesh_centroid(c1, m, 1));
  TU_OK(asm_mesh_centroid(call, m, ASM_ALL_SURFACES));
  assert_true(dist3(c0, ca) < 1e-12);
  assert_true(dist3(c1, cb) < 1e-12);
  /* The centroid of both is the volume-weighted mean. */
  for (i = 0; i < 3; ++i)
    assert_true(fabs(call[i] - (va * ca[i] + vb * cb[i]) / (va + vb)) < 1e-12);
  TU_EXPECT_ERROR(asm_mesh_volume(&v0, m, 2), ASM_E_INVALID_ARGUMENT, "surface 2", NULL);
  asm_mesh_destroy(m);
  asm_mesh_destroy(a);
  asm_mesh_destroy(b);
}

static void test_merge_fields_and_metadata(void **state) {
  asm_mesh *a = tu_sphere(1, 1.0, NULL), *b = NULL, *m = NULL;
  const double cb[3] = {4, 0, 0};
  double *va, *vb, *vm;
  size_t n, i;
  const char *name = NULL, *val = NULL;
  int32_t flags = 0;
  log_capture cap;
  (void)state;
  b = tu_sphere(1, 1.0, cb);
  TU_OK(asm_mesh_field_add(a, "u", 1, ASM_FIELD_CONSERVED));
  TU_OK(asm_mesh_field_add(b, "u", 1, ASM_FIELD_CONSERVED));
  TU_OK(asm_mesh_field_add(a, "only_a", 1, 0));
  TU_OK(asm_mesh_field_add(a, "vec", 3, 0));
  TU_OK(asm_mesh_field_add(b, "vec", 2, 0)); /* different components: dropped */
  TU_OK(asm_mesh_field_add(b, "only_b", 1, 0));
  va = (double *)malloc(42 * sizeof(double));
  vb = (double *)malloc(42 * sizeof(double));
  vm = (double *)malloc(84 * sizeof(double));
  for (i = 0; i < 42; ++i) {
    va[i] = (double)i;
    vb[i] = 100.0 + (double)i;
  }
  TU_OK(asm_mesh_field_set(a, "u", va, 42));
  TU_OK(asm_mesh_field_set(b, "u", vb, 42));
  TU_OK(asm_mesh_set_metadata(a, "from_a", "1"));
  TU_OK(asm_mesh_set_metadata(b, "from_b", "2"));

  memset(&cap, 0, sizeof cap);
  asm_set_log_callback(capture_log, ASM_LOG_WARNING, &cap);
  TU_OK(asm_mesh_merge(&m, a, b));
  asm_set_log_callback(NULL, 0, NULL);
  /* Every dropped field is reported (asmesh.h: "others dropped (a message
   * is logged at ASM_LOG_WARNING)"), whichever mesh it came from. */
  if (!strstr(cap.all, "only_a") || !strstr(cap.all, "vec") || !strstr(cap.all, "only_b"))
    fail_msg("merge warnings do not name every dropped field (only_a, vec, only_b):\n%s",
             cap.all);

  TU_OK(asm_mesh_field_count(&n, m));
  assert_int_equal(n, 1);
  TU_OK(asm_mesh_field_name(&name, m, 0));
  assert_string_equal(name, "u");
  TU_OK(asm_mesh_field_flags(&flags, m, "u"));
  assert_int_equal(flags, ASM_FIELD_CONSERVED);
  TU_OK(asm_mesh_field_get(vm, 84, m, "u"));
  for (i = 0; i < 42; ++i) {
    assert_true(vm[i] == va[i]);
    assert_true(vm[42 + i] == vb[i]);
  }
  TU_OK(asm_mesh_metadata_count(&n, m));
  assert_int_equal(n, 2);
  TU_OK(asm_mesh_get_metadata(&val, m, "from_a"));
  assert_string_equal(val, "1");
  TU_OK(asm_mesh_get_metadata(&val, m, "from_b"));
  assert_string_equal(val, "2");
  free(va);
  free(vb);
  free(vm);
  asm_mesh_destroy(m);
  asm_mesh_destroy(a);
  asm_mesh_destroy(b);
}

static void test_merge_bad_input(void **state) {
  asm_mesh *a = tu_octahedron(), *out = (asm_mesh *)TU_POISON;
  (void)state;
  TU_EXPECT_ERROR(asm_mesh_merge(&out, a, NULL), ASM_E_INVALID_ARGUMENT, "'b'", NULL);
  assert_null(out);
  out = (asm_mesh *)TU_POISON;
  TU_EXPECT_ERROR(asm_mesh_merge(&out, NULL, a), ASM_E_INVALID_ARGUMENT, "'a'", NULL);
  assert_null(out);
  TU_EXPECT_ERROR(asm_mesh_merge(NULL, a, a), ASM_E_INVALID_ARGUMENT, "out", NULL);
  asm_mesh_destroy(a);
}

/* ------------------------------------------------------------ counts */

static void test_counts_and_copy_outs(void **state) {
  asm_mesh *m = tu_octahedron();
  double xyz[3 * 7];
  int32_t tri[3 * 9], ids[7];
  size_t n = 12345, k;
  (void)state;
  TU_OK(asm_mesh_vertex_count(&n, m));
  assert_int_equal(n, 6);
  TU_OK(asm_mesh_triangle_count(&n, m));
  assert_int_equal(n, 8);
  TU_OK(asm_mesh_surface_count(&n, m));
  assert_int_equal(n, 1);

  /* Exact and larger capacities work; the rest of a larger buffer stays. */
  for (k = 0; k < 21; ++k) xyz[k] = -7.0;
  TU_OK(asm_mesh_get_vertices(xyz, 7, m));
  assert_memory_equal(xyz, tu_octa_xyz, sizeof tu_octa_xyz);
  for (k = 18; k < 21; ++k) assert_true(xyz[k] == -7.0);
  for (k = 0; k < 27; ++k) tri[k] = -7;
  TU_OK(asm_mesh_get_triangles(tri, 9, m));
  assert_memory_equal(tri, tu_octa_tri, sizeof tu_octa_tri);
  for (k = 24; k < 27; ++k) assert_int_equal(tri[k], -7);
  for (k = 0; k < 7; ++k) ids[k] = -7;
  TU_OK(asm_mesh_get_surface_ids(ids, 6, m));
  for (k = 0; k < 6; ++k) assert_int_equal(ids[k], 0);
  assert_int_equal(ids[6], -7);

  /* Too small: error, buffer untouched. */
  for (k = 0; k < 21; ++k) xyz[k] = -7.0;
  TU_EXPECT_ERROR(asm_mesh_get_vertices(xyz, 5, m), ASM_E_INVALID_ARGUMENT, "capacity",
                  "6");
  for (k = 0; k < 21; ++k) assert_true(xyz[k] == -7.0);
  TU_EXPECT_ERROR(asm_mesh_get_vertices(xyz, 0, m), ASM_E_INVALID_ARGUMENT, "capacity",
                  NULL);
  for (k = 0; k < 27; ++k) tri[k] = -7;
  TU_EXPECT_ERROR(asm_mesh_get_triangles(tri, 7, m), ASM_E_INVALID_ARGUMENT, "capacity",
                  "8");
  for (k = 0; k < 27; ++k) assert_int_equal(tri[k], -7);
  for (k = 0; k < 7; ++k) ids[k] = -7;
  TU_EXPECT_ERROR(asm_mesh_get_surface_ids(ids, 5, m), ASM_E_INVALID_ARGUMENT, "capacity",
                  NULL);
  for (k = 0; k < 7; ++k) assert_int_equal(ids[k], -7);

  /* NULL arguments. */
  TU_EXPECT_ERROR(asm_mesh_vertex_count(NULL, m), ASM_E_INVALID_ARGUMENT, "out", NULL);
  TU_EXPECT_ERROR(asm_mesh_vertex_count(&n, NULL), ASM_E_INVALID_ARGUMENT, "mesh", NULL);
  TU_EXPECT_ERROR(asm_mesh_triangle_count(NULL, m), ASM_E_INVALID_ARGUMENT, "out", NULL);
  TU_EXPECT_ERROR(asm_mesh_triangle_count(&n, NULL), ASM_E_INVALID_ARGUMENT, "mesh", NULL);
  TU_EXPECT_ERROR(asm_mesh_surface_count(NULL, m), ASM_E_INVALID_ARGUMENT, "out", NULL);
  TU_EXPECT_ERROR(asm_mesh_surface_count(&n, NULL), ASM_E_INVALID_ARGUMENT, "mesh", NULL);
  TU_EXPECT_ERROR(asm_mesh_get_vertices(NULL, 6, m), ASM_E_INVALID_ARGUMENT, "out", NULL);
  TU_EXPECT_ERROR(asm_mesh_get_vertices(xyz, 6, NULL), ASM_E_INVALID_ARGUMENT, "mesh", NULL);
  TU_EXPECT_ERROR(asm_mesh_get_triangles(NULL, 8, m), ASM_E_INVALID_ARGUMENT, "out", NULL);
  TU_EXPECT_ERROR(asm_mesh_get_triangles(tri, 8, NULL), ASM_E_INVALID_ARGUMENT, "mesh", NULL);
  TU_EXPECT_ERROR(asm_mesh_get_surface_ids(NULL, 6, m), ASM_E_INVALID_ARGUMENT, "out", NULL);
  TU_EXPECT_ERROR(asm_mesh_get_surface_ids(ids, 6, NULL), ASM_E_INVALID_ARGUMENT, "mesh",
                  NULL);
  asm_mesh_destroy(m);
}

/* ------------------------------------------------------------ set_vertices */

static void test_set_vertices(void **state) {
  asm_mesh *m = tu_sphere(2, 1.0, NULL);
  double *xyz, *orig, *got, vol0, vol, c[3];
  int32_t *tri;
  size_t nv, nt, i;
  (void)state;
  tu_arrays(m, &xyz, &nv, &tri, &nt);
  orig = (double *)tu_dup(xyz, 3 * nv * sizeof(double));
  got = (double *)malloc(3 * nv * sizeof(double));
  TU_OK(asm_mesh_volume(&vol0, m, 0));

  /* A translation: accepted, volume kept, centroid moved. */
  for (i = 0; i < nv; ++i) xyz[3 * i] += 2.0;
  TU_OK(asm_mesh_set_vertices(m, xyz, nv));
  TU_OK(asm_mesh_get_vertices(got, nv, m));
  assert_memory_equal(got, xyz, 3 * nv * sizeof(double));
  TU_OK(asm_mesh_volume(&vol, m, 0));
  assert_true(fabs(vol - vol0) < 1e-12);
  TU_OK(asm_mesh_centroid(c, m, 0));
  assert_true(fabs(c[0] - 2.0) < 1e-12 && fabs(c[1]) < 1e-12 && fabs(c[2]) < 1e-12);
  TU_OK(asm_mesh_set_vertices(m, orig, nv));

#define EXPECT_UNCHANGED()                                       \
  do {                                                           \
    TU_OK(asm_mesh_get_vertices(got, nv, m));                    \
    assert_memory_equal(got, orig, 3 * nv * sizeof(double));     \
  } while (0)

  /* Wrong count. */
  TU_EXPECT_ERROR(asm_mesh_set_vertices(m, orig, nv - 1), ASM_E_INVALID_ARGUMENT,
                  "n_vertices", "161");
  TU_EXPECT_ERROR(asm_mesh_set_vertices(m, orig, nv + 1), ASM_E_INVALID_ARGUMENT,
                  "n_vertices", "163");
  TU_EXPECT_ERROR(asm_mesh_set_vertices(m, orig, 0), ASM_E_INVALID_ARGUMENT, "n_vertices",
                  NULL);
  EXPECT_UNCHANGED();

  /* NaN / Inf in vertex 30. */
  memcpy(xyz, orig, 3 * nv * sizeof(double));
  xyz[3 * 30 + 1] = NAN;
  TU_EXPECT_ERROR(asm_mesh_set_vertices(m, xyz, nv), ASM_E_INVALID_ARGUMENT, "vertex 30",
                  "finite");
  EXPECT_UNCHANGED();
  xyz[3 * 30 + 1] = -INFINITY;
  TU_EXPECT_ERROR(asm_mesh_set_vertices(m, xyz, nv), ASM_E_INVALID_ARGUMENT, "vertex 30",
                  NULL);
  EXPECT_UNCHANGED();

  /* A mirror image turns the surface inside out. */
  for (i = 0; i < nv; ++i) {
    xyz[3 * i] = -orig[3 * i];
    xyz[3 * i + 1] = orig[3 * i + 1];
    xyz[3 * i + 2] = orig[3 * i + 2];
  }
  TU_EXPECT_ERROR(asm_mesh_set_vertices(m, xyz, nv), ASM_E_INVALID_MESH, "inside out",
                  NULL);
  EXPECT_UNCHANGED();

  /* Flattening onto z = 0 makes every triangle degenerate or the volume 0. */
  for (i = 0; i < nv; ++i) {
    xyz[3 * i] = orig[3 * i];
    xyz[3 * i + 1] = orig[3 * i + 1];
    xyz[3 * i + 2] = 0.0;
  }
  {
    const asm_status st = asm_mesh_set_vertices(m, xyz, nv);
    assert_int_equal(st, ASM_E_INVALID_MESH);
  }
  EXPECT_UNCHANGED();

  /* Collapsing all nodes onto one point: degenerate triangle named. */
  for (i = 0; i < 3 * nv; ++i) xyz[i] = 0.5;
  TU_EXPECT_ERROR(asm_mesh_set_vertices(m, xyz, nv), ASM_E_INVALID_MESH, "triangle",
                  "degenerate");
  EXPECT_UNCHANGED();

  TU_EXPECT_ERROR(asm_mesh_set_vertices(NULL, orig, nv), ASM_E_INVALID_ARGUMENT, "mesh",
                  NULL);
  TU_EXPECT_ERROR(asm_mesh_set_vertices(m, NULL, nv), ASM_E_INVALID_ARGUMENT, "xyz", NULL);
  EXPECT_UNCHANGED();
#undef EXPECT_UNCHANGED
  free(xyz);
  free(orig);
  free(got);
  free(tri);
  asm_mesh_destroy(m);
}

/* ------------------------------------------------------------ measures */

static void test_measures(void **state) {
  asm_mesh *m = tu_octahedron();
  double a = 0, v = 0, c[3] = {9, 9, 9};
  (void)state;
  TU_OK(asm_mesh_area(&a, m, 0));
  assert_true(fabs(a - 4.0 * sqrt(3.0)) < 1e-14);
  TU_OK(asm_mesh_area(&a, m, ASM_ALL_SURFACES));
  assert_true(fabs(a - 4.0 * sqrt(3.0)) < 1e-14);
  TU_OK(asm_mesh_volume(&v, m, 0));
  assert_true(fabs(v - 4.0 / 3.0) < 1e-15);
  TU_OK(asm_mesh_volume(&v, m, ASM_ALL_SURFACES));
  assert_true(fabs(v - 4.0 / 3.0) < 1e-15);
  TU_OK(asm_mesh_centroid(c, m, 0));
  assert_true(fabs(c[0]) < 1e-15 && fabs(c[1]) < 1e-15 && fabs(c[2]) < 1e-15);
  TU_OK(asm_mesh_centroid(c, m, ASM_ALL_SURFACES));
  assert_true(fabs(c[0]) < 1e-15 && fabs(c[1]) < 1e-15 && fabs(c[2]) < 1e-15);
  asm_mesh_destroy(m);

  /* A tetrahedron's centroid is the mean of its corners. */
  TU_OK(asm_mesh_create(&m, tu_tet_xyz, 4, tu_tet_tri, 4));
  TU_OK(asm_mesh_centroid(c, m, 0));
  assert_true(fabs(c[0] - 0.25) < 1e-15 && fabs(c[1] - 0.25) < 1e-15 &&
              fabs(c[2] - 0.25) < 1e-15);
  TU_OK(asm_mesh_area(&a, m, 0));
  assert_true(fabs(a - (1.5 + sqrt(3.0) / 2.0)) < 1e-15);
  asm_mesh_destroy(m);
}

static void test_measures_bad_surface(void **state) {
  asm_mesh *m = tu_octahedron();
  double a = 42.0, c[3] = {42.0, 42.0, 42.0};
  (void)state;
  TU_EXPECT_ERROR(asm_mesh_area(&a, m, 1), ASM_E_INVALID_ARGUMENT, "surface 1", NULL);
  TU_EXPECT_ERROR(asm_mesh_area(&a, m, -2), ASM_E_INVALID_ARGUMENT, "surface -2", NULL);
  TU_EXPECT_ERROR(asm_mesh_volume(&a, m, 5), ASM_E_INVALID_ARGUMENT, "surface 5", NULL);
  TU_EXPECT_ERROR(asm_mesh_volume(&a, m, INT32_MIN), ASM_E_INVALID_ARGUMENT, "surface", NULL);
  TU_EXPECT_ERROR(asm_mesh_centroid(c, m, 1), ASM_E_INVALID_ARGUMENT, "surface 1", NULL);
  TU_EXPECT_ERROR(asm_mesh_centroid(c, m, INT32_MAX), ASM_E_INVALID_ARGUMENT, "surface",
                  NULL);
  assert_true(a == 42.0);
  assert_true(c[0] == 42.0 && c[1] == 42.0 && c[2] == 42.0);
  TU_EXPECT_ERROR(asm_mesh_area(NULL, m, 0), ASM_E_INVALID_ARGUMENT, "out", NULL);
  TU_EXPECT_ERROR(asm_mesh_area(&a, NULL, 0), ASM_E_INVALID_ARGUMENT, "mesh", NULL);
  TU_EXPECT_ERROR(asm_mesh_volume(NULL, m, 0), ASM_E_INVALID_ARGUMENT, "out", NULL);
  TU_EXPECT_ERROR(asm_mesh_volume(&a, NULL, 0), ASM_E_INVALID_ARGUMENT, "mesh", NULL);
  TU_EXPECT_ERROR(asm_mesh_centroid(NULL, m, 0), ASM_E_INVALID_ARGUMENT, "out", NULL);
  TU_EXPECT_ERROR(asm_mesh_centroid(c, NULL, 0), ASM_E_INVALID_ARGUMENT, "mesh", NULL);
  asm_mesh_destroy(m);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_sphere_counts),
      cmocka_unit_test(test_sphere_radius_and_center),
      cmocka_unit_test(test_sphere_bad_input),
      cmocka_unit_test(test_ellipsoid),
      cmocka_unit_test(test_ellipsoid_bad_axes),
      cmocka_unit_test(test_star),
      cmocka_unit_test(test_star_callback_fails),
      cmocka_unit_test(test_star_bad_radii),
      cmocka_unit_test(test_clone_is_deep),
      cmocka_unit_test(test_clone_bad_input),
      cmocka_unit_test(test_merge_two_spheres),
      cmocka_unit_test(test_merge_fields_and_metadata),
      cmocka_unit_test(test_merge_bad_input),
      cmocka_unit_test(test_counts_and_copy_outs),
      cmocka_unit_test(test_set_vertices),
      cmocka_unit_test(test_measures),
      cmocka_unit_test(test_measures_bad_surface),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
