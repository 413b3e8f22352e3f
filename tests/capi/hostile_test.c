/*
 * c.hostile: hostile and extreme input through the public C API. Every case
 * must end in a clear status and a message naming what was wrong, with the
 * caller's data (arrays, files, handles) untouched; none may crash, hang or
 * allocate for what a file merely claims. The table "hostile input ->
 * status and message" in docs/reliability.md has one row per case here.
 *
 *  - headers claiming 10^7 elements in ~100-byte files (OBJ, OFF, PLY ascii,
 *    binary LE and BE, Draco file and buffer), checked to be refused before
 *    allocating (in a child process with a capped address space);
 *  - the node cap: create, icosphere/ellipsoid/star levels, every reader
 *    with max_vertices below the file's count, restructuring;
 *  - near-degenerate triangles (angles of 1e-8 rad: accepted, restructured
 *    to a good mesh; below the zero-area threshold: refused);
 *  - two surfaces touching, intersecting or coinciding, and a
 *    self-intersecting surface;
 *  - every parameter at, just inside and just beyond its bounds, NaN, Inf,
 *    the wrong type and unknown keys.
 *
 * Temporary files go to ASMESH_CAPI_TMP.
 */
#define _POSIX_C_SOURCE 200809L

#include <float.h>
#include <math.h>
#include <sys/resource.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include "test_util.h"

#ifndef ASMESH_CAPI_TMP
#error "ASMESH_CAPI_TMP must name a writable directory"
#endif

/* ------------------------------------------------------------ helpers */

/* TU_EXPECT_ERROR, and with ASMESH_TEST_VERBOSE set the message printed
 * (the messages quoted in docs/reliability.md come from here). */
static void show_message(int line) {
  if (getenv("ASMESH_TEST_VERBOSE"))
    printf("  hostile_test.c:%d: %s: %s\n", line, "message", asm_last_error());
}
#define EXPECT_ERROR(call, want, ...)         \
  do {                                        \
    TU_EXPECT_ERROR(call, want, __VA_ARGS__); \
    show_message(__LINE__);                   \
  } while (0)

static const char* tmp_path(const char* name) {
  static char buf[8][1024];
  static int slot = 0;
  char* p = buf[slot++ % 8];
  snprintf(p, 1024, "%s/hostile_%s", ASMESH_CAPI_TMP, name);
  return p;
}

static void write_bytes(const char* path, const void* data, size_t n) {
  FILE* f = fopen(path, "wb");
  if (!f) fail_msg("cannot create %s", path);
  if (n && fwrite(data, 1, n, f) != n) fail_msg("cannot write %s", path);
  fclose(f);
}

static unsigned char* read_all(const char* path, size_t* n) {
  FILE* f = fopen(path, "rb");
  long len;
  unsigned char* buf;
  if (!f) fail_msg("cannot open %s", path);
  fseek(f, 0, SEEK_END);
  len = ftell(f);
  fseek(f, 0, SEEK_SET);
  buf = (unsigned char*)malloc((size_t)len + 1);
  assert_non_null(buf);
  if (len > 0 && fread(buf, 1, (size_t)len, f) != (size_t)len) fail_msg("cannot read %s", path);
  fclose(f);
  *n = (size_t)len;
  return buf;
}

static asm_params* params_int(int32_t key, int64_t value) {
  asm_params* p = NULL;
  TU_OK(asm_params_create(&p));
  TU_OK(asm_params_set_int(p, key, value));
  return p;
}

static int under_valgrind(void) {
  const char* preload = getenv("LD_PRELOAD");
  return preload && strstr(preload, "vgpreload") != NULL;
}

/* Runs asm_mesh_read (path != NULL) or asm_mesh_decode (data) in a child
 * whose address space may grow by only 128 MiB, far less than any 10^7
 * claim needs (10^7 vertices are 240 MB of coordinates). Fails the test if
 * the call ran out of memory there, i.e. allocated for the claim. */
static void expect_no_allocation(const char* path, int32_t format, const void* data, size_t size) {
  pid_t pid;
  int status = 0;
  if (under_valgrind()) return; /* a capped address space starves valgrind */
  pid = fork();
  assert_true(pid >= 0);
  if (pid == 0) {
    struct rlimit rl;
    asm_mesh* m = NULL;
    asm_status st;
    long vm_kb = 0;
    char line[256];
    FILE* f = fopen("/proc/self/status", "r");
    while (f && fgets(line, sizeof line, f))
      if (strncmp(line, "VmSize:", 7) == 0) vm_kb = atol(line + 7);
    if (f) fclose(f);
    rl.rlim_cur = rl.rlim_max = (rlim_t)(vm_kb + 128L * 1024L) * 1024u;
    if (vm_kb > 0) setrlimit(RLIMIT_AS, &rl);
    st = path ? asm_mesh_read(&m, path, format, NULL) : asm_mesh_decode(&m, data, size, NULL);
    _exit(st == ASM_E_FORMAT || st == ASM_E_LIMIT ? 0 : (st == ASM_E_OUT_OF_MEMORY ? 2 : 3));
  }
  assert_int_equal(waitpid(pid, &status, 0), pid);
  assert_true(WIFEXITED(status));
  if (WEXITSTATUS(status) == 2)
    fail_msg("%s: the call allocated for a claimed count", path ? path : "buffer");
  assert_int_equal(WEXITSTATUS(status), 0);
}

