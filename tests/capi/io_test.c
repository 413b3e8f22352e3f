/*
 * c.io: asm_mesh_read/write (OBJ, OFF, PLY ascii/binary, Draco exact and
 * quantized, VTP), asm_mesh_encode/decode, asm_series_*, and bad files.
 * Temporary files go to ASMESH_CAPI_TMP (the build tree's tests/capi/tmp).
 */
#define _POSIX_C_SOURCE 200809L

#include <math.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "test_util.h"

#ifndef ASMESH_CAPI_TMP
#error "ASMESH_CAPI_TMP must name a writable directory"
#endif

/* ------------------------------------------------------------ helpers */

static const char *tmp_path(const char *name) {
  static char buf[8][1024];
  static int slot = 0;
  char *p = buf[slot++ % 8];
  snprintf(p, 1024, "%s/%s", ASMESH_CAPI_TMP, name);
  return p;
}

static void write_bytes(const char *path, const void *data, size_t n) {
  FILE *f = fopen(path, "wb");
  if (!f) fail_msg("cannot create %s", path);
  if (n && fwrite(data, 1, n, f) != n) fail_msg("cannot write %s", path);
  fclose(f);
}

static void write_text(const char *path, const char *text) {
  write_bytes(path, text, strlen(text));
}

/* Whole file as a NUL-terminated malloc'd buffer; size in *n if n. */
static char *read_all(const char *path, size_t *n) {
  FILE *f = fopen(path, "rb");
  long len;
  char *buf;
  if (!f) fail_msg("cannot open %s", path);
  fseek(f, 0, SEEK_END);
  len = ftell(f);
  fseek(f, 0, SEEK_SET);
  buf = (char *)malloc((size_t)len + 1);
  assert_non_null(buf);
  if (len > 0 && fread(buf, 1, (size_t)len, f) != (size_t)len) fail_msg("cannot read %s", path);
  buf[len] = '\0';
  fclose(f);
  if (n) *n = (size_t)len;
  return buf;
}

static long file_size(const char *path) {
  struct stat st;
  if (stat(path, &st) != 0) return -1;
  return (long)st.st_size;
}

