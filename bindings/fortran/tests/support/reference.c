/*
 * The C side of the Fortran tests' comparisons: the same calls the Fortran
 * wrappers make, made here in C against include/asmesh/asmesh.h (so neither
 * the Fortran interfaces nor the Fortran struct mirrors are involved), and
 * the report structs' layouts as the C compiler lays them out.
 */
#include <stddef.h>
#include <string.h>

#include "asmesh/asmesh.h"

#define FIELD(s, f) offsetof(s, f)

/* Size of struct `which` (1 asm_restructure_report, 2 asm_quality,
 * 3 asm_step_report) into *size and the offsets of its fields, in
 * declaration order, into offsets[0..cap); returns the number of fields
 * (0 for an unknown struct). */
size_t asmref_layout(int32_t which, size_t *size, size_t *offsets, size_t cap) {
  size_t off[32];
  size_t n = 0;
  switch (which) {
    case 1: {
      const size_t o[] = {
          FIELD(asm_restructure_report, struct_size), FIELD(asm_restructure_report, nodes_in),
          FIELD(asm_restructure_report, nodes_out), FIELD(asm_restructure_report, nodes_added),
          FIELD(asm_restructure_report, nodes_removed), FIELD(asm_restructure_report, flips),
          FIELD(asm_restructure_report, relax_iterations), FIELD(asm_restructure_report, passes),
          FIELD(asm_restructure_report, converged), FIELD(asm_restructure_report, energy_before),
          FIELD(asm_restructure_report, energy_after), FIELD(asm_restructure_report, max_tension),
          FIELD(asm_restructure_report, max_speed), FIELD(asm_restructure_report, target_nodes),
          FIELD(asm_restructure_report, seconds), FIELD(asm_restructure_report, kept_nodes)};
      n = sizeof o / sizeof o[0];
      memcpy(off, o, sizeof o);
      *size = sizeof(asm_restructure_report);
      break;
    }
    case 2: {
      const size_t o[] = {
          FIELD(asm_quality, struct_size), FIELD(asm_quality, vertices),
          FIELD(asm_quality, triangles), FIELD(asm_quality, edge_ratio_mean),
          FIELD(asm_quality, edge_ratio_std), FIELD(asm_quality, edge_ratio_min),
          FIELD(asm_quality, edge_ratio_max), FIELD(asm_quality, min_angle_deg),
          FIELD(asm_quality, max_angle_deg), FIELD(asm_quality, energy),
          FIELD(asm_quality, target_nodes), FIELD(asm_quality, valence)};
      n = sizeof o / sizeof o[0];
      memcpy(off, o, sizeof o);
      *size = sizeof(asm_quality);
      break;
    }
    case 3: {
      const size_t o[] = {
          FIELD(asm_step_report, struct_size), FIELD(asm_step_report, time),
          FIELD(asm_step_report, dt), FIELD(asm_step_report, steps),
          FIELD(asm_step_report, vertices), FIELD(asm_step_report, iterations),
          FIELD(asm_step_report, residual), FIELD(asm_step_report, max_speed),
          FIELD(asm_step_report, volume), FIELD(asm_step_report, nodes_added),
          FIELD(asm_step_report, nodes_removed), FIELD(asm_step_report, flips),
          FIELD(asm_step_report, restructure_converged), FIELD(asm_step_report, reserved_),
          FIELD(asm_step_report, seconds_velocity), FIELD(asm_step_report, seconds_restructure)};
      n = sizeof o / sizeof o[0];
      memcpy(off, o, sizeof o);
      *size = sizeof(asm_step_report);
      break;
    }
    default:
      *size = 0;
      return 0;
  }
  for (size_t i = 0; i < n && i < cap; ++i) offsets[i] = off[i];
  return n;
}

/* Copies at most the caller's struct_size bytes of a report. */
static void copy_report(void *dst, const void *src, size_t src_size) {
  size_t want = *(const size_t *)dst;
  memcpy(dst, src, want < src_size ? want : src_size);
}

static asm_status read_back(const asm_mesh *m, double *xyz, size_t cap, size_t *n) {
  asm_status st = asm_mesh_vertex_count(n, m);
  if (st == ASM_OK) st = asm_mesh_get_vertices(xyz, cap, m);
  return st;
}

/* A unit sphere of the level restructured with alpha (one thread): the
 * vertices into xyz (cap vertices), their number into *n, the report. */
asm_status asmref_restructure_sphere(int32_t level, double alpha, double *xyz, size_t cap,
                                     size_t *n, asm_restructure_report *report) {
  asm_mesh *m = NULL;
  asm_params *p = NULL;
  asm_restructure_report r;
  memset(&r, 0, sizeof r);
  r.struct_size = sizeof r;
  asm_status st = asm_mesh_create_sphere(&m, level, 1.0, NULL);
  if (st == ASM_OK) st = asm_params_create(&p);
  if (st == ASM_OK) st = asm_params_set_double(p, ASM_PARAM_ALPHA, alpha);
  if (st == ASM_OK) st = asm_params_set_int(p, ASM_PARAM_MAX_THREADS, 1);
  if (st == ASM_OK) st = asm_restructure(m, p, &r);
  if (st == ASM_OK) st = read_back(m, xyz, cap, n);
  copy_report(report, &r, sizeof r);
  asm_params_destroy(p);
  asm_mesh_destroy(m);
  return st;
}

/* One step dt of a drop (a unit sphere of the level) of viscosity ratio
 * lambda in shear at capillary number ca (one thread): vertices, their
 * number, the mesh time and the report. */
asm_status asmref_drop_step(int32_t level, double ca, double lambda, double dt, double *xyz,
                            size_t cap, size_t *n, double *time, asm_step_report *report) {
  asm_mesh *m = NULL;
  asm_params *p = NULL;
  asm_velocity *v = NULL;
  double g[9];
  asm_step_report r;
  memset(&r, 0, sizeof r);
  r.struct_size = sizeof r;
  asm_status st = asm_mesh_create_sphere(&m, level, 1.0, NULL);
  if (st == ASM_OK) st = asm_params_create(&p);
  if (st == ASM_OK) st = asm_params_set_int(p, ASM_PARAM_MAX_THREADS, 1);
  if (st == ASM_OK) st = asm_flow_gradient(g, ASM_FLOW_SHEAR);
  if (st == ASM_OK) st = asm_velocity_create_drops(&v, g, ca, lambda);
  if (st == ASM_OK) st = asm_step(m, p, v, dt, &r);
  if (st == ASM_OK) st = read_back(m, xyz, cap, n);
  if (st == ASM_OK) st = asm_mesh_time(time, m);
  copy_report(report, &r, sizeof r);
  asm_velocity_destroy(v);
  asm_params_destroy(p);
  asm_mesh_destroy(m);
  return st;
}
