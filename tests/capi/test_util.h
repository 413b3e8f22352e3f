/*
 * Shared helpers for the cmocka tests of the asmesh C API (tests/capi).
 * Plain C99; only the public header is used.
 */
#ifndef ASMESH_TESTS_CAPI_TEST_UTIL_H
#define ASMESH_TESTS_CAPI_TEST_UTIL_H

#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "asmesh/asmesh.h"

/* A pointer value that is never a real handle: outputs are pre-set to it so
 * that a test can see whether a failed call reset them to NULL. */
#define TU_POISON ((void *)(uintptr_t)0x5a5a5a5aUL)

/* Fails the test with the library's message if a call did not succeed. */
#define TU_OK(call)                                                         \
  do {                                                                      \
    asm_status tu_st_ = (call);                                             \
    if (tu_st_ != ASM_OK)                                                   \
      fail_msg("%s returned %s: %s", #call, asm_status_string(tu_st_),      \
               asm_last_error());                                           \
  } while (0)

/* True if `haystack` contains the decimal number n as a whole number (not as
 * part of a longer number), e.g. tu_has_number("triangle 17 uses", 17). */
static inline int tu_has_number(const char *haystack, long long n) {
  char buf[32];
  size_t len;
  const char *p = haystack;
  snprintf(buf, sizeof buf, "%lld", n);
  len = strlen(buf);
  while ((p = strstr(p, buf)) != NULL) {
    const int digit_before = p > haystack && (p[-1] >= '0' && p[-1] <= '9');
    const int minus_before = n >= 0 && p > haystack && p[-1] == '-';
    const int digit_after = p[len] >= '0' && p[len] <= '9';
    if (!digit_before && !minus_before && !digit_after) return 1;
    ++p;
  }
  return 0;
}

/* Checks status and that asm_last_error() mentions every NULL-terminated
 * substring given. */
static inline void tu_expect_error_(const char *file, int line, asm_status got,
                                    asm_status want, ...) {
  const char *msg = asm_last_error();
  va_list ap;
  const char *part;
  if (got != want)
    fail_msg("%s:%d: expected %s, got %s (last error: \"%s\")", file, line,
             asm_status_string(want), asm_status_string(got), msg);
  if (msg == NULL) fail_msg("%s:%d: asm_last_error() returned NULL", file, line);
  va_start(ap, want);
  while ((part = va_arg(ap, const char *)) != NULL) {
    if (strstr(msg, part) == NULL) {
      va_end(ap);
      fail_msg("%s:%d: last error \"%s\" does not mention \"%s\"", file, line,
               msg, part);
    }
  }
  va_end(ap);
}
#define TU_EXPECT_ERROR(call, want, ...) \
  tu_expect_error_(__FILE__, __LINE__, (call), (want), __VA_ARGS__, (const char *)NULL)

/* Status check plus "the message names this number" (vertex, triangle, ...). */
#define TU_EXPECT_NUMBER(n)                                                  \
  do {                                                                       \
    if (!tu_has_number(asm_last_error(), (n)))                               \
      fail_msg("last error \"%s\" does not name %lld", asm_last_error(),      \
               (long long)(n));                                              \
  } while (0)

/* ---- small closed meshes ----------------------------------------------- */

/* Regular octahedron with vertices at unit distance: 0 +x, 1 -x, 2 +y, 3 -y,
 * 4 +z, 5 -z; triangles counter-clockwise seen from outside. Volume 4/3,
 * area 4 sqrt(3), centroid 0. */
static const double tu_octa_xyz[18] = {1, 0, 0, -1, 0, 0, 0, 1, 0,
                                       0, -1, 0, 0, 0, 1, 0, 0, -1};
static const int32_t tu_octa_tri[24] = {0, 2, 4, 1, 4, 2, 0, 4, 3, 1, 3, 4,
                                        0, 5, 2, 1, 2, 5, 0, 3, 5, 1, 5, 3};

/* Tetrahedron (0,0,0), (1,0,0), (0,1,0), (0,0,1), outward. Volume 1/6. */
static const double tu_tet_xyz[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
static const int32_t tu_tet_tri[12] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};

static inline asm_mesh *tu_octahedron(void) {
  asm_mesh *m = NULL;
  TU_OK(asm_mesh_create(&m, tu_octa_xyz, 6, tu_octa_tri, 8));
  return m;
}

static inline asm_mesh *tu_sphere(int32_t level, double r, const double *c) {
  asm_mesh *m = NULL;
  TU_OK(asm_mesh_create_sphere(&m, level, r, c));
  return m;
}

/* Copies a mesh's arrays out (malloc'd; free them). */
static inline void tu_arrays(const asm_mesh *m, double **xyz, size_t *nv,
                             int32_t **tri, size_t *nt) {
  TU_OK(asm_mesh_vertex_count(nv, m));
  TU_OK(asm_mesh_triangle_count(nt, m));
  *xyz = (double *)malloc(3 * *nv * sizeof(double));
  *tri = (int32_t *)malloc(3 * *nt * sizeof(int32_t));
  assert_non_null(*xyz);
  assert_non_null(*tri);
  TU_OK(asm_mesh_get_vertices(*xyz, *nv, m));
  TU_OK(asm_mesh_get_triangles(*tri, *nt, m));
}

static inline void *tu_dup(const void *p, size_t n) {
  void *q = malloc(n ? n : 1);
  assert_non_null(q);
  memcpy(q, p, n);
  return q;
}

#endif /* ASMESH_TESTS_CAPI_TEST_UTIL_H */
