/*
 * abi.header_c99: the public header, included first (self-contained) and
 * twice (include guard), compiled as strict C99. Every type, macro and
 * function is used so that a broken declaration fails the build.
 */
#include "asmesh/asmesh.h"
#include "asmesh/asmesh.h"

#include <stddef.h>
#include <stdint.h>

/* C99 has no _Static_assert: a negative array size fails instead. */
#define ABI_CHECK(name, cond) typedef char abi_check_##name[(cond) ? 1 : -1]
ABI_CHECK(status_is_int32, sizeof(asm_status) == sizeof(int32_t));
ABI_CHECK(ok_is_zero, ASM_OK == 0);
ABI_CHECK(errors_negative, ASM_E_INVALID_ARGUMENT < 0 && ASM_E_NOT_FOUND < 0);
ABI_CHECK(version_macro, ASM_VERSION == ASM_VERSION_MAJOR * 10000 +
                                           ASM_VERSION_MINOR * 100 + ASM_VERSION_PATCH);
ABI_CHECK(all_surfaces, ASM_ALL_SURFACES == -1);
ABI_CHECK(param_count, ASM_PARAM_COUNT_ > ASM_PARAM_PLY_ASCII);

static void log_fn(int32_t level, const char *message, void *user_data) {
  (void)level;
  (void)message;
  (void)user_data;
}

static int radius_fn(double *out_r, const double *dirs, size_t n, void *user_data) {
  size_t i;
  (void)dirs;
  (void)user_data;
  for (i = 0; i < n; ++i) out_r[i] = 1.0;
  return 0;
}

int abi_header_c99_use(void);
int abi_header_c99_use(void) {
  asm_log_fn lf = log_fn;
  asm_radius_fn rf = radius_fn;
  asm_mesh *m = NULL, *c = NULL;
  asm_params *p = NULL, *q = NULL;
  asm_series *s = NULL;
  const char *str = NULL;
  double d = 0, lo = 0, hi = 0, xyz[3] = {0, 0, 0};
  int64_t i64 = 0;
  int32_t i32 = 0, tri[3] = {0, 0, 0};
  size_t n = 0;
  void *buf = NULL;
  asm_status st = ASM_OK;
  const char *v = ASM_VERSION_STRING;

  (void)v;
  (void)asm_status_string(ASM_E_INTERNAL);
  (void)asm_last_error();
  (void)asm_version();
  (void)asm_version_string();
  asm_free(NULL);
  asm_set_log_callback(lf, ASM_LOG_DEBUG, NULL);
  st |= asm_params_create(&p);
  st |= asm_params_clone(&q, p);
  st |= asm_params_set_double(p, ASM_PARAM_ALPHA, 0.2);
  st |= asm_params_set_int(p, ASM_PARAM_MAX_PASSES, 10);
  st |= asm_params_get_double(&d, p, ASM_PARAM_EPSILON);
  st |= asm_params_get_int(&i64, NULL, ASM_PARAM_MAX_THREADS);
  st |= asm_params_bounds(&lo, &hi, ASM_PARAM_RELAX_STEP);
  st |= asm_param_type(&i32, ASM_PARAM_MAX_LENGTH);
  str = asm_param_name(ASM_PARAM_GAP_COEFFICIENT);
  st |= asm_mesh_create(&m, xyz, 1, tri, 1);
  st |= asm_mesh_create_sphere(&m, 1, 1.0, NULL);
  st |= asm_mesh_create_ellipsoid(&m, 1, 1.0, 2.0, 3.0, xyz);
  st |= asm_mesh_create_star(&m, 1, rf, NULL, NULL);
  st |= asm_mesh_clone(&c, m);
  st |= asm_mesh_merge(&c, m, m);
  st |= asm_mesh_vertex_count(&n, m);
  st |= asm_mesh_triangle_count(&n, m);
  st |= asm_mesh_surface_count(&n, m);
  st |= asm_mesh_get_vertices(xyz, 1, m);
  st |= asm_mesh_get_triangles(tri, 1, m);
  st |= asm_mesh_get_surface_ids(tri, 1, m);
  st |= asm_mesh_set_vertices(m, xyz, 1);
  st |= asm_mesh_area(&d, m, ASM_ALL_SURFACES);
  st |= asm_mesh_volume(&d, m, 0);
  st |= asm_mesh_centroid(xyz, m, 0);
  st |= asm_mesh_field_add(m, "u", 1, ASM_FIELD_CONSERVED);
  st |= asm_mesh_field_remove(m, "u");
  st |= asm_mesh_field_count(&n, m);
  st |= asm_mesh_field_name(&str, m, 0);
  st |= asm_mesh_field_components(&i32, m, "u");
  st |= asm_mesh_field_flags(&i32, m, "u");
  st |= asm_mesh_field_get(xyz, 3, m, "u");
  st |= asm_mesh_field_set(m, "u", xyz, 3);
  st |= asm_mesh_set_metadata(m, "k", "v");
  st |= asm_mesh_get_metadata(&str, m, "k");
  st |= asm_mesh_metadata_count(&n, m);
  st |= asm_mesh_metadata_key(&str, m, 0);
  st |= asm_mesh_read(&m, "x.obj", ASM_FORMAT_AUTO, NULL);
  st |= asm_mesh_write(m, "x.off", ASM_FORMAT_OFF, p);
  st |= asm_mesh_encode(&buf, &n, m, p);
  st |= asm_mesh_decode(&c, buf, n, p);
  st |= asm_series_create(&s, ".", "x");
  st |= asm_series_write(s, m, 0.0);
  asm_series_destroy(s);
  asm_mesh_destroy(c);
  asm_mesh_destroy(m);
  asm_params_destroy(q);
  asm_params_destroy(p);
  (void)str;
  return st + ASM_FORMAT_OBJ + ASM_FORMAT_PLY + ASM_FORMAT_VTP + ASM_FORMAT_DRACO +
         ASM_PARAM_TYPE_DOUBLE + ASM_PARAM_TYPE_INT + ASM_LOG_ERROR + ASM_LOG_WARNING +
         ASM_LOG_INFO + ASM_PARAM_MAX_VERTICES + ASM_PARAM_DRACO_BITS +
         ASM_PARAM_DRACO_SPEED + ASM_E_INVALID_MESH + ASM_E_IO + ASM_E_FORMAT +
         ASM_E_OUT_OF_MEMORY + ASM_E_CALLBACK + ASM_E_NOT_CONVERGED + ASM_E_UNSUPPORTED +
         ASM_E_LIMIT;
}