static double now_seconds(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static asm_params *params_with(int32_t key, int64_t value) {
  asm_params *p = NULL;
  TU_OK(asm_params_create(&p));
  TU_OK(asm_params_set_int(p, key, value));
  return p;
}

/* The test mesh: an off-centre sphere whose coordinates need all 17
 * significant digits, with two fields and metadata. */
static asm_mesh *test_mesh(int with_fields) {
  const double c[3] = {0.1, -0.2, 1.0 / 3.0};
  asm_mesh *m = tu_sphere(2, 1.3, c);
  if (with_fields) {
    size_t n = 0, i;
    double *v;
    TU_OK(asm_mesh_vertex_count(&n, m));
    v = (double *)malloc(3 * n * sizeof(double));
    TU_OK(asm_mesh_field_add(m, "conc", 1, ASM_FIELD_CONSERVED));
    TU_OK(asm_mesh_field_add(m, "vel", 3, 0));
    for (i = 0; i < n; ++i) v[i] = sin(0.1 * (double)i) + 2.0;
    TU_OK(asm_mesh_field_set(m, "conc", v, n));
    for (i = 0; i < 3 * n; ++i) v[i] = cos(0.37 * (double)i) / 7.0;
    TU_OK(asm_mesh_field_set(m, "vel", v, 3 * n));
    /* A one-component field whose name looks like the first component of a
     * PLY property group, and a two-component one. */
    TU_OK(asm_mesh_field_add(m, "t_0", 1, 0));
    TU_OK(asm_mesh_field_add(m, "w", 2, ASM_FIELD_CONSERVED));
    for (i = 0; i < 2 * n; ++i) v[i] = 1e-3 * (double)i - 5.0;
    TU_OK(asm_mesh_field_set(m, "w", v, 2 * n));
    TU_OK(asm_mesh_set_metadata(m, "time", "0.5"));
    TU_OK(asm_mesh_set_metadata(m, "comment", "drop one, Ca = 0.1"));
    /* Values that a line-based header must escape. */
    TU_OK(asm_mesh_set_metadata(m, "multi", "line 1\nline 2\\ \"q\"\ttab  "));
    TU_OK(asm_mesh_set_metadata(m, "empty", ""));
    free(v);
  }
  return m;
}

/* Vertices bit for bit and triangles in order. */
static void expect_same_geometry(const asm_mesh *a, const asm_mesh *b) {
  double *xa, *xb;
  int32_t *ta, *tb;
  size_t nva, nta, nvb, ntb;
  tu_arrays(a, &xa, &nva, &ta, &nta);
  tu_arrays(b, &xb, &nvb, &tb, &ntb);
  assert_int_equal(nva, nvb);
  assert_int_equal(nta, ntb);
  assert_memory_equal(xa, xb, 3 * nva * sizeof(double));
  assert_memory_equal(ta, tb, 3 * nta * sizeof(int32_t));
  free(xa);
  free(xb);
  free(ta);
  free(tb);
}

/* Triangles as a set: each rotated so that its smallest index is first
 * (orientation kept), then sorted. */
static int cmp_tri(const void *x, const void *y) {
  const int32_t *a = (const int32_t *)x, *b = (const int32_t *)y;
  int k;
  for (k = 0; k < 3; ++k)
    if (a[k] != b[k]) return a[k] < b[k] ? -1 : 1;
  return 0;
}

static void normalize_triangles(int32_t *t, size_t n) {
  size_t i;
  for (i = 0; i < n; ++i) {
    int32_t *q = t + 3 * i;
    while (q[0] > q[1] || q[0] > q[2]) {
      const int32_t x = q[0];
      q[0] = q[1];
      q[1] = q[2];
      q[2] = x;
    }
  }
  qsort(t, n, 3 * sizeof(int32_t), cmp_tri);
}

/* Quantized geometry: same vertex order, every coordinate within `bound`,
 * same triangles up to order and rotation. Returns the largest error. */
static double expect_close_geometry(const asm_mesh *a, const asm_mesh *b, double bound) {
  double *xa, *xb, err = 0.0;
  int32_t *ta, *tb;
  size_t nva, nta, nvb, ntb, i;
  tu_arrays(a, &xa, &nva, &ta, &nta);
  tu_arrays(b, &xb, &nvb, &tb, &ntb);
  assert_int_equal(nva, nvb);
  assert_int_equal(nta, ntb);
  for (i = 0; i < 3 * nva; ++i) {
    const double e = fabs(xa[i] - xb[i]);
    if (e > err) err = e;
  }
  if (!(err <= bound)) fail_msg("max coordinate error %g exceeds the bound %g", err, bound);
  normalize_triangles(ta, nta);
  normalize_triangles(tb, ntb);
  assert_memory_equal(ta, tb, 3 * nta * sizeof(int32_t));
  free(xa);
  free(xb);
  free(ta);
  free(tb);
  return err;
}

/* Field names, components, flags equal; values bit-identical (bits == 0) or
 * within the quantization bound for `bits` (see test_draco_quantized). */
static void expect_same_fields(const asm_mesh *a, const asm_mesh *b, int bits) {
  size_t na, nb, nv, i, j;
  TU_OK(asm_mesh_field_count(&na, a));
  TU_OK(asm_mesh_field_count(&nb, b));
  assert_int_equal(na, nb);
  TU_OK(asm_mesh_vertex_count(&nv, a));
  for (i = 0; i < na; ++i) {
    const char *name = NULL;
    int32_t ca, cb, fa, fb;
    double *va, *vb, lo = HUGE_VAL, hi = -HUGE_VAL;
    TU_OK(asm_mesh_field_name(&name, a, i));
    TU_OK(asm_mesh_field_components(&ca, a, name));
    TU_OK(asm_mesh_field_components(&cb, b, name)); /* exists in b, by name */
    assert_int_equal(ca, cb);
    TU_OK(asm_mesh_field_flags(&fa, a, name));
    TU_OK(asm_mesh_field_flags(&fb, b, name));
    assert_int_equal(fa, fb);
    va = (double *)malloc(nv * (size_t)ca * sizeof(double));
    vb = (double *)malloc(nv * (size_t)ca * sizeof(double));
    TU_OK(asm_mesh_field_get(va, nv * (size_t)ca, a, name));
    TU_OK(asm_mesh_field_get(vb, nv * (size_t)ca, b, name));
    if (bits == 0) {
      assert_memory_equal(va, vb, nv * (size_t)ca * sizeof(double));
    } else {
      double bound;
      for (j = 0; j < nv * (size_t)ca; ++j) {
        if (va[j] < lo) lo = va[j];
        if (va[j] > hi) hi = va[j];
      }
      /* Quantization over the value range plus float32 storage. */
      bound = (hi - lo) / ldexp(1.0, bits) + ldexp(fmax(fabs(lo), fabs(hi)), -23);
      for (j = 0; j < nv * (size_t)ca; ++j)
        if (!(fabs(va[j] - vb[j]) <= bound))
          fail_msg("field %s value %zu: %g vs %g (bound %g)", name, j, va[j], vb[j], bound);
    }
    free(va);
    free(vb);
  }
}

static void expect_same_metadata(const asm_mesh *a, const asm_mesh *b) {
  size_t na, nb, i;
  TU_OK(asm_mesh_metadata_count(&na, a));
  TU_OK(asm_mesh_metadata_count(&nb, b));
  assert_int_equal(na, nb);
  for (i = 0; i < na; ++i) {
    const char *key = NULL, *va = NULL, *vb = NULL;
    TU_OK(asm_mesh_metadata_key(&key, a, i));
    TU_OK(asm_mesh_get_metadata(&va, a, key));
    TU_OK(asm_mesh_get_metadata(&vb, b, key));
    assert_string_equal(va, vb);
  }
}

static void expect_read_fails(const char *path, asm_status want, const char *part,
                              const asm_params *p);

static asm_mesh *write_read(const asm_mesh *m, const char *name, int32_t format,
                            const asm_params *p) {
  asm_mesh *back = NULL;
  const char *path = tmp_path(name);
  TU_OK(asm_mesh_write(m, path, format, p));
  TU_OK(asm_mesh_read(&back, path, format, p));
  assert_non_null(back);
  return back;
}

/* ------------------------------------------------------------ round trips */

static void test_obj_off_round_trip(void **state) {
  asm_mesh *m = test_mesh(0), *b;
  char *text;
  (void)state;
  b = write_read(m, "rt.obj", ASM_FORMAT_AUTO, NULL);
  expect_same_geometry(m, b);
  asm_mesh_destroy(b);
  text = read_all(tmp_path("rt.obj"), NULL);
  assert_non_null(strstr(text, "v "));
  assert_non_null(strstr(text, "f "));
  free(text);

  b = write_read(m, "rt.off", ASM_FORMAT_AUTO, NULL);
  expect_same_geometry(m, b);
  asm_mesh_destroy(b);
  text = read_all(tmp_path("rt.off"), NULL);
  assert_memory_equal(text, "OFF", 3);
  free(text);

  /* Explicit formats override the extension. */
  b = write_read(m, "rt_off.txt", ASM_FORMAT_OFF, NULL);
  expect_same_geometry(m, b);
  asm_mesh_destroy(b);
  b = write_read(m, "rt_obj.dat", ASM_FORMAT_OBJ, NULL);
  expect_same_geometry(m, b);
  asm_mesh_destroy(b);
  /* Upper-case extension. */
  b = write_read(m, "RT.OBJ", ASM_FORMAT_AUTO, NULL);
  expect_same_geometry(m, b);
  asm_mesh_destroy(b);
  asm_mesh_destroy(m);
}

static void test_ply_round_trip(void **state) {
  asm_mesh *m = test_mesh(1), *b;
  asm_params *ascii = params_with(ASM_PARAM_PLY_ASCII, 1);
  char *text;
  (void)state;
  /* Binary (default). */
  b = write_read(m, "rt_bin.ply", ASM_FORMAT_AUTO, NULL);
  expect_same_geometry(m, b);
  expect_same_fields(m, b, 0);
  expect_same_metadata(m, b);
  asm_mesh_destroy(b);
  text = read_all(tmp_path("rt_bin.ply"), NULL);
  assert_memory_equal(text, "ply", 3);
  assert_non_null(strstr(text, "format binary_little_endian 1.0"));
  free(text);

  /* ASCII. */
  b = write_read(m, "rt_ascii.ply", ASM_FORMAT_PLY, ascii);
  expect_same_geometry(m, b);
  expect_same_fields(m, b, 0);
  expect_same_metadata(m, b);
  asm_mesh_destroy(b);
  text = read_all(tmp_path("rt_ascii.ply"), NULL);
  assert_non_null(strstr(text, "format ascii 1.0"));
  free(text);
  asm_params_destroy(ascii);
  asm_mesh_destroy(m);
}

static void test_draco_exact(void **state) {
  asm_mesh *m = test_mesh(1), *b;
  (void)state;
  b = write_read(m, "rt_exact.drc", ASM_FORMAT_AUTO, NULL); /* bits 0 = exact */
  expect_same_geometry(m, b);
  expect_same_fields(m, b, 0);
  expect_same_metadata(m, b);
  asm_mesh_destroy(b);
  asm_mesh_destroy(m);
}

static void test_extreme_field_values(void **state) {
  /* Exact formats keep every finite double: huge, tiny, subnormal, -0. */
  static const char *names[3] = {"ext_bin.ply", "ext_ascii.ply", "ext.drc"};
  asm_mesh *m = test_mesh(0), *b;
  asm_params *ascii = params_with(ASM_PARAM_PLY_ASCII, 1);
  size_t n = 0, i;
  double *v;
  int k;
  (void)state;
  TU_OK(asm_mesh_vertex_count(&n, m));
  v = (double *)malloc(n * sizeof(double));
  for (i = 0; i < n; ++i) {
    switch (i % 6) {
      case 0: v[i] = 1.7976931348623157e308; break;
      case 1: v[i] = -4.9406564584124654e-324; break; /* smallest subnormal */
      case 2: v[i] = -0.0; break;
      case 3: v[i] = 2.2250738585072014e-308; break;
      case 4: v[i] = 0.1 * (double)i; break;
      default: v[i] = -1e300 / (double)(i + 1); break;
    }
  }
  TU_OK(asm_mesh_field_add(m, "x_extreme", 1, 0));
  TU_OK(asm_mesh_field_set(m, "x_extreme", v, n));
  for (k = 0; k < 3; ++k) {
    b = write_read(m, names[k], ASM_FORMAT_AUTO, k == 1 ? ascii : NULL);
    expect_same_geometry(m, b);
    expect_same_fields(m, b, 0);
    asm_mesh_destroy(b);
  }
  free(v);
  asm_params_destroy(ascii);
  asm_mesh_destroy(m);
}

/*
 * Quantized Draco: the bound used here, per axis, is
 *     E / 2^bits  +  |x|max * 2^-23
 * where E is the largest extent of the bounding box over the three axes
 * (Draco quantizes all axes over one cube whose side is that largest
 * extent, with 2^bits - 1 steps, so the rounding error is at most
 * E / (2 (2^bits - 1)) <= E / 2^bits), and the second term allows for the
 * float32 in which Draco holds dequantized values. Fields use the same rule
 * with their value range.
 */
static void test_draco_quantized(void **state) {
  static const int bits_list[2] = {12, 16};
  asm_mesh *m = test_mesh(1), *b;
  double *xyz, lo[3], hi[3], extent = 0.0, amax = 0.0;
  int32_t *tri;
  size_t nv, nt, i;
  int k, j;
  long exact_size;
  (void)state;
  tu_arrays(m, &xyz, &nv, &tri, &nt);
  for (k = 0; k < 3; ++k) {
    lo[k] = HUGE_VAL;
    hi[k] = -HUGE_VAL;
  }
  for (i = 0; i < nv; ++i)
    for (k = 0; k < 3; ++k) {
      const double x = xyz[3 * i + k];
      if (x < lo[k]) lo[k] = x;
      if (x > hi[k]) hi[k] = x;
      if (fabs(x) > amax) amax = fabs(x);
    }
  for (k = 0; k < 3; ++k)
    if (hi[k] - lo[k] > extent) extent = hi[k] - lo[k];

  TU_OK(asm_mesh_write(m, tmp_path("q_exact.drc"), ASM_FORMAT_DRACO, NULL));
  exact_size = file_size(tmp_path("q_exact.drc"));
  for (j = 0; j < 2; ++j) {
    const int bits = bits_list[j];
    char name[64];
    asm_params *p = params_with(ASM_PARAM_DRACO_BITS, bits);
    const double bound = extent / ldexp(1.0, bits) + ldexp(amax, -23);
    double err;
    snprintf(name, sizeof name, "q%d.drc", bits);
    b = write_read(m, name, ASM_FORMAT_DRACO, p);
    err = expect_close_geometry(m, b, bound);
    assert_true(err > 0.0); /* it really was quantized */
    expect_same_fields(m, b, bits);
    expect_same_metadata(m, b);
    assert_true(file_size(tmp_path(name)) < exact_size);
    asm_mesh_destroy(b);
    asm_params_destroy(p);
  }
  free(xyz);
  free(tri);
  asm_mesh_destroy(m);
}

static void test_vtp_write(void **state) {
  asm_mesh *m = test_mesh(1), *b = (asm_mesh *)TU_POISON;
  char *text;
  (void)state;
  TU_OK(asm_mesh_write(m, tmp_path("one.vtp"), ASM_FORMAT_AUTO, NULL));
  text = read_all(tmp_path("one.vtp"), NULL);
  assert_non_null(strstr(text, "<VTKFile"));
  assert_non_null(strstr(text, "PolyData"));
  assert_non_null(strstr(text, "conc"));
  assert_non_null(strstr(text, "vel"));
  assert_non_null(strstr(text, "surface_id"));
  free(text);
  /* VTP is write-only. */
  TU_EXPECT_ERROR(asm_mesh_read(&b, tmp_path("one.vtp"), ASM_FORMAT_AUTO, NULL),
                  ASM_E_UNSUPPORTED, NULL);
  assert_null(b);
  asm_mesh_destroy(m);
}

static void test_encode_decode(void **state) {
  asm_mesh *m = test_mesh(1), *b = NULL;
  asm_params *p = params_with(ASM_PARAM_DRACO_BITS, 14);
  void *buf = NULL, *buf2 = NULL;
  size_t n = 0, n2 = 0;
  (void)state;
  TU_OK(asm_mesh_encode(&buf, &n, m, NULL));
  assert_non_null(buf);
  assert_true(n > 0);
  assert_memory_equal(buf, "DRACO", 5);
  TU_OK(asm_mesh_decode(&b, buf, n, NULL));
  expect_same_geometry(m, b);
  expect_same_fields(m, b, 0);
  expect_same_metadata(m, b);
  asm_mesh_destroy(b);

  /* The encoded buffer equals the .drc file. */
  {
    size_t fn = 0;
    char *file;
    TU_OK(asm_mesh_write(m, tmp_path("enc.drc"), ASM_FORMAT_DRACO, NULL));
    file = read_all(tmp_path("enc.drc"), &fn);
    assert_int_equal(fn, n);
    assert_memory_equal(file, buf, n);
    free(file);
  }

  /* Quantized: smaller, decodes. */
  TU_OK(asm_mesh_encode(&buf2, &n2, m, p));
  assert_true(n2 < n);
  TU_OK(asm_mesh_decode(&b, buf2, n2, p));
  asm_mesh_destroy(b);
  asm_free(buf);
  asm_free(buf2);

  /* Bad arguments: outputs reset, nothing allocated. */
  buf = TU_POISON;
  n = 77;
  TU_EXPECT_ERROR(asm_mesh_encode(&buf, &n, NULL, NULL), ASM_E_INVALID_ARGUMENT, "mesh", NULL);
  assert_null(buf);
  assert_int_equal(n, 0);
  TU_EXPECT_ERROR(asm_mesh_encode(NULL, &n, m, NULL), ASM_E_INVALID_ARGUMENT, "out", NULL);
  TU_EXPECT_ERROR(asm_mesh_encode(&buf, NULL, m, NULL), ASM_E_INVALID_ARGUMENT, "out_size",
                  NULL);
  asm_params_destroy(p);
  asm_mesh_destroy(m);
}

static void test_decode_garbage(void **state) {
  unsigned char junk[256];
  asm_mesh *b = (asm_mesh *)TU_POISON;
  void *buf = NULL;
  size_t n = 0, i;
  asm_mesh *m = test_mesh(0);
  (void)state;
  for (i = 0; i < sizeof junk; ++i) junk[i] = (unsigned char)(i * 131u + 7u);
  TU_EXPECT_ERROR(asm_mesh_decode(&b, junk, sizeof junk, NULL), ASM_E_FORMAT, NULL);
  assert_null(b);
  /* Right magic, garbage after it. */
  memcpy(junk, "DRACO", 5);
  b = (asm_mesh *)TU_POISON;
  TU_EXPECT_ERROR(asm_mesh_decode(&b, junk, sizeof junk, NULL), ASM_E_FORMAT, NULL);
  assert_null(b);
  TU_EXPECT_ERROR(asm_mesh_decode(&b, junk, 0, NULL), ASM_E_FORMAT, "empty");
  TU_EXPECT_ERROR(asm_mesh_decode(&b, junk, 3, NULL), ASM_E_FORMAT, NULL);
  TU_EXPECT_ERROR(asm_mesh_decode(&b, NULL, 10, NULL), ASM_E_INVALID_ARGUMENT, "data", NULL);
  TU_EXPECT_ERROR(asm_mesh_decode(NULL, junk, 10, NULL), ASM_E_INVALID_ARGUMENT, "out", NULL);

  /* A real buffer cut short at several points, and one with a flipped byte
   * in the middle: an error (or, for the flip, possibly a valid mesh), never
   * a crash. */
  TU_OK(asm_mesh_encode(&buf, &n, m, NULL));
  {
    const size_t cuts[4] = {5, 16, n / 2, n - 1};
    for (i = 0; i < 4; ++i) {
      b = (asm_mesh *)TU_POISON;
      TU_EXPECT_ERROR(asm_mesh_decode(&b, buf, cuts[i], NULL), ASM_E_FORMAT, NULL);
      assert_null(b);
    }
    ((unsigned char *)buf)[n / 2] ^= 0xff;
    b = NULL;
    if (asm_mesh_decode(&b, buf, n, NULL) == ASM_OK) asm_mesh_destroy(b);
    else assert_null(b);
  }
  asm_free(buf);
  asm_mesh_destroy(m);
}

/* ------------------------------------------------------------ series */

static void test_series(void **state) {
  asm_series *s = NULL;
  asm_mesh *m = test_mesh(1);
  char dir[1024];
  char *pvd;
  (void)state;
  snprintf(dir, sizeof dir, "%s", tmp_path("series"));
  mkdir(dir, 0755);
  { /* Start clean: the tmp directory survives between runs. */
    int k;
    for (k = 0; k < 8; ++k) {
      char f[1100];
      snprintf(f, sizeof f, "%s/drop_%06d.vtp", dir, k);
      unlink(f);
    }
    unlink(tmp_path("series/drop.pvd"));
  }
  TU_OK(asm_series_create(&s, dir, "drop"));
  TU_OK(asm_series_write(s, m, 0.0));
  TU_OK(asm_series_write(s, m, 0.5));
  TU_OK(asm_series_write(s, m, 0.5)); /* equal times are allowed */
  TU_OK(asm_series_write(s, m, 1.25));
  {
    int k;
    for (k = 0; k < 4; ++k) {
      char f[1100];
      char *text;
      snprintf(f, sizeof f, "%s/drop_%06d.vtp", dir, k);
      assert_true(file_size(f) > 0);
      text = read_all(f, NULL);
      assert_non_null(strstr(text, "<VTKFile"));
      assert_non_null(strstr(text, "PolyData"));
      free(text);
    }
  }
  pvd = read_all(tmp_path("series/drop.pvd"), NULL);
  assert_non_null(strstr(pvd, "Collection"));
  assert_non_null(strstr(pvd, "drop_000000.vtp"));
  assert_non_null(strstr(pvd, "drop_000001.vtp"));
  assert_non_null(strstr(pvd, "drop_000003.vtp"));
  assert_non_null(strstr(pvd, "1.25"));
  free(pvd);

  /* Decreasing or non-finite time: refused, the collection unchanged. */
  TU_EXPECT_ERROR(asm_series_write(s, m, 1.0), ASM_E_INVALID_ARGUMENT, "time", "1.25");
  TU_EXPECT_ERROR(asm_series_write(s, m, NAN), ASM_E_INVALID_ARGUMENT, "time", NULL);
  pvd = read_all(tmp_path("series/drop.pvd"), NULL);
  assert_null(strstr(pvd, "drop_000004.vtp"));
  free(pvd);
  assert_true(file_size(tmp_path("series/drop_000004.vtp")) < 0);
  /* The next good frame gets the next number. */
  TU_OK(asm_series_write(s, m, 2.0));
  pvd = read_all(tmp_path("series/drop.pvd"), NULL);
  assert_non_null(strstr(pvd, "drop_000004.vtp"));
  free(pvd);

  TU_EXPECT_ERROR(asm_series_write(NULL, m, 3.0), ASM_E_INVALID_ARGUMENT, "series", NULL);
  TU_EXPECT_ERROR(asm_series_write(s, NULL, 3.0), ASM_E_INVALID_ARGUMENT, "mesh", NULL);
  asm_series_destroy(s);
  asm_mesh_destroy(m);
}

static void test_series_bad_create(void **state) {
  asm_series *s = (asm_series *)TU_POISON;
  const char *missing = tmp_path("no_such_dir/deeper");
  (void)state;
  TU_EXPECT_ERROR(asm_series_create(&s, missing, "drop"), ASM_E_IO, missing);
  assert_null(s);
  s = (asm_series *)TU_POISON;
  TU_EXPECT_ERROR(asm_series_create(&s, ASMESH_CAPI_TMP, "a/b"), ASM_E_INVALID_ARGUMENT,
                  "prefix", NULL);
  assert_null(s);
  TU_EXPECT_ERROR(asm_series_create(&s, ASMESH_CAPI_TMP, ""), ASM_E_INVALID_ARGUMENT,
                  "prefix", NULL);
  TU_EXPECT_ERROR(asm_series_create(&s, NULL, "x"), ASM_E_INVALID_ARGUMENT, "directory",
                  NULL);
  TU_EXPECT_ERROR(asm_series_create(&s, ASMESH_CAPI_TMP, NULL), ASM_E_INVALID_ARGUMENT,
                  "prefix", NULL);
  TU_EXPECT_ERROR(asm_series_create(NULL, ASMESH_CAPI_TMP, "x"), ASM_E_INVALID_ARGUMENT,
                  "out", NULL);
  /* A regular file is not a directory. */
  write_text(tmp_path("not_a_dir"), "x");
  TU_EXPECT_ERROR(asm_series_create(&s, tmp_path("not_a_dir"), "x"), ASM_E_IO, "not_a_dir");
  assert_null(s);
}

/* ------------------------------------------------------------ foreign files */

/* The unit cube as files other programs write: quads (fan-triangulated by
 * the readers), OBJ's v/vt/vn forms and negative indices, OFF comments, PLY
 * with float coordinates, colour properties and an extra element, and a
 * big-endian binary PLY. Each must read as 8 vertices, 12 triangles, volume
 * 1 and area 6. */
static void expect_unit_cube(const char *name, size_t n_fields) {
  asm_mesh *b = NULL;
  size_t n = 0;
  double v = 0, a = 0;
  const asm_status st = asm_mesh_read(&b, tmp_path(name), ASM_FORMAT_AUTO, NULL);
  if (st != ASM_OK) fail_msg("%s: %s: %s", name, asm_status_string(st), asm_last_error());
  TU_OK(asm_mesh_vertex_count(&n, b));
  assert_int_equal(n, 8);
  TU_OK(asm_mesh_triangle_count(&n, b));
  assert_int_equal(n, 12);
  TU_OK(asm_mesh_volume(&v, b, 0));
  TU_OK(asm_mesh_area(&a, b, 0));
  assert_true(fabs(v - 1.0) < 1e-15);
  assert_true(fabs(a - 6.0) < 1e-14);
  TU_OK(asm_mesh_field_count(&n, b));
  assert_int_equal(n, n_fields);
  asm_mesh_destroy(b);
}

#define CUBE_V "0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n"

static void put_be32(unsigned char *p, uint32_t x) {
  p[0] = (unsigned char)(x >> 24);
  p[1] = (unsigned char)(x >> 16);
  p[2] = (unsigned char)(x >> 8);
  p[3] = (unsigned char)x;
}

static void test_foreign_files(void **state) {
  static const int quads[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                                  {2, 3, 7, 6}, {0, 4, 7, 3}, {1, 2, 6, 5}};
  (void)state;
  write_text(tmp_path("cube.obj"),
             "# exported by some tool\r\nmtllib cube.mtl\no Cube\n"
             "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
             "vt 0 0\nvt 1 0\nvn 0 0 1\ng side\nusemtl none\ns off\n"
             "f 1/1/1 4/2/1 3/1/1 2/2/1\nf 5//1 6//1 7//1 8//1\n"
             "f -8 -7 -3 -4\n" /* 1 2 6 5 by negative (relative) indices */
             "f 3/1 4/1 8/1 7/1\nf 1 5 8 4\r\nf 2 3 7 6\n");
  expect_unit_cube("cube.obj", 0);

  write_text(tmp_path("cube.off"),
             "OFF\n# a comment line\n8 6 12\n" CUBE_V
             "4 0 3 2 1\n4 4 5 6 7 255 0 0\n4 0 1 5 4\n4 2 3 7 6\n4 0 4 7 3\n4 1 2 6 5\n");
  expect_unit_cube("cube.off", 0);

  write_text(tmp_path("cube_ascii.ply"),
             "ply\nformat ascii 1.0\ncomment made by hand\nobj_info none\n"
             "element vertex 8\nproperty float x\nproperty float y\nproperty float z\n"
             "property uchar red\nproperty uchar green\nproperty uchar blue\n"
             "element face 6\nproperty list uchar int vertex_index\n"
             "element edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n"
             "0 0 0 255 0 0\n1 0 0 0 255 0\n1 1 0 0 0 255\n0 1 0 1 2 3\n"
             "0 0 1 4 5 6\n1 0 1 7 8 9\n1 1 1 10 11 12\n0 1 1 13 14 15\n"
             "4 0 3 2 1\n4 4 5 6 7\n4 0 1 5 4\n4 2 3 7 6\n4 0 4 7 3\n4 1 2 6 5\n"
             "0 1\n");
  expect_unit_cube("cube_ascii.ply", 3); /* red, green, blue */

  {
    /* Big-endian binary: float32 xyz, uchar count + uint32 indices. */
    const char *hdr = "ply\nformat binary_big_endian 1.0\nelement vertex 8\n"
                      "property float x\nproperty float y\nproperty float z\n"
                      "element face 6\nproperty list uchar uint vertex_indices\nend_header\n";
    static const float xyz[24] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0,
                                  0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1};
    unsigned char buf[1024];
    size_t len = strlen(hdr), i;
    int f, k;
    memcpy(buf, hdr, len);
    for (i = 0; i < 24; ++i) {
      uint32_t bits;
      memcpy(&bits, &xyz[i], 4);
      put_be32(buf + len, bits);
      len += 4;
    }
    for (f = 0; f < 6; ++f) {
      buf[len++] = 4;
      for (k = 0; k < 4; ++k) {
        put_be32(buf + len, (uint32_t)quads[f][k]);
        len += 4;
      }
    }
    write_bytes(tmp_path("cube_be.ply"), buf, len);
    expect_unit_cube("cube_be.ply", 0);
    /* The same with one byte missing at the end. */
    write_bytes(tmp_path("cube_be_short.ply"), buf, len - 1);
    expect_read_fails(tmp_path("cube_be_short.ply"), ASM_E_FORMAT, "cube_be_short.ply", NULL);
    /* A face index past the vertices. */
    put_be32(buf + len - 4, 8);
    write_bytes(tmp_path("cube_be_badidx.ply"), buf, len);
    {
      asm_mesh *b = (asm_mesh *)TU_POISON;
      const asm_status st = asm_mesh_read(&b, tmp_path("cube_be_badidx.ply"), 0, NULL);
      assert_true(st == ASM_E_FORMAT || st == ASM_E_INVALID_MESH);
      assert_null(b);
      assert_non_null(strstr(asm_last_error(), "cube_be_badidx.ply"));
    }
  }
}