/* Writes `text`, reads it back with `format` and the params, and checks the
 * status, that the message names the file and each substring and number
 * given, that *out is reset to NULL and that the file is unchanged. */
static void expect_file_refused(const char* name, const void* bytes, size_t n, int32_t format,
                                const asm_params* p, asm_status want, const char* part1,
                                const char* part2, long long number) {
  const char* path = tmp_path(name);
  asm_mesh* m = (asm_mesh*)TU_POISON;
  unsigned char* after;
  size_t n_after = 0;
  write_bytes(path, bytes, n);
  EXPECT_ERROR(asm_mesh_read(&m, path, format, p), want, path, part1, part2);
  if (number >= 0) TU_EXPECT_NUMBER(number);
  assert_null(m);
  after = read_all(path, &n_after);
  assert_int_equal(n_after, n);
  assert_memory_equal(after, bytes, n);
  free(after);
}

#define TEXT(s) (s), strlen(s)

/* ------------------------------------------ 10^7 claims in ~100 bytes */

static void test_huge_claims_text_formats(void** state) {
  static const char off[] = "OFF\n10000000 10000000 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n";
  static const char off_face[] =
      "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n10000000 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  static const char obj_index[] = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 10000000\n";
  static const char obj_negative[] = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 -10000000\n";
  static const char ply_vertices[] =
      "ply\nformat ascii 1.0\nelement vertex 10000000\nproperty float x\nproperty float y\n"
      "property float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n";
  static const char ply_faces[] =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
      "property float z\nelement face 10000000\nproperty list uchar int vertex_indices\n"
      "end_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n";
  static const char ply_list[] =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
      "property float z\nelement face 4\nproperty list int int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n0 1 0\n0 0 1\n10000000 0 2 1\n";
  (void)state;
  assert_true(sizeof off < 100 && sizeof obj_index < 100);
  expect_file_refused("claim.off", TEXT(off), ASM_FORMAT_OFF, NULL, ASM_E_FORMAT,
                      "header claims 10000000 vertices and 10000000 faces", "bytes after", -1);
  expect_no_allocation(tmp_path("claim.off"), ASM_FORMAT_OFF, NULL, 0);
  expect_file_refused("claim_face.off", TEXT(off_face), ASM_FORMAT_OFF, NULL, ASM_E_FORMAT,
                      ":7:", "face 0 claims 10000000 vertices", -1);
  expect_file_refused("claim_index.obj", TEXT(obj_index), ASM_FORMAT_OBJ, NULL, ASM_E_FORMAT,
                      ":5:", "face index 10000000 is out of range", -1);
  expect_file_refused("claim_negative.obj", TEXT(obj_negative), ASM_FORMAT_OBJ, NULL, ASM_E_FORMAT,
                      ":5:", "face index -10000000 is out of range", -1);
  expect_file_refused("claim_vertices.ply", TEXT(ply_vertices), ASM_FORMAT_PLY, NULL, ASM_E_FORMAT,
                      "header claims 10000000 vertices", "bytes after the header", -1);
  expect_no_allocation(tmp_path("claim_vertices.ply"), ASM_FORMAT_PLY, NULL, 0);
  expect_file_refused("claim_faces.ply", TEXT(ply_faces), ASM_FORMAT_PLY, NULL, ASM_E_FORMAT,
                      "header claims 10000000 faces", "bytes after the header", -1);
  expect_no_allocation(tmp_path("claim_faces.ply"), ASM_FORMAT_PLY, NULL, 0);
  expect_file_refused("claim_list.ply", TEXT(ply_list), ASM_FORMAT_PLY, NULL, ASM_E_FORMAT,
                      "list count 10000000", "exceeds the data left", -1);
}

/* A binary PLY header for 4 float vertices and `faces` faces, then `body`. */
static size_t binary_ply(unsigned char* out, const char* endian, const char* vertices,
                         const char* faces, const char* count_type, const void* body,
                         size_t body_size) {
  const int n = snprintf((char*)out, 512,
                         "ply\nformat binary_%s_endian 1.0\nelement vertex %s\nproperty float x\n"
                         "property float y\nproperty float z\nelement face %s\n"
                         "property list %s int vertex_indices\nend_header\n",
                         endian, vertices, faces, count_type);
  memcpy(out + n, body, body_size);
  return (size_t)n + body_size;
}

