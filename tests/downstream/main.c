/* Downstream smoke test: built against an installed asmesh (by CMake's
 * find_package or by pkg-config) and run. Exits 0 on success. */
#include <asmesh/asmesh.h>

#include <stdio.h>
#include <string.h>

#define CHECK(cond)                                                        \
  do {                                                                     \
    if (!(cond)) {                                                         \
      fprintf(stderr, "downstream: %s failed: %s\n", #cond, asm_last_error()); \
      return 1;                                                            \
    }                                                                      \
  } while (0)

int main(void) {
  asm_mesh *m = NULL, *back = NULL;
  void *buf = NULL;
  size_t n = 0, size = 0;
  double v = 0.0;
  /* Header and library agree. */
  CHECK(asm_version() == ASM_VERSION);
  CHECK(strcmp(asm_version_string(), ASM_VERSION_STRING) == 0);
  CHECK(asm_mesh_create_sphere(&m, 2, 1.0, NULL) == ASM_OK);
  CHECK(asm_mesh_vertex_count(&n, m) == ASM_OK && n == 162);
  CHECK(asm_mesh_volume(&v, m, ASM_ALL_SURFACES) == ASM_OK && v > 4.0 && v < 4.2);
  /* Draco is inside the library: no extra link flags needed. */
  CHECK(asm_mesh_encode(&buf, &size, m, NULL) == ASM_OK && size > 0);
  CHECK(asm_mesh_decode(&back, buf, size, NULL) == ASM_OK);
  CHECK(asm_mesh_vertex_count(&n, back) == ASM_OK && n == 162);
  asm_mesh_destroy(back);
  back = NULL;
  /* Errors come back as codes with a message. */
  CHECK(asm_mesh_create_sphere(&back, -1, 1.0, NULL) == ASM_E_INVALID_ARGUMENT);
  CHECK(back == NULL && strstr(asm_last_error(), "subdivisions") != NULL);
  asm_free(buf);
  asm_mesh_destroy(m);
  printf("downstream ok: asmesh %s\n", asm_version_string());
  return 0;
}
