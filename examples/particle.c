/*
 * particle.c: the main example. Builds the irregular particle with
 * high-curvature asperities (our stand-in for Fig. 1 of Cristini,
 * Blawzdziewicz & Loewenberg 2001; shape in shapes.h) on the icosahedral
 * sphere of a given subdivision level, and writes it to OUTDIR as
 *
 *   particle.vtp       VTK PolyData for ParaView (with the field "radius")
 *   particle.drc       Draco, exact (bit for bit)
 *   particle_q16.drc   Draco, positions quantized to 16 bits
 *   particle.off       plain OFF, for tools/plot_mesh.py
 *
 * Usage: example_particle [--level K] [OUTDIR]    (K = 5, OUTDIR = .)
 *
 * Public C API only. Exits non-zero with the library's message on any error.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "asmesh/asmesh.h"
#include "shapes.h"

/* Reports a failed call with the library's message; returns non-zero then. */
static int failed(asm_status status, const char *what) {
  if (status == ASM_OK) return 0;
  fprintf(stderr, "example_particle: %s: %s\n", what, asm_last_error());
  return 1;
}

static long file_size(const char *path) {
  long size = -1;
  FILE *f = fopen(path, "rb");
  if (f && fseek(f, 0, SEEK_END) == 0) size = ftell(f);
  if (f) fclose(f);
  return size;
}

/* Adds the per-vertex field "radius" = distance from the centre, so that
 * ParaView has something to colour by. */
static int add_radius_field(asm_mesh *mesh) {
  size_t n = 0, i;
  double *xyz = NULL, *r = NULL;
  int rc = 1;
  if (failed(asm_mesh_vertex_count(&n, mesh), "vertex count")) return 1;
  xyz = malloc(3 * n * sizeof *xyz);
  r = malloc(n * sizeof *r);
  if (!xyz || !r) {
    fprintf(stderr, "example_particle: out of memory\n");
    goto done;
  }
  if (failed(asm_mesh_get_vertices(xyz, n, mesh), "get vertices")) goto done;
  for (i = 0; i < n; ++i)
    r[i] = sqrt(xyz[3 * i] * xyz[3 * i] + xyz[3 * i + 1] * xyz[3 * i + 1] +
                xyz[3 * i + 2] * xyz[3 * i + 2]);
  if (failed(asm_mesh_field_add(mesh, "radius", 1, 0), "add field") ||
      failed(asm_mesh_field_set(mesh, "radius", r, n), "set field"))
    goto done;
  rc = 0;
done:
  free(xyz);
  free(r);
  return rc;
}

int main(int argc, char **argv) {
  const char *outdir = ".";
  const char *names[4] = {"particle.vtp", "particle.drc", "particle_q16.drc",
                          "particle.off"};
  char paths[4][4096];
  char level_text[16];
  int level = 5, i;
  asm_mesh *mesh = NULL;
  asm_params *q16 = NULL;
  size_t vertices = 0, triangles = 0;
  double area = 0.0, volume = 0.0;
  int rc = 1;

  for (i = 1; i < argc; ++i) {
    if (strcmp(argv[i], "--level") == 0 && i + 1 < argc) {
      char *end = NULL;
      long k = strtol(argv[++i], &end, 10);
      if (*argv[i] == '\0' || *end != '\0' || k < 0 || k > 12) {
        fprintf(stderr, "example_particle: --level '%s' is not a level 0..12\n", argv[i]);
        return 2;
      }
      level = (int)k;
    } else if (argv[i][0] == '-') {
      fprintf(stderr, "usage: example_particle [--level K] [OUTDIR]\n");
      return 2;
    } else {
      outdir = argv[i];
    }
  }
  if (mkdir(outdir, 0777) != 0 && errno != EEXIST) {
    fprintf(stderr, "example_particle: cannot create directory '%s': %s\n", outdir,
            strerror(errno));
    return 1;
  }
  for (i = 0; i < 4; ++i) {
    if (snprintf(paths[i], sizeof paths[i], "%s/%s", outdir, names[i]) >=
        (int)sizeof paths[i]) {
      fprintf(stderr, "example_particle: output directory name too long\n");
      return 2;
    }
  }
  snprintf(level_text, sizeof level_text, "%d", level);

  /* The paper builds initial meshes the same way: an icosahedral sphere
   * with each node moved radially onto the surface (Sec. 3). */
  if (failed(asm_mesh_create_star(&mesh, level, shape_particle_radius, NULL, NULL),
             "create particle") ||
      add_radius_field(mesh) ||
      failed(asm_mesh_set_metadata(mesh, "shape", "particle (examples/shapes.h)"),
             "set metadata") ||
      failed(asm_mesh_set_metadata(mesh, "subdivisions", level_text), "set metadata") ||
      failed(asm_mesh_vertex_count(&vertices, mesh), "vertex count") ||
      failed(asm_mesh_triangle_count(&triangles, mesh), "triangle count") ||
      failed(asm_mesh_area(&area, mesh, ASM_ALL_SURFACES), "area") ||
      failed(asm_mesh_volume(&volume, mesh, ASM_ALL_SURFACES), "volume"))
    goto done;

  if (failed(asm_params_create(&q16), "params") ||
      failed(asm_params_set_int(q16, ASM_PARAM_DRACO_BITS, 16), "params"))
    goto done;
  if (failed(asm_mesh_write(mesh, paths[0], ASM_FORMAT_VTP, NULL), paths[0]) ||
      failed(asm_mesh_write(mesh, paths[1], ASM_FORMAT_DRACO, NULL), paths[1]) ||
      failed(asm_mesh_write(mesh, paths[2], ASM_FORMAT_DRACO, q16), paths[2]) ||
      failed(asm_mesh_write(mesh, paths[3], ASM_FORMAT_OFF, NULL), paths[3]))
    goto done;

  printf("particle at subdivision level %d: %zu vertices, %zu triangles\n", level,
         vertices, triangles);
  printf("area %.6f, volume %.6f\n", area, volume);
  for (i = 0; i < 4; ++i) printf("  %-40s %10ld bytes\n", paths[i], file_size(paths[i]));
  rc = 0;
done:
  asm_params_destroy(q16);
  asm_mesh_destroy(mesh);
  return rc;
}