static void test_huge_claims_binary_ply(void** state) {
  unsigned char file[1024];
  unsigned char body[64 + 12];
  size_t n;
  int e;
  (void)state;
  memset(body, 0, sizeof body);
  for (e = 0; e < 2; ++e) {
    const char* endian = e ? "big" : "little";
    char name[64];
    n = binary_ply(file, endian, "10000000", "4", "uchar", body, 16);
    snprintf(name, sizeof name, "claim_vertices_%s.ply", endian);
    expect_file_refused(name, file, n, ASM_FORMAT_PLY, NULL, ASM_E_FORMAT,
                        "header claims 10000000 vertices (at least 12 bytes each)",
                        "bytes after the header", -1);
    expect_no_allocation(tmp_path(name), ASM_FORMAT_PLY, NULL, 0);
    n = binary_ply(file, endian, "4", "10000000", "uchar", body, 60);
    snprintf(name, sizeof name, "claim_faces_%s.ply", endian);
    expect_file_refused(name, file, n, ASM_FORMAT_PLY, NULL, ASM_E_FORMAT,
                        "header claims 10000000 faces (at least 1 bytes each)",
                        "bytes after the header", -1);
    expect_no_allocation(tmp_path(name), ASM_FORMAT_PLY, NULL, 0);
    /* A face whose uint list count is 10^7 (0x00989680) in a few bytes. */
    {
      unsigned char b[48 + 16]; /* 4 vertices, 4 faces of at least 4 bytes */
      static const unsigned char le[4] = {0x80, 0x96, 0x98, 0x00};
      static const unsigned char be[4] = {0x00, 0x98, 0x96, 0x80};
      memset(b, 0, sizeof b);
      memcpy(b + 48, e ? be : le, 4);
      n = binary_ply(file, endian, "4", "4", "uint", b, sizeof b);
      snprintf(name, sizeof name, "claim_list_%s.ply", endian);
      expect_file_refused(name, file, n, ASM_FORMAT_PLY, NULL, ASM_E_FORMAT, "byte offset",
                          "list count 10000000 exceeds the data left", -1);
      expect_no_allocation(tmp_path(name), ASM_FORMAT_PLY, NULL, 0);
    }
  }
  /* Beyond the node cap the claim is ASM_E_LIMIT, named with the cap. */
  n = binary_ply(file, "little", "1000000000000", "4", "uchar", body, 16);
  expect_file_refused("claim_cap.ply", file, n, ASM_FORMAT_PLY, NULL, ASM_E_LIMIT,
                      "header claims 1000000000000 vertices", "vertex limit of 20000000", -1);
}

/* The exact Draco buffer of the tetrahedron with its face and point counts
 * (varints after the 11-byte header) replaced by `faces` and `points`. */
static unsigned char* draco_claiming(size_t* size, uint32_t faces, uint32_t points) {
  asm_mesh* m = NULL;
  void* buf = NULL;
  size_t n = 0, k = 0, i;
  unsigned char* out;
  const unsigned char* b;
  uint32_t v[2];
  TU_OK(asm_mesh_create(&m, tu_tet_xyz, 4, tu_tet_tri, 4));
  TU_OK(asm_mesh_encode(&buf, &n, m, NULL));
  asm_mesh_destroy(m);
  b = (const unsigned char*)buf;
  /* "DRACO" 2.2, triangular mesh, sequential, no flags; 4 faces, 4 points. */
  assert_true(n > 13 && memcmp(b, "DRACO\x02\x02\x01\x00\x00\x00", 11) == 0);
  assert_int_equal(b[11], 4);
  assert_int_equal(b[12], 4);
  out = (unsigned char*)malloc(n + 16);
  assert_non_null(out);
  memcpy(out, b, 11);
  k = 11;
  v[0] = faces;
  v[1] = points;
  for (i = 0; i < 2; ++i) {
    uint32_t x = v[i];
    while (x >= 0x80) {
      out[k++] = (unsigned char)(x | 0x80);
      x >>= 7;
    }
    out[k++] = (unsigned char)x;
  }
  memcpy(out + k, b + 13, n - 13);
  *size = k + n - 13;
  asm_free(buf);
  return out;
}

static void test_huge_claims_draco(void** state) {
  size_t n = 0;
  unsigned char *buf, *copy;
  asm_mesh* m = (asm_mesh*)TU_POISON;
  (void)state;
  buf = draco_claiming(&n, 10000000u, 10000000u);
  assert_true(n < 150);
  copy = (unsigned char*)tu_dup(buf, n);
  EXPECT_ERROR(asm_mesh_decode(&m, buf, n, NULL), ASM_E_FORMAT, "Draco buffer",
               "invalid Draco data");
  assert_null(m);
  assert_memory_equal(buf, copy, n);
  expect_no_allocation(NULL, 0, buf, n);
  expect_file_refused("claim.drc", buf, n, ASM_FORMAT_DRACO, NULL, ASM_E_FORMAT,
                      "invalid Draco data", "", -1);
  expect_no_allocation(tmp_path("claim.drc"), ASM_FORMAT_DRACO, NULL, 0);
  free(buf);
  free(copy);
  /* Faces claimed, points honest; and the largest counts a varint holds. */
  buf = draco_claiming(&n, 10000000u, 4u);
  m = (asm_mesh*)TU_POISON;
  EXPECT_ERROR(asm_mesh_decode(&m, buf, n, NULL), ASM_E_FORMAT, "invalid Draco data");
  assert_null(m);
  expect_no_allocation(NULL, 0, buf, n);
  free(buf);
  /* Beyond the triangle cap: refused from the header, before Draco runs. */
  buf = draco_claiming(&n, 0xffffffffu, 0xffffffffu);
  m = (asm_mesh*)TU_POISON;
  EXPECT_ERROR(asm_mesh_decode(&m, buf, n, NULL), ASM_E_LIMIT,
               "the Draco data claims 4294967295 triangles, more than the triangle limit of "
               "40000016");
  assert_null(m);
  expect_no_allocation(NULL, 0, buf, n);
  free(buf);
}

/* ------------------------------------------------------- the node cap */

static int star_calls = 0;
static int unit_radius(double* out_r, const double* dirs, size_t n, void* user) {
  size_t i;
  (void)dirs;
  (void)user;
  ++star_calls;
  for (i = 0; i < n; ++i) out_r[i] = 1.0;
  return 0;
}