/* ------------------------------------------------------------ no output */

static void test_library_prints_nothing(void **state) {
  /* Rule 4 of C-API.md: nothing on stdout/stderr, whatever happens. Both are
   * redirected to a file around a batch of calls that succeed and fail in
   * the readers, Draco, the writers and the mesh checks. */
  const char *out_path = tmp_path("stdio_capture.txt");
  int saved_out, saved_err, fd;
  FILE *f;
  asm_mesh *m = test_mesh(1), *b = NULL;
  asm_params *p = params_with(ASM_PARAM_DRACO_BITS, 11);
  unsigned char junk[300];
  void *buf = NULL;
  size_t n = 0, i;
  (void)state;
  for (i = 0; i < sizeof junk; ++i) junk[i] = (unsigned char)(i * 7u + 3u);
  memcpy(junk, "DRACO", 5);
  fflush(stdout);
  fflush(stderr);
  f = fopen(out_path, "w");
  assert_non_null(f);
  fd = fileno(f);
  saved_out = dup(1);
  saved_err = dup(2);
  dup2(fd, 1);
  dup2(fd, 2);

  (void)asm_mesh_decode(&b, junk, sizeof junk, NULL);
  (void)asm_mesh_decode(&b, junk, 40, NULL);
  (void)asm_mesh_encode(&buf, &n, m, p);
  (void)asm_mesh_decode(&b, buf, n / 2, NULL);
  (void)asm_mesh_decode(&b, buf, n, NULL);
  asm_mesh_destroy(b);
  b = NULL;
  asm_free(buf);
  (void)asm_mesh_write(m, tmp_path("quiet.drc"), 0, p);
  (void)asm_mesh_read(&b, tmp_path("quiet.drc"), 0, NULL);
  asm_mesh_destroy(b);
  b = NULL;
  (void)asm_mesh_read(&b, tmp_path("magic.drc"), 0, NULL);
  (void)asm_mesh_read(&b, tmp_path("trunc.drc"), 0, NULL);
  (void)asm_mesh_read(&b, tmp_path("trunc_half.ply"), 0, NULL);
  (void)asm_mesh_read(&b, tmp_path("does_not_exist.off"), 0, NULL);
  (void)asm_mesh_write(m, "/proc/no/such/dir/x.ply", 0, NULL);
  (void)asm_mesh_create(&b, NULL, 0, NULL, 0);
  (void)asm_mesh_create_sphere(&b, 99, 1.0, NULL);

  fflush(stdout);
  fflush(stderr);
  dup2(saved_out, 1);
  dup2(saved_err, 2);
  close(saved_out);
  close(saved_err);
  fclose(f);
  if (file_size(out_path) != 0) {
    char *text = read_all(out_path, NULL);
    fail_msg("the library printed:\n%s", text);
  }
  asm_params_destroy(p);
  asm_mesh_destroy(m);
}

