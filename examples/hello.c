/*
 * hello.c: the smallest complete asmesh program (the README's example).
 *
 * Creates an icosahedral sphere, prints its counts, area and volume, writes
 * it as VTK PolyData for ParaView, and frees it. Every call's status is
 * checked; on failure the library's message says what went wrong.
 *
 *   cc hello.c $(pkg-config --cflags --libs asmesh) -o hello && ./hello
 */
#include <stdio.h>

#include "asmesh/asmesh.h"

static int failed(asm_status status) {
  if (status == ASM_OK) return 0;
  fprintf(stderr, "hello: %s: %s\n", asm_status_string(status), asm_last_error());
  return 1;
}

int main(int argc, char **argv) {
  const char *path = argc > 1 ? argv[1] : "hello.vtp";
  asm_mesh *mesh = NULL;
  size_t vertices = 0, triangles = 0;
  double area = 0.0, volume = 0.0;
  int rc = 1;

  /* level 3: 642 vertices on the unit sphere centred at the origin */
  if (failed(asm_mesh_create_sphere(&mesh, 3, 1.0, NULL))) return 1;
  if (failed(asm_mesh_vertex_count(&vertices, mesh)) ||
      failed(asm_mesh_triangle_count(&triangles, mesh)) ||
      failed(asm_mesh_area(&area, mesh, ASM_ALL_SURFACES)) ||
      failed(asm_mesh_volume(&volume, mesh, ASM_ALL_SURFACES)) ||
      failed(asm_mesh_write(mesh, path, ASM_FORMAT_AUTO, NULL)))
    goto done;
  printf("asmesh %s: sphere with %zu vertices, %zu triangles\n",
         asm_version_string(), vertices, triangles);
  printf("area %.6f (4 pi = 12.566371), volume %.6f (4 pi / 3 = 4.188790)\n",
         area, volume);
  printf("wrote %s\n", path);
  rc = 0;
done:
  asm_mesh_destroy(mesh);
  return rc;
}