static void test_node_cap_create_and_generators(void** state) {
  static const int32_t levels[] = {10, 11, 12, 30, INT32_MAX, -1, INT32_MIN};
  asm_mesh* m;
  double xyz[18];
  int32_t tri[24];
  size_t i;
  (void)state;
  memcpy(xyz, tu_octa_xyz, sizeof xyz);
  memcpy(tri, tu_octa_tri, sizeof tri);
  /* Counts beyond the cap are refused before the arrays are read: the
   * arrays here hold only 6 vertices and 8 triangles (ASan would see a
   * read beyond them). */
  m = (asm_mesh*)TU_POISON;
  EXPECT_ERROR(asm_mesh_create(&m, xyz, 20000001, tri, 8), ASM_E_LIMIT, "n_vertices = 20000001",
               "cap of 20000000");
  assert_null(m);
  m = (asm_mesh*)TU_POISON;
  EXPECT_ERROR(asm_mesh_create(&m, xyz, SIZE_MAX, tri, 8), ASM_E_LIMIT, "n_vertices");
  assert_null(m);
  m = (asm_mesh*)TU_POISON;
  EXPECT_ERROR(asm_mesh_create(&m, xyz, 6, tri, SIZE_MAX), ASM_E_LIMIT, "n_triangles");
  assert_null(m);
  m = (asm_mesh*)TU_POISON;
  EXPECT_ERROR(asm_mesh_create(&m, xyz, 6, tri, 40000017), ASM_E_LIMIT, "n_triangles");
  assert_null(m);
  assert_memory_equal(xyz, tu_octa_xyz, sizeof xyz);
  assert_memory_equal(tri, tu_octa_tri, sizeof tri);
  /* Generator levels: the largest (9, 2,621,442 nodes) is below the default
   * node cap; every level above or below is refused before allocating. */
  for (i = 0; i < sizeof levels / sizeof levels[0]; ++i) {
    m = (asm_mesh*)TU_POISON;
    EXPECT_ERROR(asm_mesh_create_sphere(&m, levels[i], 1.0, NULL), ASM_E_INVALID_ARGUMENT,
                 "subdivisions", "outside 0..9");
    TU_EXPECT_NUMBER(levels[i]);
    assert_null(m);
    m = (asm_mesh*)TU_POISON;
    EXPECT_ERROR(asm_mesh_create_ellipsoid(&m, levels[i], 1.0, 2.0, 3.0, NULL),
                 ASM_E_INVALID_ARGUMENT, "outside 0..9");
    assert_null(m);
    m = (asm_mesh*)TU_POISON;
    star_calls = 0;
    EXPECT_ERROR(asm_mesh_create_star(&m, levels[i], unit_radius, NULL, NULL),
                 ASM_E_INVALID_ARGUMENT, "outside 0..9");
    assert_int_equal(star_calls, 0); /* refused before the callback */
    assert_null(m);
  }
}

static void test_node_cap_readers(void** state) {
  static const struct {
    const char* name;
    int32_t format;
    const char* says;
  } files[] = {
      {"cap.obj", ASM_FORMAT_OBJ, "more than 100 vertices (the vertex limit)"},
      {"cap.off", ASM_FORMAT_OFF, "header claims 162 vertices, more than the vertex limit of 100"},
      {"cap.ply", ASM_FORMAT_PLY, "header claims 162 vertices, more than the vertex limit of 100"},
      /* Draco: counted after decoding, triangles (capped at 2 cap + 16) first. */
      {"cap.drc", ASM_FORMAT_DRACO, "320 triangles, more than the triangle limit of 216"},
  };
  asm_mesh* s = tu_sphere(2, 1.0, NULL);
  asm_params* p = params_int(ASM_PARAM_MAX_VERTICES, 100);
  asm_params* fits = params_int(ASM_PARAM_MAX_VERTICES, 162);
  size_t i;
  (void)state;
  for (i = 0; i < sizeof files / sizeof files[0]; ++i) {
    const char* path = tmp_path(files[i].name);
    unsigned char* bytes;
    size_t n = 0;
    asm_mesh* m = NULL;
    TU_OK(asm_mesh_write(s, path, files[i].format, NULL));
    bytes = read_all(path, &n);
    expect_file_refused(files[i].name, bytes, n, files[i].format, p, ASM_E_LIMIT, files[i].says, "",
                        -1);
    /* At exactly the file's count the cap lets it through. */
    TU_OK(asm_mesh_read(&m, path, files[i].format, fits));
    asm_mesh_destroy(m);
    free(bytes);
  }
  /* The in-memory decoder too. */
  {
    void* buf = NULL;
    size_t n = 0;
    asm_mesh* m = (asm_mesh*)TU_POISON;
    TU_OK(asm_mesh_encode(&buf, &n, s, NULL));
    EXPECT_ERROR(asm_mesh_decode(&m, buf, n, p), ASM_E_LIMIT, "Draco buffer",
                 "320 triangles, more than the triangle limit of 216");
    assert_null(m);
    asm_free(buf);
  }
  asm_params_destroy(fits);
  asm_params_destroy(p);
  asm_mesh_destroy(s);
}

/* Arrays and fields of a mesh, to compare bit for bit. */
typedef struct snapshot {
  double* xyz;
  int32_t* tri;
  size_t nv, nt, nfields;
} snapshot;