/* ------------------------------------------------------------ bad files */

static void expect_read_fails(const char *path, asm_status want, const char *part,
                              const asm_params *p) {
  asm_mesh *b = (asm_mesh *)TU_POISON;
  const double t0 = now_seconds();
  const asm_status st = asm_mesh_read(&b, path, ASM_FORMAT_AUTO, p);
  const double dt = now_seconds() - t0;
  if (st == ASM_OK) asm_mesh_destroy(b);
  tu_expect_error_(__FILE__, __LINE__, st, want, part, (const char *)NULL);
  if (b != NULL) fail_msg("*out not NULL after failing to read %s", path);
  if (dt > 2.0) fail_msg("reading %s took %.2f s", path, dt);
}

static void test_missing_file_and_bad_arguments(void **state) {
  asm_mesh *m = test_mesh(0), *b = (asm_mesh *)TU_POISON;
  const char *missing = tmp_path("does_not_exist.obj");
  (void)state;
  expect_read_fails(missing, ASM_E_IO, missing, NULL);
  expect_read_fails(tmp_path("does_not_exist.drc"), ASM_E_IO, "does_not_exist.drc", NULL);
  expect_read_fails(ASMESH_CAPI_TMP, ASM_E_UNSUPPORTED, NULL, NULL); /* no extension */
  /* A directory with a mesh extension. */
  mkdir(tmp_path("dir.ply"), 0755);
  expect_read_fails(tmp_path("dir.ply"), ASM_E_IO, "dir.ply", NULL);

  TU_EXPECT_ERROR(asm_mesh_read(&b, NULL, 0, NULL), ASM_E_INVALID_ARGUMENT, "path", NULL);
  assert_null(b);
  TU_EXPECT_ERROR(asm_mesh_read(NULL, missing, 0, NULL), ASM_E_INVALID_ARGUMENT, "out", NULL);
  b = (asm_mesh *)TU_POISON;
  TU_EXPECT_ERROR(asm_mesh_read(&b, missing, 99, NULL), ASM_E_INVALID_ARGUMENT, "format",
                  NULL);
  assert_null(b);
  TU_EXPECT_ERROR(asm_mesh_read(&b, missing, -1, NULL), ASM_E_INVALID_ARGUMENT, "format",
                  NULL);

  /* Writing: bad arguments, a directory that does not exist. */
  TU_EXPECT_ERROR(asm_mesh_write(NULL, tmp_path("x.obj"), 0, NULL), ASM_E_INVALID_ARGUMENT,
                  "mesh", NULL);
  TU_EXPECT_ERROR(asm_mesh_write(m, NULL, 0, NULL), ASM_E_INVALID_ARGUMENT, "path", NULL);
  TU_EXPECT_ERROR(asm_mesh_write(m, tmp_path("x.obj"), 42, NULL), ASM_E_INVALID_ARGUMENT,
                  "format", NULL);
  TU_EXPECT_ERROR(asm_mesh_write(m, tmp_path("no_such_dir/x.obj"), 0, NULL), ASM_E_IO,
                  "no_such_dir/x.obj");
  asm_mesh_destroy(m);
}