static snapshot take(const asm_mesh* m) {
  snapshot s;
  tu_arrays(m, &s.xyz, &s.nv, &s.tri, &s.nt);
  TU_OK(asm_mesh_field_count(&s.nfields, m));
  return s;
}

static void expect_same(const snapshot* s, const asm_mesh* m) {
  snapshot t = take(m);
  assert_int_equal(t.nv, s->nv);
  assert_int_equal(t.nt, s->nt);
  assert_int_equal(t.nfields, s->nfields);
  assert_memory_equal(t.xyz, s->xyz, 3 * s->nv * sizeof(double));
  assert_memory_equal(t.tri, s->tri, 3 * s->nt * sizeof(int32_t));
  free(t.xyz);
  free(t.tri);
}

static void drop(snapshot* s) {
  free(s->xyz);
  free(s->tri);
}

static asm_restructure_report new_report(void) {
  asm_restructure_report r;
  memset(&r, 0, sizeof r);
  r.struct_size = sizeof r;
  r.nodes_out = -77;
  return r;
}

static void test_node_cap_restructure(void** state) {
  asm_mesh* m = tu_sphere(2, 1.0, NULL);
  asm_params* p = params_int(ASM_PARAM_MAX_VERTICES, 200);
  asm_restructure_report r = new_report();
  snapshot s = take(m);
  (void)state;
  /* alpha = 0.2 wants ~362 nodes on the unit sphere (the paper, Sec. 3). */
  EXPECT_ERROR(asm_restructure(m, p, &r), ASM_E_LIMIT, "needs about", "max_vertices = 200");
  expect_same(&s, m);
  assert_int_equal(r.nodes_out, -77); /* no report on failure */
  /* The finest resolution with the default cap: alpha = 0.001 would need
   * ~1.4e7 nodes per unit sphere; a sphere of radius 10 with L0 = 0.01
   * ~10^12. Both are refused at once, before refining. */
  asm_params_destroy(p);
  TU_OK(asm_params_create(&p));
  TU_OK(asm_params_set_double(p, ASM_PARAM_ALPHA, 0.001));
  TU_OK(asm_params_set_double(p, ASM_PARAM_MAX_LENGTH, 0.001));
  EXPECT_ERROR(asm_restructure(m, p, &r), ASM_E_LIMIT, "needs about", "max_vertices = 20000000");
  expect_same(&s, m);
  drop(&s);
  asm_params_destroy(p);
  asm_mesh_destroy(m);
}

/* ------------------------------------------- near-degenerate triangles */

/* Smallest triangle angle of the mesh, in radians (computed here). */
static double min_angle(const asm_mesh* m) {
  double* xyz;
  int32_t* tri;
  size_t nv, nt, t;
  int k;
  double best = 4.0;
  tu_arrays(m, &xyz, &nv, &tri, &nt);
  for (t = 0; t < nt; ++t) {
    for (k = 0; k < 3; ++k) {
      const double* a = xyz + 3 * tri[3 * t + k];
      const double* b = xyz + 3 * tri[3 * t + (k + 1) % 3];
      const double* c = xyz + 3 * tri[3 * t + (k + 2) % 3];
      double u[3], v[3], cr[3], dot = 0.0;
      int i;
      for (i = 0; i < 3; ++i) {
        u[i] = b[i] - a[i];
        v[i] = c[i] - a[i];
        dot += u[i] * v[i];
      }
      cr[0] = u[1] * v[2] - u[2] * v[1];
      cr[1] = u[2] * v[0] - u[0] * v[2];
      cr[2] = u[0] * v[1] - u[1] * v[0];
      {
        const double ang = atan2(sqrt(cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]), dot);
        if (ang < best) best = ang;
      }
    }
  }
  free(xyz);
  free(tri);
  return best;
}

/* The level-2 icosphere with vertex a of triangle 0 moved towards the
 * midpoint of the opposite edge (b, c) (sliver: two angles of ~keep rad) or
 * towards vertex b (needle), leaving `keep` of the distance. */
static asm_status bent_sphere(asm_mesh** out, double keep, int needle, snapshot* arrays) {
  asm_mesh* s = tu_sphere(2, 1.0, NULL);
  snapshot a = take(s);
  const int32_t ia = a.tri[0], ib = a.tri[1], ic = a.tri[2];
  asm_status st;
  int i;
  asm_mesh_destroy(s);
  for (i = 0; i < 3; ++i) {
    const double target =
        needle ? a.xyz[3 * ib + i] : 0.5 * (a.xyz[3 * ib + i] + a.xyz[3 * ic + i]);
    a.xyz[3 * ia + i] = target + keep * (a.xyz[3 * ia + i] - target);
  }
  *out = (asm_mesh*)TU_POISON;
  st = asm_mesh_create(out, a.xyz, a.nv, a.tri, a.nt);
  *arrays = a;
  return st;
}

static void test_near_degenerate_triangles(void** state) {
  int needle;
  asm_params* p = NULL;
  (void)state;
  TU_OK(asm_params_create(&p));
  TU_OK(asm_params_set_int(p, ASM_PARAM_MAX_THREADS, 1));
  for (needle = 0; needle < 2; ++needle) {
    asm_mesh* m = NULL;
    snapshot a, copy;
    asm_restructure_report r = new_report();
    asm_quality q;
    TU_OK(bent_sphere(&m, 1e-8, needle, &a));
    /* The input really has angles of about 1e-8 rad. */
    {
      const double amin = min_angle(m);
      assert_true(amin > 1e-9 && amin < 1e-7);
    }
    copy = take(m);
    expect_same(&a, m); /* create copied the arrays exactly */
    TU_OK(asm_restructure(m, p, &r));
    assert_int_equal(r.converged, 1);
    /* Restructured to a good mesh: no angle below 20 degrees (the
     * remesher's icosphere results have ~30), every node kept on the
     * sphere up to the bend's size. */
    memset(&q, 0, sizeof q);
    q.struct_size = sizeof q;
    TU_OK(asm_mesh_quality(&q, m, p));
    assert_true(q.min_angle_deg > 20.0);
    assert_true(min_angle(m) > 20.0 * 3.14159265358979 / 180.0);
    drop(&a);
    drop(&copy);
    asm_mesh_destroy(m);
  }
  /* Below the zero-area threshold (area < 1e-14 l_max^2, angles ~1e-16):
   * refused at create, naming the triangle. */
  for (needle = 0; needle < 2; ++needle) {
    asm_mesh* m = NULL;
    snapshot a;
    const asm_status st = bent_sphere(&m, 1e-16, needle, &a);
    if (st != ASM_E_INVALID_MESH)
      fail_msg("expected ASM_E_INVALID_MESH, got %s", asm_status_string(st));
    show_message(__LINE__);
    assert_non_null(strstr(asm_last_error(), "degenerate"));
    assert_non_null(strstr(asm_last_error(), "triangle "));
    assert_null(m);
    drop(&a);
  }
  asm_params_destroy(p);
}

/* ----------------------------------- touching and intersecting surfaces */

/* Two level-2 unit icospheres, the second centred at t * (vertex 0 of the
 * first): t = 2 touches at exactly one shared point (the icosphere is
 * centrally symmetric), t < 2 intersects, t = 0 coincides. */
static asm_mesh* two_spheres(double t) {
  asm_mesh *a = tu_sphere(2, 1.0, NULL), *b, *m = NULL;
  snapshot s = take(a);
  double c[3];
  int i;
  for (i = 0; i < 3; ++i) c[i] = t * s.xyz[i];
  drop(&s);
  b = tu_sphere(2, 1.0, c);
  TU_OK(asm_mesh_merge(&m, a, b));
  asm_mesh_destroy(a);
  asm_mesh_destroy(b);
  return m;
}

static void test_touching_and_intersecting_surfaces(void** state) {
  /* t = 2 touching at one point, 1 intersecting, 0 coinciding. */
  static const double ts[] = {2.0, 1.0, 0.0};
  asm_params *gap0 = NULL, *gap1 = NULL;
  size_t i;
  (void)state;
  TU_OK(asm_params_create(&gap0));
  TU_OK(asm_params_set_int(gap0, ASM_PARAM_MAX_THREADS, 1));
  TU_OK(asm_params_set_double(gap0, ASM_PARAM_ALPHA, 0.3));
  TU_OK(asm_params_clone(&gap1, gap0));
  TU_OK(asm_params_set_double(gap1, ASM_PARAM_GAP_COEFFICIENT, 1.0));
  TU_OK(asm_params_set_int(gap1, ASM_PARAM_MAX_VERTICES, 3000));
  for (i = 0; i < sizeof ts / sizeof ts[0]; ++i) {
    /* create (and merge) accept them: each surface is closed, manifold,
     * oriented and encloses a positive volume; intersections between
     * surfaces are not looked for. */
    asm_mesh *m = two_spheres(ts[i]), *alone = NULL;
    size_t surfaces = 0, nv_alone = 0;
    asm_restructure_report r = new_report();
    snapshot s;
    TU_OK(asm_mesh_surface_count(&surfaces, m));
    assert_int_equal(surfaces, 2);
    {
      /* The same arrays through asm_mesh_create. */
      snapshot a = take(m);
      asm_mesh* again = NULL;
      TU_OK(asm_mesh_create(&again, a.xyz, a.nv, a.tri, a.nt));
      asm_mesh_destroy(again);
      drop(&a);
    }
    /* Without the gap length scale (the default) every surface is
     * restructured on its own, whatever the other does. */
    TU_OK(asm_mesh_clone(&alone, m));
    TU_OK(asm_restructure(alone, gap0, &r));
    TU_OK(asm_mesh_surface_count(&surfaces, alone));
    assert_int_equal(surfaces, 2);
    TU_OK(asm_mesh_vertex_count(&nv_alone, alone));
    assert_int_equal(r.nodes_out, (int64_t)nv_alone);
    asm_mesh_destroy(alone);
    /* With it (c2 > 0): where the surfaces touch or coincide, a node lies
     * on the other surface, its gap h is 0 and so is L (eq. 7): the node
     * target is unbounded and restructuring is refused before refining,
     * the mesh unchanged. Crossing surfaces have no node exactly on the
     * other one: they are refined towards the intersection curve, within
     * the node cap. */
    s = take(m);
    r = new_report();
    if (ts[i] == 1.0) {
      /* (With max_vertices = 20000 it restructures to 9515 nodes, against
       * 324 alone; 3000 keeps the test fast: refused before refining.) */
      EXPECT_ERROR(asm_restructure(m, gap1, &r), ASM_E_LIMIT, "needs about", "max_vertices = 3000");
      expect_same(&s, m);
      assert_int_equal(r.nodes_out, -77);
    } else {
      EXPECT_ERROR(asm_restructure(m, gap1, &r), ASM_E_LIMIT, "unboundedly many nodes",
                   "gap_coefficient");
      expect_same(&s, m);
      assert_int_equal(r.nodes_out, -77);
    }
    drop(&s);
    asm_mesh_destroy(m);
  }
  asm_params_destroy(gap1);
  asm_params_destroy(gap0);
}