static void test_unknown_extension(void **state) {
  asm_mesh *m = test_mesh(0);
  (void)state;
  write_text(tmp_path("mesh.xyz"), "1 2 3\n");
  expect_read_fails(tmp_path("mesh.xyz"), ASM_E_UNSUPPORTED, "mesh.xyz", NULL);
  expect_read_fails(tmp_path("mesh.stl"), ASM_E_UNSUPPORTED, NULL, NULL);
  TU_EXPECT_ERROR(asm_mesh_write(m, tmp_path("mesh.xyz"), ASM_FORMAT_AUTO, NULL),
                  ASM_E_UNSUPPORTED, "mesh.xyz");
  TU_EXPECT_ERROR(asm_mesh_write(m, tmp_path("noext"), ASM_FORMAT_AUTO, NULL),
                  ASM_E_UNSUPPORTED, NULL);
  asm_mesh_destroy(m);
}

static void truncate_copy(const char *from, const char *to, size_t keep) {
  size_t n = 0;
  char *data = read_all(from, &n);
  assert_true(keep < n);
  write_bytes(to, data, keep);
  free(data);
}

static void test_truncated_files(void **state) {
  asm_mesh *m = test_mesh(1);
  asm_params *ascii = params_with(ASM_PARAM_PLY_ASCII, 1);
  long n;
  (void)state;
  TU_OK(asm_mesh_write(m, tmp_path("full.ply"), ASM_FORMAT_AUTO, NULL));
  n = file_size(tmp_path("full.ply"));
  truncate_copy(tmp_path("full.ply"), tmp_path("trunc_half.ply"), (size_t)n / 2);
  expect_read_fails(tmp_path("trunc_half.ply"), ASM_E_FORMAT, "trunc_half.ply", NULL);
  truncate_copy(tmp_path("full.ply"), tmp_path("trunc_last.ply"), (size_t)n - 1);
  expect_read_fails(tmp_path("trunc_last.ply"), ASM_E_FORMAT, "trunc_last.ply", NULL);
  truncate_copy(tmp_path("full.ply"), tmp_path("trunc_header.ply"), 40);
  expect_read_fails(tmp_path("trunc_header.ply"), ASM_E_FORMAT, "trunc_header.ply", NULL);

  TU_OK(asm_mesh_write(m, tmp_path("full_ascii.ply"), ASM_FORMAT_AUTO, ascii));
  n = file_size(tmp_path("full_ascii.ply"));
  truncate_copy(tmp_path("full_ascii.ply"), tmp_path("trunc_ascii.ply"), (size_t)n / 2);
  expect_read_fails(tmp_path("trunc_ascii.ply"), ASM_E_FORMAT, "trunc_ascii.ply", NULL);

  TU_OK(asm_mesh_write(m, tmp_path("full.off"), ASM_FORMAT_AUTO, NULL));
  n = file_size(tmp_path("full.off"));
  truncate_copy(tmp_path("full.off"), tmp_path("trunc.off"), (size_t)n / 3);
  expect_read_fails(tmp_path("trunc.off"), ASM_E_FORMAT, "trunc.off", NULL);

  TU_OK(asm_mesh_write(m, tmp_path("full.drc"), ASM_FORMAT_AUTO, NULL));
  n = file_size(tmp_path("full.drc"));
  truncate_copy(tmp_path("full.drc"), tmp_path("trunc.drc"), (size_t)n / 2);
  expect_read_fails(tmp_path("trunc.drc"), ASM_E_FORMAT, "trunc.drc", NULL);

  /* OBJ has no counts: a cut at a line end leaves an open surface (invalid
   * mesh), a cut inside a face record is a format error; either way the
   * message names the file. */
  TU_OK(asm_mesh_write(m, tmp_path("full.obj"), ASM_FORMAT_AUTO, NULL));
  n = file_size(tmp_path("full.obj"));
  {
    asm_mesh *b = (asm_mesh *)TU_POISON;
    asm_status st;
    truncate_copy(tmp_path("full.obj"), tmp_path("trunc.obj"), (size_t)n - 5);
    st = asm_mesh_read(&b, tmp_path("trunc.obj"), ASM_FORMAT_AUTO, NULL);
    assert_true(st == ASM_E_FORMAT || st == ASM_E_INVALID_MESH);
    assert_null(b);
    assert_non_null(strstr(asm_last_error(), "trunc.obj"));
  }
  /* Empty files. */
  write_text(tmp_path("empty.off"), "");
  expect_read_fails(tmp_path("empty.off"), ASM_E_FORMAT, "empty.off", NULL);
  write_text(tmp_path("empty.ply"), "");
  expect_read_fails(tmp_path("empty.ply"), ASM_E_FORMAT, "empty.ply", NULL);
  write_text(tmp_path("empty.drc"), "");
  expect_read_fails(tmp_path("empty.drc"), ASM_E_FORMAT, "empty.drc", NULL);
  asm_params_destroy(ascii);
  asm_mesh_destroy(m);
}