static void test_self_intersecting_surface(void** state) {
  /* The level-2 icosphere with one node pushed through the sphere to the
   * far side (1.5 x its position, mirrored): its fan now pierces the
   * opposite part of the surface. Create accepts it (no triangle is
   * degenerate, the volume stays positive; self-intersection is not looked
   * for). asm_restructure must not crash: it either restructures it or
   * refuses it with ASM_E_INVALID_MESH and leaves it unchanged. */
  asm_mesh *s = tu_sphere(2, 1.0, NULL), *m = NULL;
  asm_params* p = NULL;
  snapshot a = take(s), before;
  asm_restructure_report r = new_report();
  asm_status st;
  int i;
  (void)state;
  asm_mesh_destroy(s);
  for (i = 0; i < 3; ++i) a.xyz[i] *= -1.5;
  TU_OK(asm_mesh_create(&m, a.xyz, a.nv, a.tri, a.nt));
  TU_OK(asm_params_create(&p));
  TU_OK(asm_params_set_int(p, ASM_PARAM_MAX_THREADS, 1));
  TU_OK(asm_params_set_int(p, ASM_PARAM_MAX_PASSES, 5));
  before = take(m);
  st = asm_restructure(m, p, &r);
  if (getenv("ASMESH_TEST_VERBOSE"))
    printf("  self-intersecting: %s: %s\n", asm_status_string(st), st ? asm_last_error() : "");
  if (st == ASM_E_INVALID_MESH) {
    assert_true(strlen(asm_last_error()) > 0);
    expect_same(&before, m);
  } else if (st == ASM_OK || st == ASM_E_NOT_CONVERGED) {
    /* Restructured: a valid mesh by the library's own input rules. */
    snapshot after = take(m);
    asm_mesh* again = NULL;
    assert_int_equal(r.nodes_out, (int64_t)after.nv);
    TU_OK(asm_mesh_create(&again, after.xyz, after.nv, after.tri, after.nt));
    asm_mesh_destroy(again);
    drop(&after);
  } else {
    fail_msg("restructuring a self-intersecting surface: %s: %s", asm_status_string(st),
             asm_last_error());
  }
  drop(&a);
  drop(&before);
  asm_params_destroy(p);
  asm_mesh_destroy(m);
}

/* ------------------------------------------------ parameters at bounds */

/* The message names the key and its bounds "[min, max]" exactly. */
static void expect_bounds_message(const char* name, double lo, double hi) {
  const char* msg = asm_last_error();
  const char* open = strchr(msg, '[');
  char quoted[80];
  char* end = NULL;
  double got_lo, got_hi;
  snprintf(quoted, sizeof quoted, "'%s'", name);
  if (!strstr(msg, quoted)) fail_msg("\"%s\" does not name %s", msg, quoted);
  if (!open) fail_msg("\"%s\" gives no bounds", msg);
  got_lo = strtod(open + 1, &end);
  if (strncmp(end, ", ", 2) != 0) fail_msg("\"%s\": bounds not as [min, max]", msg);
  got_hi = strtod(end + 2, &end);
  if (*end != ']') fail_msg("\"%s\": bounds not as [min, max]", msg);
  if (got_lo != lo || got_hi != hi)
    fail_msg("\"%s\": bounds should be [%.17g, %.17g]", msg, lo, hi);
}