static void test_wrong_magic(void **state) {
  (void)state;
  write_text(tmp_path("magic.off"), "OFX\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
                                    "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  expect_read_fails(tmp_path("magic.off"), ASM_E_FORMAT, "magic.off", NULL);
  write_text(tmp_path("magic.ply"), "plx\nformat ascii 1.0\nelement vertex 0\nend_header\n");
  expect_read_fails(tmp_path("magic.ply"), ASM_E_FORMAT, "magic.ply", NULL);
  write_text(tmp_path("magic.drc"), "DRECO this is not a draco file at all.............");
  expect_read_fails(tmp_path("magic.drc"), ASM_E_FORMAT, "magic.drc", NULL);
  /* A PLY file given to the OBJ reader is rejected too (unknown records are
   * ignored, so there is simply no mesh). */
  write_text(tmp_path("ply_as.obj"), "ply\nformat ascii 1.0\nend_header\n");
  {
    asm_mesh *b = (asm_mesh *)TU_POISON;
    const asm_status st = asm_mesh_read(&b, tmp_path("ply_as.obj"), ASM_FORMAT_AUTO, NULL);
    assert_true(st == ASM_E_FORMAT || st == ASM_E_INVALID_MESH);
    assert_null(b);
  }
  /* The tetrahedron as a correct OFF for comparison: it reads. */
  write_text(tmp_path("good.off"), "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
                                   "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  {
    asm_mesh *b = NULL;
    TU_OK(asm_mesh_read(&b, tmp_path("good.off"), ASM_FORMAT_AUTO, NULL));
    asm_mesh_destroy(b);
  }
}

static void test_format_error_names_line(void **state) {
  (void)state;
  write_text(tmp_path("badnum.obj"), "# tetrahedron\nv 0 0 0\nv 1 0 zz\nv 0 1 0\nv 0 0 1\n"
                                     "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
  expect_read_fails(tmp_path("badnum.obj"), ASM_E_FORMAT, "badnum.obj:3", NULL);
  write_text(tmp_path("badidx.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"
                                     "f 1 3 2\nf 1 2 9\nf 1 4 3\nf 2 3 4\n");
  expect_read_fails(tmp_path("badidx.obj"), ASM_E_FORMAT, "badidx.obj:6", NULL);
  write_text(tmp_path("badnum.off"), "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 nan?\n0 0 1\n"
                                     "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  expect_read_fails(tmp_path("badnum.off"), ASM_E_FORMAT, "badnum.off:5", NULL);
  /* A valid file holding an invalid mesh: the message names the file and
   * the offending element. */
  write_text(tmp_path("dup.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"
                                   "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\nf 2 3 1\n");
  expect_read_fails(tmp_path("dup.obj"), ASM_E_INVALID_MESH, "dup.obj", NULL);
  write_text(tmp_path("inward.off"), "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
                                     "3 0 1 2\n3 0 3 1\n3 0 2 3\n3 1 3 2\n");
  expect_read_fails(tmp_path("inward.off"), ASM_E_INVALID_MESH, "inward", NULL);
  write_text(tmp_path("nanv.obj"), "v 0 0 0\nv 1 0 0\nv 0 nan 0\nv 0 0 1\n"
                                   "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
  {
    /* "nan" is either refused by the parser or by the mesh check. */
    asm_mesh *b = (asm_mesh *)TU_POISON;
    const asm_status st = asm_mesh_read(&b, tmp_path("nanv.obj"), ASM_FORMAT_AUTO, NULL);
    assert_true(st == ASM_E_FORMAT || st == ASM_E_INVALID_MESH);
    assert_null(b);
    assert_non_null(strstr(asm_last_error(), "nanv.obj"));
  }
}

static const char *huge_ply_header(const char *format, const char *count) {
  static char buf[512];
  snprintf(buf, sizeof buf,
           "ply\nformat %s 1.0\nelement vertex %s\nproperty double x\n"
           "property double y\nproperty double z\nelement face 4\n"
           "property list uchar int vertex_indices\nend_header\n",
           format, count);
  return buf;
}

static void test_huge_header_counts(void **state) {
  /* Header counts far beyond the cap or the file's size: refused quickly
   * (expect_read_fails checks < 2 s) with LIMIT or FORMAT, not by trying to
   * allocate (which would give ASM_E_OUT_OF_MEMORY or take long). */
  static const char *formats[3] = {"binary_little_endian", "binary_big_endian", "ascii"};
  int k;
  (void)state;
  for (k = 0; k < 3; ++k) {
    char name[64];
    asm_mesh *b = (asm_mesh *)TU_POISON;
    asm_status st;
    double t0;
    char text[600];
    snprintf(name, sizeof name, "huge_%d.ply", k);
    snprintf(text, sizeof text, "%s0 0 0 1 0 0\n", huge_ply_header(formats[k], "1000000000000"));
    write_text(tmp_path(name), text);
    t0 = now_seconds();
    st = asm_mesh_read(&b, tmp_path(name), ASM_FORMAT_AUTO, NULL);
    assert_true(now_seconds() - t0 < 2.0);
    if (st != ASM_E_LIMIT && st != ASM_E_FORMAT)
      fail_msg("%s: got %s (%s)", name, asm_status_string(st), asm_last_error());
    assert_null(b);
    assert_non_null(strstr(asm_last_error(), name));
  }
  /* The same in OFF. */
  write_text(tmp_path("huge.off"), "OFF\n1000000000000 4 0\n0 0 0\n");
  {
    asm_mesh *b = (asm_mesh *)TU_POISON;
    const asm_status st = asm_mesh_read(&b, tmp_path("huge.off"), ASM_FORMAT_AUTO, NULL);
    assert_true(st == ASM_E_LIMIT || st == ASM_E_FORMAT);
    assert_null(b);
  }
  /* A face count of 10^12, and 2^64 - 1. */
  write_text(tmp_path("huge_faces.ply"),
             "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty double x\n"
             "property double y\nproperty double z\nelement face 1000000000000\n"
             "property list uchar int vertex_indices\nend_header\n");
  {
    asm_mesh *b = (asm_mesh *)TU_POISON;
    const asm_status st = asm_mesh_read(&b, tmp_path("huge_faces.ply"), ASM_FORMAT_AUTO, NULL);
    assert_true(st == ASM_E_LIMIT || st == ASM_E_FORMAT);
    assert_null(b);
  }
  write_text(tmp_path("huge_u64.ply"), huge_ply_header("ascii", "18446744073709551615"));
  {
    asm_mesh *b = (asm_mesh *)TU_POISON;
    const asm_status st = asm_mesh_read(&b, tmp_path("huge_u64.ply"), ASM_FORMAT_AUTO, NULL);
    assert_true(st == ASM_E_LIMIT || st == ASM_E_FORMAT);
    assert_null(b);
  }
}

static void test_count_beyond_file_size_does_not_allocate(void **state) {
  /* 1.9e7 vertices is under the default cap (2e7) but a 200-byte file cannot
   * hold them. The reader must refuse before allocating: run it in a child
   * whose address space is capped at +256 MiB, where allocating the 456 MB
   * of coordinates would fail with ASM_E_OUT_OF_MEMORY. */
  pid_t pid;
  int status = 0;
  const char *preload = getenv("LD_PRELOAD");
  (void)state;
  if (preload && strstr(preload, "vgpreload")) {
    /* Under valgrind an address-space cap starves valgrind itself. */
    skip();
  }
  write_text(tmp_path("big_count.ply"), huge_ply_header("binary_little_endian", "19000000"));
  pid = fork();
  assert_true(pid >= 0);
  if (pid == 0) {
    struct rlimit rl;
    asm_mesh *b = NULL;
    asm_status st;
    long vm_kb = 0;
    FILE *f = fopen("/proc/self/status", "r");
    char line[256];
    while (f && fgets(line, sizeof line, f))
      if (strncmp(line, "VmSize:", 7) == 0) vm_kb = atol(line + 7);
    if (f) fclose(f);
    rl.rlim_cur = rl.rlim_max = (rlim_t)(vm_kb + 256L * 1024L) * 1024u;
    if (vm_kb > 0) setrlimit(RLIMIT_AS, &rl);
    st = asm_mesh_read(&b, tmp_path("big_count.ply"), ASM_FORMAT_AUTO, NULL);
    _exit(st == ASM_E_FORMAT || st == ASM_E_LIMIT ? 0 : (st == ASM_E_OUT_OF_MEMORY ? 2 : 3));
  }
  assert_int_equal(waitpid(pid, &status, 0), pid);
  assert_true(WIFEXITED(status));
  if (WEXITSTATUS(status) == 2) fail_msg("the reader allocated for the header's count");
  assert_int_equal(WEXITSTATUS(status), 0);
}

static void test_read_respects_node_cap(void **state) {
  asm_mesh *m = test_mesh(0); /* 162 vertices */
  asm_params *p = params_with(ASM_PARAM_MAX_VERTICES, 100);
  static const char *names[4] = {"cap.obj", "cap.off", "cap.ply", "cap.drc"};
  int k;
  (void)state;
  for (k = 0; k < 4; ++k) {
    TU_OK(asm_mesh_write(m, tmp_path(names[k]), ASM_FORMAT_AUTO, NULL));
    expect_read_fails(tmp_path(names[k]), ASM_E_LIMIT, names[k], p);
  }
  {
    void *buf = NULL;
    size_t n = 0;
    asm_mesh *b = (asm_mesh *)TU_POISON;
    TU_OK(asm_mesh_encode(&buf, &n, m, NULL));
    TU_EXPECT_ERROR(asm_mesh_decode(&b, buf, n, p), ASM_E_LIMIT, NULL);
    assert_null(b);
    asm_free(buf);
  }
  asm_params_destroy(p);
  asm_mesh_destroy(m);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_obj_off_round_trip),
      cmocka_unit_test(test_ply_round_trip),
      cmocka_unit_test(test_draco_exact),
      cmocka_unit_test(test_extreme_field_values),
      cmocka_unit_test(test_draco_quantized),
      cmocka_unit_test(test_vtp_write),
      cmocka_unit_test(test_encode_decode),
      cmocka_unit_test(test_decode_garbage),
      cmocka_unit_test(test_foreign_files),
      cmocka_unit_test(test_series),
      cmocka_unit_test(test_series_bad_create),
      cmocka_unit_test(test_missing_file_and_bad_arguments),
      cmocka_unit_test(test_unknown_extension),
      cmocka_unit_test(test_truncated_files),
      cmocka_unit_test(test_wrong_magic),
      cmocka_unit_test(test_format_error_names_line),
      cmocka_unit_test(test_huge_header_counts),
      cmocka_unit_test(test_count_beyond_file_size_does_not_allocate),
      cmocka_unit_test(test_read_respects_node_cap),
      cmocka_unit_test(test_library_prints_nothing), /* after the files it reads exist */
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