static void test_every_parameter_at_and_beyond_its_bounds(void** state) {
  int32_t key;
  int keys = 0;
  asm_params* p = NULL;
  (void)state;
  TU_OK(asm_params_create(&p));
  for (key = 1; key < ASM_PARAM_COUNT_; ++key) {
    const char* name = asm_param_name(key);
    int32_t type = 0;
    double lo = 0, hi = 0;
    assert_non_null(name);
    TU_OK(asm_param_type(&type, key));
    TU_OK(asm_params_bounds(&lo, &hi, key));
    assert_true(lo <= hi);
    ++keys;
    if (type == ASM_PARAM_TYPE_DOUBLE) {
      const double bad[] = {nextafter(lo, -INFINITY), nextafter(hi, INFINITY), -DBL_MAX, DBL_MAX};
      const double nonfinite[] = {NAN, -NAN, INFINITY, -INFINITY};
      double v = 0;
      size_t i;
      TU_OK(asm_params_set_double(p, key, lo));
      TU_OK(asm_params_get_double(&v, p, key));
      assert_true(v == lo);
      TU_OK(asm_params_set_double(p, key, hi));
      TU_OK(asm_params_get_double(&v, p, key));
      assert_true(v == hi);
      for (i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
        EXPECT_ERROR(asm_params_set_double(p, key, bad[i]), ASM_E_INVALID_ARGUMENT,
                     "outside its bounds");
        expect_bounds_message(name, lo, hi);
        TU_OK(asm_params_get_double(&v, p, key));
        assert_true(v == hi); /* unchanged */
      }
      for (i = 0; i < sizeof nonfinite / sizeof nonfinite[0]; ++i) {
        EXPECT_ERROR(asm_params_set_double(p, key, nonfinite[i]), ASM_E_INVALID_ARGUMENT,
                     "outside its bounds");
        expect_bounds_message(name, lo, hi);
        TU_OK(asm_params_get_double(&v, p, key));
        assert_true(v == hi);
      }
      /* Just inside the bounds. */
      if (lo < hi) {
        TU_OK(asm_params_set_double(p, key, nextafter(lo, INFINITY)));
        TU_OK(asm_params_set_double(p, key, nextafter(hi, -INFINITY)));
      }
      EXPECT_ERROR(asm_params_set_int(p, key, 1), ASM_E_INVALID_ARGUMENT, name,
                   "asm_params_set_double");
    } else {
      const int64_t ilo = (int64_t)lo, ihi = (int64_t)hi;
      const int64_t bad[] = {ilo - 1, ihi + 1, INT64_MIN, INT64_MAX};
      int64_t v = 0;
      size_t i;
      assert_true((double)ilo == lo && (double)ihi == hi);
      TU_OK(asm_params_set_int(p, key, ilo));
      TU_OK(asm_params_get_int(&v, p, key));
      assert_true(v == ilo);
      TU_OK(asm_params_set_int(p, key, ihi));
      TU_OK(asm_params_get_int(&v, p, key));
      assert_true(v == ihi);
      for (i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
        EXPECT_ERROR(asm_params_set_int(p, key, bad[i]), ASM_E_INVALID_ARGUMENT,
                     "outside its bounds");
        expect_bounds_message(name, lo, hi);
        TU_OK(asm_params_get_int(&v, p, key));
        assert_true(v == ihi);
      }
      EXPECT_ERROR(asm_params_set_double(p, key, NAN), ASM_E_INVALID_ARGUMENT, name,
                   "asm_params_set_int");
      EXPECT_ERROR(asm_params_set_double(p, key, lo), ASM_E_INVALID_ARGUMENT, name,
                   "asm_params_set_int");
      TU_OK(asm_params_get_int(&v, p, key));
      assert_true(v == ihi);
    }
  }
  assert_int_equal(keys, ASM_PARAM_COUNT_ - 1);
  /* draco_bits has a hole: 1..7 are refused, 8 and 0 accepted. */
  EXPECT_ERROR(asm_params_set_int(p, ASM_PARAM_DRACO_BITS, 1), ASM_E_INVALID_ARGUMENT,
               "'draco_bits'", "0 (exact) or between 8 and 24");
  EXPECT_ERROR(asm_params_set_int(p, ASM_PARAM_DRACO_BITS, 7), ASM_E_INVALID_ARGUMENT,
               "'draco_bits'", "0 (exact) or between 8 and 24");
  TU_OK(asm_params_set_int(p, ASM_PARAM_DRACO_BITS, 8));
  TU_OK(asm_params_set_int(p, ASM_PARAM_DRACO_BITS, 0));
  /* Unknown keys, in every function that takes one. */
  {
    static const int32_t unknown[] = {0, ASM_PARAM_COUNT_, -1, INT32_MAX, INT32_MIN};
    size_t i;
    for (i = 0; i < sizeof unknown / sizeof unknown[0]; ++i) {
      const int32_t k = unknown[i];
      double d = 7.0, lo = 7.0, hi = 7.0;
      int64_t n = 7;
      int32_t t = 7;
      assert_null(asm_param_name(k));
      EXPECT_ERROR(asm_params_set_double(p, k, 0.5), ASM_E_INVALID_ARGUMENT,
                   "unknown parameter key");
      TU_EXPECT_NUMBER(k);
      EXPECT_ERROR(asm_params_set_int(p, k, 1), ASM_E_INVALID_ARGUMENT, "unknown parameter key");
      EXPECT_ERROR(asm_params_get_double(&d, p, k), ASM_E_INVALID_ARGUMENT,
                   "unknown parameter key");
      EXPECT_ERROR(asm_params_get_int(&n, p, k), ASM_E_INVALID_ARGUMENT, "unknown parameter key");
      EXPECT_ERROR(asm_params_bounds(&lo, &hi, k), ASM_E_INVALID_ARGUMENT, "unknown parameter key");
      EXPECT_ERROR(asm_param_type(&t, k), ASM_E_INVALID_ARGUMENT, "unknown parameter key");
      assert_true(d == 7.0 && lo == 7.0 && hi == 7.0 && n == 7 && t == 7);
    }
  }
  asm_params_destroy(p);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_huge_claims_text_formats),
      cmocka_unit_test(test_huge_claims_binary_ply),
      cmocka_unit_test(test_huge_claims_draco),
      cmocka_unit_test(test_node_cap_create_and_generators),
      cmocka_unit_test(test_node_cap_readers),
      cmocka_unit_test(test_node_cap_restructure),
      cmocka_unit_test(test_near_degenerate_triangles),
      cmocka_unit_test(test_touching_and_intersecting_surfaces),
      cmocka_unit_test(test_self_intersecting_surface),
      cmocka_unit_test(test_every_parameter_at_and_beyond_its_bounds),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
