/*
 * paper.c: the mesh examples of Cristini, Blawzdziewicz & Loewenberg,
 * J. Comput. Phys. 168 (2001) 445-463, reproduced on the public C API:
 *
 *   sphere    icospheres restructured at alpha = 0.3 and 0.2 (Sec. 3.1, 3.2:
 *             162 and 362 nodes on a sphere)
 *   particle  Fig. 1: the irregular particle of examples/shapes.h at
 *             alpha = 0.2: node count against the integral of rho0 dS,
 *             coordination-number histogram
 *   strain    Fig. 2: an initially spherical surface (alpha = 0.3) in the
 *             axisymmetric strain u = E . x, stepped with asm_step until the
 *             tip curvature reaches 25; normalised tension profiles
 *             (l - l0) / l0 along the major axis at several stages
 *   gap       two unit spheres at a small gap h with c2 = 0.5 (eq. 7-8,
 *             Sec. 4.4): edge length in the gap against alpha L2
 *   tip       a diagnosis of "strain": the tip at time t stepped by hand
 *             without restructuring, by hand with asm_restructure after
 *             each step, and by asm_step, each with u and with n (n . u)
 *
 * Usage: example_paper COMMAND [--quick] [--out DIR] [options]
 *
 *   --quick         a small, fast version (the CTest cases example.paper_*)
 *   --out DIR       output directory (created; default ".")
 *   particle:  --level K (input subdivision level; default: 5 and 6,
 *              quick 4)
 *   strain:    --dt T (time step; default 0.01, quick 0.05),
 *              --kmax K (stop when the largest curvature reaches K;
 *              default 25, quick 4), --normal (move the nodes with the
 *              normal velocity n (n . u) instead of u)
 *   tip:       --dt T (default 0.02), --t T (end time, default 1);
 *              --calls N instead: a fixed spheroid (the strained sphere
 *              at t = 1) restructured N times, no flow (report after 1, 10,
 *              100 and N calls)
 *   gap:       --h H (the gap; default 0.05 and 0.01, quick 0.05),
 *              --alpha A (default 0.2, quick 0.3), --level K (input spheres;
 *              default 4, quick 3)
 *
 * Each command prints a table, writes its meshes (.vtp for ParaView, exact
 * Draco .drc, and .off for tools/plot_mesh.py) and CSV files for
 * tools/paper_figures.py, and checks the results against the paper's
 * equations (not against stored numbers): a failed check prints
 * "CHECK FAILED: ..." and the program exits with status 3. Other errors exit
 * with status 1 and the library's message.
 *
 * Reference values computed here (not stored): the integral of
 * rho0 = c0 alpha^-2 L^-2 (eq. 14, c0 = 2/sqrt 3, L = min(L0, L1, L2) of eq.
 * 5-8 with L0 = 1) over the exact surface -- the sphere, the prolate
 * spheroid a = e^t, b = e^-t/2 onto which u = E . x maps the unit sphere,
 * and the pair of spheres -- by quadrature. The paper's own numbers (162, 362, 1312, 685 nodes) are printed
 * beside ours for comparison only.
 *
 * Public C API only; plain C99.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include "asmesh/asmesh.h"
#include "shapes.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* c0 of eq. (14): a mesh of equilateral triangles. */
#define C0 (2.0 / sqrt(3.0))

static const char *outdir = ".";
static int quick = 0;
static int checks_failed = 0;

/* ------------------------------------------------------------ helpers --- */

static int failed(asm_status status, const char *what) {
  if (status == ASM_OK) return 0;
  fprintf(stderr, "example_paper: %s: %s: %s\n", what, asm_status_string(status),
          asm_last_error());
  return 1;
}

/* A check of a result against the paper's equations. */
static void check(int ok, const char *fmt, ...) {
  va_list ap;
  if (ok) return;
  ++checks_failed;
  fprintf(stderr, "CHECK FAILED: ");
  va_start(ap, fmt);
  vfprintf(stderr, fmt, ap);
  va_end(ap);
  fputc('\n', stderr);
}

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void *xmalloc(size_t bytes) {
  void *p = malloc(bytes ? bytes : 1);
  if (!p) {
    fprintf(stderr, "example_paper: out of memory (%zu bytes)\n", bytes);
    exit(1);
  }
  return p;
}

static const char *path(const char *name) {
  static char buf[8][4096];
  static int next = 0;
  char *b = buf[next];
  next = (next + 1) % 8;
  if (snprintf(b, sizeof buf[0], "%s/%s", outdir, name) >= (int)sizeof buf[0]) {
    fprintf(stderr, "example_paper: output path too long\n");
    exit(2);
  }
  return b;
}

/* Writes STEM.vtp, STEM.drc (exact) and STEM.off into the output directory. */
static int write_mesh(const asm_mesh *mesh, const char *stem) {
  static const char *ext[3] = {"vtp", "drc", "off"};
  static const int32_t fmt[3] = {ASM_FORMAT_VTP, ASM_FORMAT_DRACO, ASM_FORMAT_OFF};
  char name[512];
  int k;
  for (k = 0; k < 3; ++k) {
    snprintf(name, sizeof name, "%s.%s", stem, ext[k]);
    if (failed(asm_mesh_write(mesh, path(name), fmt[k], NULL), path(name))) return 1;
  }
  return 0;
}

static FILE *open_csv(const char *name) {
  FILE *f = fopen(path(name), "w");
  if (!f) fprintf(stderr, "example_paper: cannot write %s: %s\n", path(name), strerror(errno));
  return f;
}

/* asm_restructure; ASM_E_NOT_CONVERGED leaves a valid, restructured mesh:
 * reported (converged = 0 in the report), not an error. */
static int restructure(asm_mesh *mesh, const asm_params *params, asm_restructure_report *rep) {
  asm_status s;
  memset(rep, 0, sizeof *rep);
  rep->struct_size = sizeof *rep;
  s = asm_restructure(mesh, params, rep);
  if (s == ASM_E_NOT_CONVERGED) {
    fprintf(stderr, "example_paper: note: restructuring hit its pass cap: %s\n",
            asm_last_error());
    return 0;
  }
  return failed(s, "asm_restructure");
}

static int quality(asm_quality *q, const asm_mesh *mesh, const asm_params *params) {
  memset(q, 0, sizeof *q);
  q->struct_size = sizeof *q;
  return failed(asm_mesh_quality(q, mesh, params), "asm_mesh_quality");
}

/* Share of nodes with lo <= Nc <= hi, in percent. */
static double valence_share(const asm_quality *q, int lo, int hi) {
  int64_t in = 0, all = 0;
  int k;
  for (k = 0; k < ASM_VALENCE_BINS; ++k) {
    all += q->valence[k];
    if (k >= lo && k <= hi) in += q->valence[k];
  }
  return all ? 100.0 * (double)in / (double)all : 0.0;
}

static int64_t valence_below(const asm_quality *q, int nc) {
  int64_t n = 0;
  int k;
  for (k = 0; k < nc && k < ASM_VALENCE_BINS; ++k) n += q->valence[k];
  return n;
}

static void print_valence(const asm_quality *q) {
  int k;
  printf("  coordination numbers:");
  for (k = 0; k < ASM_VALENCE_BINS; ++k)
    if (q->valence[k]) printf("  Nc=%d%s: %lld", k, k == ASM_VALENCE_BINS - 1 ? "+" : "",
                              (long long)q->valence[k]);
  printf("\n");
}

static int params_alpha(asm_params **p, double alpha) {
  return failed(asm_params_create(p), "asm_params_create") ||
         failed(asm_params_set_double(*p, ASM_PARAM_ALPHA, alpha), "alpha");
}

/* The mesh's vertices, triangles and unique edges (i < j). */
typedef struct mesh_data {
  size_t n, nt, ne;
  double *xyz;
  int32_t *tri;
  int32_t *edge; /* 2 per edge */
  int32_t *surface;
} mesh_data;

static void mesh_data_free(mesh_data *d) {
  free(d->xyz);
  free(d->tri);
  free(d->edge);
  free(d->surface);
  memset(d, 0, sizeof *d);
}

static int mesh_data_get(mesh_data *d, const asm_mesh *mesh) {
  size_t t;
  int k;
  memset(d, 0, sizeof *d);
  if (failed(asm_mesh_vertex_count(&d->n, mesh), "vertex count") ||
      failed(asm_mesh_triangle_count(&d->nt, mesh), "triangle count"))
    return 1;
  d->xyz = xmalloc(3 * d->n * sizeof *d->xyz);
  d->tri = xmalloc(3 * d->nt * sizeof *d->tri);
  d->surface = xmalloc(d->n * sizeof *d->surface);
  d->edge = xmalloc(3 * d->nt * sizeof *d->edge); /* 3 nt / 2 edges */
  if (failed(asm_mesh_get_vertices(d->xyz, d->n, mesh), "get vertices") ||
      failed(asm_mesh_get_triangles(d->tri, d->nt, mesh), "get triangles") ||
      failed(asm_mesh_get_surface_ids(d->surface, d->n, mesh), "get surface ids")) {
    mesh_data_free(d);
    return 1;
  }
  /* Closed, oriented: each edge appears once as (i, j) and once as (j, i). */
  for (t = 0; t < d->nt; ++t)
    for (k = 0; k < 3; ++k) {
      const int32_t i = d->tri[3 * t + k], j = d->tri[3 * t + (k + 1) % 3];
      if (i < j) {
        d->edge[2 * d->ne] = i;
        d->edge[2 * d->ne + 1] = j;
        ++d->ne;
      }
    }
  return 0;
}

static double edge_length(const mesh_data *d, size_t e) {
  const double *a = d->xyz + 3 * d->edge[2 * e], *b = d->xyz + 3 * d->edge[2 * e + 1];
  return sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
              (a[2] - b[2]) * (a[2] - b[2]));
}

/* Per-vertex geometry quantity into a new array (components per vertex). */
static double *geometry(const asm_mesh *mesh, const asm_params *params, int32_t quantity,
                        size_t n) {
  int32_t comps = 0;
  double *out;
  if (failed(asm_geometry_components(&comps, quantity), "asm_geometry_components"))
    return NULL;
  out = xmalloc((size_t)comps * n * sizeof *out);
  if (failed(asm_mesh_geometry(out, (size_t)comps * n, mesh, params, quantity),
             "asm_mesh_geometry")) {
    free(out);
    return NULL;
  }
  return out;
}

/* Largest kmax over the nodes (ASM_GEOMETRY_CURVATURES). */
static int max_curvature(double *out, const asm_mesh *mesh, const asm_params *params) {
  size_t n = 0, i;
  double *k, m = 0.0;
  if (failed(asm_mesh_vertex_count(&n, mesh), "vertex count")) return 1;
  k = geometry(mesh, params, ASM_GEOMETRY_CURVATURES, n);
  if (!k) return 1;
  for (i = 0; i < n; ++i)
    if (fabs(k[2 * i + 1]) > m) m = fabs(k[2 * i + 1]);
  free(k);
  *out = m;
  return 0;
}

/* l0 of each edge by (A.4): the mean of its nodes' l0' (A.5), the
 * library's ASM_GEOMETRY_EDGE_LENGTH. New array, d->ne values. */
static double *edge_l0(const asm_mesh *mesh, const asm_params *params, const mesh_data *d) {
  double *node = geometry(mesh, params, ASM_GEOMETRY_EDGE_LENGTH, d->n), *l0;
  size_t e;
  if (!node) return NULL;
  l0 = xmalloc(d->ne * sizeof *l0);
  for (e = 0; e < d->ne; ++e) l0[e] = 0.5 * (node[d->edge[2 * e]] + node[d->edge[2 * e + 1]]);
  free(node);
  return l0;
}

/* ------------------------------------------- reference integrals of rho0 --- */

/* rho0 of eq. (14) for length scale L. */
static double rho0(double L, double alpha) { return C0 / (alpha * alpha * L * L); }

/* L1 of eq. (6) from the principal curvatures. */
static double curvature_length(double k1, double k2) {
  const double s = 0.5 * (k1 * k1 + k2 * k2);
  return s > 0 ? 1.0 / sqrt(s) : INFINITY;
}

/* Integral of rho0 dS over the prolate spheroid with semi-axis a along z and
 * b = a^-1/2 (volume 4 pi / 3, so L0 = 1) by the midpoint rule in the polar
 * parameter: meridional curvature a b / s^3, azimuthal a / (b s), with
 * s^2 = b^2 cos^2 + a^2 sin^2, dS = 2 pi b sin s dtheta. */
static double spheroid_target(double a, double alpha) {
  const double b = 1.0 / sqrt(a);
  const int m = 20000;
  double sum = 0.0;
  int i;
  for (i = 0; i < m; ++i) {
    const double th = M_PI * (i + 0.5) / m;
    const double s = sqrt(b * b * cos(th) * cos(th) + a * a * sin(th) * sin(th));
    const double k1 = a * b / (s * s * s), k2 = a / (b * s);
    double L = curvature_length(k1, k2);
    if (L > 1.0) L = 1.0;
    sum += rho0(L, alpha) * 2.0 * M_PI * b * sin(th) * s * (M_PI / m);
  }
  return sum;
}

/* The facing weight of the gap length scale (the library's facing_weight,
 * docs/remesher.md "Gap length scale"): c = -n . n' is the cosine of the
 * angle between the surfaces, n' the other surface's normal at its closest
 * point; the weight is 1 up to 30 degrees, 0 from 90 degrees, smoothstep in
 * c between, and 1 where the node is on or inside the other surface
 * (inside <= 0, inside = n' . (x - x')). */
static double facing_weight(double c, double inside) {
  const double hi = cos(M_PI / 6.0);
  double t;
  if (!(inside > 0)) return 1.0;
  t = c / hi;
  if (t < 0) t = 0;
  if (t > 1) t = 1;
  return t * t * (3.0 - 2.0 * t);
}

/* L with the gap scale: min(Lb, w L2 + (1 - w) Lb), Lb = min(L0, L1). */
static double gap_length(double Lb, double L2, double w) {
  return L2 < Lb ? Lb - w * (Lb - L2) : Lb;
}

/* Integral of rho0 dS over two unit spheres whose surfaces are h apart, with
 * L = gap_length(1, L2, w): L0 = L1 = 1, L2 = c2 (L_R g)^1/2 (eq. 7),
 * L_R = 1/2 (eq. 8), g the distance to the other sphere, w the facing
 * weight of the angle between the spheres' normals at the two closest
 * points; theta from the axis towards the other sphere. */
static double two_sphere_target(double h, double c2, double alpha) {
  const int m = 400000;
  const double D = 2.0 + h; /* distance of the centres */
  double sum = 0.0;
  int i;
  for (i = 0; i < m; ++i) {
    /* points crowd near theta = 0 (t^2 spacing), where L2 varies fastest */
    const double t0 = (double)i / m, t1 = (double)(i + 1) / m;
    const double th0 = M_PI * t0 * t0, th1 = M_PI * t1 * t1, th = 0.5 * (th0 + th1);
    const double dz = D - cos(th);
    const double dist = sqrt(sin(th) * sin(th) + dz * dz); /* to the other centre */
    const double g = dist - 1.0;
    /* the other sphere's normal at the closest point is (x - c') / |x - c'|,
     * so c = -n . n' = (D cos th - 1) / dist */
    const double c = (D * cos(th) - 1.0) / dist;
    const double L = c2 > 0 ? gap_length(1.0, c2 * sqrt(0.5 * g), facing_weight(c, g)) : 1.0;
    sum += rho0(L, alpha) * 2.0 * M_PI * sin(th) * (th1 - th0);
  }
  return 2.0 * sum;
}

/* The same without the facing weight (eq. 7 everywhere), for comparison. */
static double two_sphere_target_unweighted(double h, double c2, double alpha) {
  const int m = 400000;
  double sum = 0.0;
  int i;
  for (i = 0; i < m; ++i) {
    const double t0 = (double)i / m, t1 = (double)(i + 1) / m;
    const double th0 = M_PI * t0 * t0, th1 = M_PI * t1 * t1, th = 0.5 * (th0 + th1);
    const double dz = 2.0 + h - cos(th);
    const double g = sqrt(sin(th) * sin(th) + dz * dz) - 1.0;
    double L = c2 * sqrt(0.5 * g);
    if (L > 1.0) L = 1.0;
    sum += rho0(L, alpha) * 2.0 * M_PI * sin(th) * (th1 - th0);
  }
  return 2.0 * sum;
}

/* ------------------------------------------------------------- sphere --- */

static int cmd_sphere(void) {
  static const double alphas[2] = {0.3, 0.2};
  static const int paper[2] = {162, 362}; /* Sec. 3.1, 3.2 */
  const int lo = quick ? 3 : 2, hi = quick ? 3 : 4;
  int a, level;
  printf("Sphere (Sec. 3.1, 3.2): icosphere of level K restructured at alpha\n");
  printf("%-6s %-5s %7s %7s %10s %10s %6s %8s %8s %8s %6s %7s\n", "alpha", "level", "N in",
         "N out", "int rho0", "exact", "paper", "std l/l0", "Nc 5-7", "min ang", "conv",
         "s");
  for (a = 0; a < 2; ++a) {
    for (level = lo; level <= hi; ++level) {
      asm_mesh *mesh = NULL;
      asm_params *p = NULL;
      asm_restructure_report rep;
      asm_quality q;
      const double exact = 4.0 * M_PI * rho0(1.0, alphas[a]);
      double t0;
      int rc = 1;
      if (params_alpha(&p, alphas[a]) ||
          failed(asm_mesh_create_sphere(&mesh, level, 1.0, NULL), "create sphere"))
        goto next;
      t0 = now();
      if (restructure(mesh, p, &rep) || quality(&q, mesh, p)) goto next;
      printf("%-6.2f %-5d %7lld %7lld %10.1f %10.1f %6d %8.3f %7.1f%% %8.1f %6s %7.2f\n",
             alphas[a], level, (long long)rep.nodes_in, (long long)q.vertices,
             q.target_nodes, exact, paper[a], q.edge_ratio_std, valence_share(&q, 5, 7),
             q.min_angle_deg, rep.converged ? "yes" : "no", now() - t0);
      if (level == 3) {
        char stem[64];
        snprintf(stem, sizeof stem, "sphere_a%.1f", alphas[a]);
        if (write_mesh(mesh, stem)) goto next;
      }
      check(fabs((double)q.vertices - exact) < 0.08 * exact,
            "sphere level %d alpha %.1f: %lld nodes, not within 8 %% of %.1f", level, alphas[a],
            (long long)q.vertices, exact);
      check(valence_below(&q, 5) == 0, "sphere level %d alpha %.1f: nodes with Nc < 5", level,
            alphas[a]);
      rc = 0;
    next:
      asm_mesh_destroy(mesh);
      asm_params_destroy(p);
      if (rc) return 1;
    }
  }
  printf("(int rho0: asm_mesh_quality's target_nodes on the output; exact: 4 pi c0 / "
         "alpha^2)\n");
  return 0;
}

/* ----------------------------------------------------------- particle --- */

static int particle_level(int level, int last) {
  asm_mesh *mesh = NULL;
  asm_params *p = NULL;
  asm_restructure_report rep;
  asm_quality qin, qout;
  double t0;
  char stem[64];
  int rc = 1, k;
  if (params_alpha(&p, 0.2) ||
      failed(asm_mesh_create_star(&mesh, level, shape_particle_radius, NULL, NULL),
             "create particle") ||
      quality(&qin, mesh, p))
    goto done;
  t0 = now();
  if (restructure(mesh, p, &rep) || quality(&qout, mesh, p)) goto done;
  printf("input level %d: %lld nodes, int rho0 dS on the input %.1f\n", level,
         (long long)qin.vertices, qin.target_nodes);
  printf("  restructured at alpha 0.2: %lld nodes (paper, its own particle: 1312), "
         "int rho0 dS on the output %.1f (N / int = %.3f)\n",
         (long long)qout.vertices, qout.target_nodes,
         (double)qout.vertices / qout.target_nodes);
  printf("  %d passes, %s, +%lld -%lld nodes, %lld flips, %.1f s\n", rep.passes,
         rep.converged ? "converged" : "NOT converged", (long long)rep.nodes_added,
         (long long)rep.nodes_removed, (long long)rep.flips, now() - t0);
  printf("  l/l0 mean %.3f std %.3f (min %.3f max %.3f), angles %.1f..%.1f deg\n",
         qout.edge_ratio_mean, qout.edge_ratio_std, qout.edge_ratio_min, qout.edge_ratio_max,
         qout.min_angle_deg, qout.max_angle_deg);
  print_valence(&qout);
  printf("  Nc 5-7: %.1f %%  (paper: two Nc = 9, 35 Nc = 8, the rest 5-7)\n",
         valence_share(&qout, 5, 7));
  snprintf(stem, sizeof stem, "particle_L%d_a0.2", level);
  if (write_mesh(mesh, stem)) goto done;
  if (last && write_mesh(mesh, "particle_a0.2")) goto done;
  {
    FILE *f;
    snprintf(stem, sizeof stem, "particle_L%d_valence.csv", level);
    f = open_csv(stem);
    if (!f) goto done;
    fprintf(f, "nc,count\n");
    for (k = 0; k < ASM_VALENCE_BINS; ++k) fprintf(f, "%d,%lld\n", k, (long long)qout.valence[k]);
    fclose(f);
  }
  check(fabs((double)qout.vertices - qout.target_nodes) < 0.10 * qout.target_nodes,
        "particle level %d: %lld nodes, not within 10 %% of int rho0 = %.1f", level,
        (long long)qout.vertices, qout.target_nodes);
  check(valence_below(&qout, 5) == 0, "particle level %d: nodes with Nc < 5", level);
  check(valence_share(&qout, 5, 7) > 90.0, "particle level %d: only %.1f %% of Nc in 5..7",
        level, valence_share(&qout, 5, 7));
  rc = 0;
done:
  asm_mesh_destroy(mesh);
  asm_params_destroy(p);
  return rc;
}

static int cmd_particle(int level) {
  int lo = quick ? 4 : 5, hi = quick ? 4 : 6, k;
  if (level >= 0) lo = hi = level;
  printf("Fig. 1: the irregular particle (examples/shapes.h) restructured at alpha 0.2\n");
  for (k = lo; k <= hi; ++k)
    if (particle_level(k, k == hi)) return 1;
  return 0;
}

/* ------------------------------------------------------------- strain --- */

typedef struct stage_stats {
  double mean, std, min, max, rms;
} stage_stats;

/* Writes the tension profile of the current mesh: per edge the midpoint's z
 * and z / D, l, l0 (A.4) and the normalised tension (l - l0) / l0. */
static int tension_profile(const asm_mesh *mesh, const asm_params *p, const char *name,
                           double D, stage_stats *st) {
  mesh_data d;
  double *l0;
  double s = 0, s2 = 0;
  FILE *f;
  size_t e;
  if (mesh_data_get(&d, mesh)) return 1;
  l0 = edge_l0(mesh, p, &d);
  f = l0 ? open_csv(name) : NULL;
  if (!f) {
    free(l0);
    mesh_data_free(&d);
    return 1;
  }
  st->min = INFINITY;
  st->max = -INFINITY;
  fprintf(f, "z,z_over_D,l,l0,tension\n");
  for (e = 0; e < d.ne; ++e) {
    const double z = 0.5 * (d.xyz[3 * d.edge[2 * e] + 2] + d.xyz[3 * d.edge[2 * e + 1] + 2]);
    const double l = edge_length(&d, e), g = (l - l0[e]) / l0[e];
    fprintf(f, "%.9g,%.9g,%.9g,%.9g,%.9g\n", z, z / D, l, l0[e], g);
    s += g;
    s2 += g * g;
    if (g < st->min) st->min = g;
    if (g > st->max) st->max = g;
  }
  fclose(f);
  st->mean = s / (double)d.ne;
  st->rms = sqrt(s2 / (double)d.ne);
  st->std = sqrt(fmax(0.0, s2 / (double)d.ne - st->mean * st->mean));
  free(l0);
  mesh_data_free(&d);
  return 0;
}

/* z extent of the mesh (the major axis D, tip to tip) and its largest z. */
static int z_extent(double *out_D, double *out_top, const asm_mesh *mesh) {
  mesh_data d;
  double lo = INFINITY, hi = -INFINITY;
  size_t i;
  if (mesh_data_get(&d, mesh)) return 1;
  for (i = 0; i < d.n; ++i) {
    if (d.xyz[3 * i + 2] < lo) lo = d.xyz[3 * i + 2];
    if (d.xyz[3 * i + 2] > hi) hi = d.xyz[3 * i + 2];
  }
  mesh_data_free(&d);
  *out_D = hi - lo;
  *out_top = hi;
  return 0;
}

static double volume_of(const asm_mesh *mesh) {
  double v = 0;
  return asm_mesh_volume(&v, mesh, ASM_ALL_SURFACES) == ASM_OK ? v : NAN;
}

static int cmd_strain(double dt, double kmax_end, int normal) {
  const double alpha = 0.3;
  const int n_stages = 5;
  asm_mesh *mesh = NULL;
  asm_params *p = NULL;
  asm_velocity *vel = NULL;
  asm_series *series = NULL;
  asm_restructure_report rep;
  asm_quality q;
  double G[9], kmax = 0, D = 0, top = 0, t = 0, t0 = now(), worst_std = 0;
  int stage = 0, rc = 1, steps = 0, unconverged = 0, exact_reached = 0;
  int64_t N_exact_stop = 0;
  FILE *stages = NULL;

  if (dt <= 0) dt = quick ? 0.05 : 0.01;
  if (kmax_end <= 0) kmax_end = quick ? 4.0 : 25.0;
  printf("Fig. 2: sphere (162 nodes) in axisymmetric strain, alpha %.1f, dt %g, until "
         "max kmax >= %g, nodes moved with %s\n",
         alpha, dt, kmax_end, normal ? "n (n . u)" : "u");
  /* eq. (15) with the full velocity u = E . x (an affine map per step: the
   * surface stays an exact spheroid); --normal moves the nodes with n (n . u)
   * only, the library's default for drops. */
  if (params_alpha(&p, alpha) ||
      failed(asm_params_set_int(p, ASM_PARAM_NORMAL_VELOCITY, normal), "normal velocity") ||
      failed(asm_mesh_create_sphere(&mesh, 2, 1.0, NULL), "create sphere") ||
      restructure(mesh, p, &rep) ||
      failed(asm_flow_gradient(G, ASM_FLOW_AXISYMMETRIC_STRAIN), "asm_flow_gradient") ||
      failed(asm_velocity_create_linear(&vel, G, NULL), "asm_velocity_create_linear") ||
      failed(asm_series_create(&series, outdir, "strain"), "asm_series_create") ||
      failed(asm_series_write(series, mesh, 0.0), "asm_series_write"))
    goto done;
  printf("initial sphere restructured: %lld nodes (paper: 162)\n", (long long)rep.nodes_out);
  /* The exact solution: u = E . x maps the unit sphere onto the prolate
   * spheroid with semi-axes a = e^t along z and a^-1/2 across (volume kept),
   * whose tip curvature is a / b^2 = a^2 = e^2t. */
  printf("(exact spheroid at time t: a = e^t, tip curvature e^2t; int exact = int rho0 dS "
         "over it)\n");
  stages = open_csv("strain_stages.csv");
  if (!stages) goto done;
  fprintf(stages, "stage,step,t,D,top,a_exact,kmax,kmax_exact,N,int_rho0_mesh,int_rho0_exact,"
                  "tension_mean,tension_std,tension_rms,tension_min,tension_max\n");
  printf("%5s %6s %7s %7s %7s %7s %7s %6s %8s %8s %7s %7s\n", "stage", "t", "D", "top z",
         "e^t", "kmax", "e^2t", "N", "int mesh", "int ex.", "mean g", "std g");
  for (;;) {
    asm_status s;
    asm_step_report sr;
    /* stage thresholds: sqrt(kmax) evenly from 1 to sqrt(kmax_end) */
    const double r = 1.0 + stage * (sqrt(kmax_end) - 1.0) / (n_stages - 1);
    if (max_curvature(&kmax, mesh, p) || z_extent(&D, &top, mesh)) goto done;
    if (!exact_reached && exp(2.0 * t) >= kmax_end * (1 - 1e-9)) {
      /* the first step at which the exact tip curvature reaches kmax_end */
      exact_reached = 1;
      if (quality(&q, mesh, p)) goto done;
      printf("  exact tip curvature e^2t = %.2f >= %g first at t = %.3f: %lld nodes, fitted "
             "kmax %.2f, int rho0 %.1f, exact int %.1f, top z %.4f (e^t %.4f)\n",
             exp(2.0 * t), kmax_end, t, (long long)q.vertices, kmax, q.target_nodes,
             spheroid_target(exp(t), alpha), top, exp(t));
      N_exact_stop = q.vertices;
    }
    if (stage < n_stages && (kmax >= r * r * (1 - 1e-9) || stage == 0)) {
      char name[64];
      stage_stats st;
      const double a = exp(t), exact = spheroid_target(a, alpha);
      if (quality(&q, mesh, p)) goto done;
      snprintf(name, sizeof name, "strain_tension_%d.csv", stage);
      if (tension_profile(mesh, p, name, D, &st)) goto done;
      snprintf(name, sizeof name, "strain_stage_%d", stage);
      if (write_mesh(mesh, name)) goto done;
      printf("%5d %6.3f %7.3f %7.4f %7.4f %7.3f %7.3f %6lld %8.1f %8.1f %7.4f %7.4f\n", stage, t,
             D, top, a, kmax, a * a, (long long)q.vertices, q.target_nodes, exact, st.mean,
             st.std);
      fprintf(stages,
              "%d,%d,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%lld,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n",
              stage, steps, t, D, top, a, kmax, a * a, (long long)q.vertices, q.target_nodes,
              exact, st.mean, st.std, st.rms, st.min, st.max);
      fflush(stages);
      if (st.std > worst_std) worst_std = st.std;
      check(fabs((double)q.vertices - exact) < 0.10 * exact,
            "strain stage %d: %lld nodes, not within 10 %% of int rho0 = %.1f on the spheroid",
            stage, (long long)q.vertices, exact);
      check(fabs(top - a) < 0.02 * a, "strain stage %d: the tip at z = %.4f, exact %.4f", stage,
            top, a);
      check(valence_below(&q, 5) == 0, "strain stage %d: nodes with Nc < 5", stage);
      ++stage;
      continue; /* the next threshold may be passed too */
    }
    if (kmax >= kmax_end * (1 - 1e-9)) break;
    if (t > 10.0) {
      check(0, "strain: max kmax %.3f after t = %.1f, never reached %g", kmax, t, kmax_end);
      break;
    }
    memset(&sr, 0, sizeof sr);
    sr.struct_size = sizeof sr;
    s = asm_step(mesh, p, vel, dt, &sr);
    if (failed(s, "asm_step")) {
      size_t n = 0;
      asm_mesh_vertex_count(&n, mesh);
      fprintf(stderr, "example_paper: the step from t = %.6g (step %d, %zu nodes) failed\n", t,
              steps, n);
      goto done;
    }
    ++steps;
    unconverged += !sr.restructure_converged;
    if (failed(asm_mesh_time(&t, mesh), "asm_mesh_time") ||
        failed(asm_series_write(series, mesh, t), "asm_series_write"))
      goto done;
  }
  if (failed(asm_mesh_time(&t, mesh), "asm_mesh_time") || quality(&q, mesh, p) ||
      write_mesh(mesh, "strain_final"))
    goto done;
  printf("final (fitted max kmax >= %g): t = %.4f, D = %.4f, fitted kmax %.3f (exact tip "
         "%.3f), %lld nodes (paper: 685 at curvature 25), int rho0 %.1f\n",
         kmax_end, t, D, kmax, exp(2.0 * t), (long long)q.vertices, q.target_nodes);
  printf("  %d steps, %d with an unconverged restructuring, %.1f s; l/l0 std %.3f, Nc 5-7 "
         "%.1f %%, min angle %.1f; polyhedral volume %.4f\n",
         steps, unconverged, now() - t0, q.edge_ratio_std, valence_share(&q, 5, 7),
         q.min_angle_deg, volume_of(mesh));
  print_valence(&q);
  {
    /* The fits' own accuracy: the same nodes moved radially onto the exact
     * spheroid (a = e^t, b = e^-t/2), curvatures fitted again. */
    const double a = exp(t), b = exp(-0.5 * t);
    double kmax_on_exact = 0;
    asm_mesh *c = NULL;
    mesh_data d;
    size_t i;
    if (mesh_data_get(&d, mesh)) goto done;
    for (i = 0; i < d.n; ++i) {
      double *x = d.xyz + 3 * i;
      const double f = sqrt((x[0] * x[0] + x[1] * x[1]) / (b * b) + x[2] * x[2] / (a * a));
      x[0] /= f;
      x[1] /= f;
      x[2] /= f;
    }
    if (failed(asm_mesh_clone(&c, mesh), "asm_mesh_clone") ||
        failed(asm_mesh_set_vertices(c, d.xyz, d.n), "asm_mesh_set_vertices") ||
        max_curvature(&kmax_on_exact, c, p)) {
      asm_mesh_destroy(c);
      mesh_data_free(&d);
      goto done;
    }
    printf("  the same nodes moved onto the exact spheroid: fitted kmax %.3f (exact tip %.3f); "
           "the evolved tip is at z = %.4f, short of e^t by %.4f (%.2f tip radii b^2/a)\n",
           kmax_on_exact, a * a, top, a - top, (a - top) * a / (b * b));
    asm_mesh_destroy(c);
    mesh_data_free(&d);
  }
  check(stage == n_stages, "strain: only %d of %d stages reached", stage, n_stages);
  check(N_exact_stop > 0, "strain: the exact tip curvature never reached %g", kmax_end);
  check(worst_std < 0.25, "strain: normalised tension std %.3f >= 0.25", worst_std);
  /* local parabolic fits at l ~ 0.3 R on a tip whose curvature falls by ~12 %
   * across one ring: the fitted tip curvature is measured within 25 % */
  check(fabs(kmax - exp(2.0 * t)) < 0.25 * exp(2.0 * t),
        "strain: fitted tip curvature %.3f vs the exact e^2t = %.3f", kmax, exp(2.0 * t));
  rc = 0;
done:
  if (stages) fclose(stages);
  asm_series_destroy(series);
  asm_velocity_destroy(vel);
  asm_mesh_destroy(mesh);
  asm_params_destroy(p);
  return rc;
}

/* ---------------------------------------------------------------- tip --- */

/* One Heun step of x' = v by hand, v = u = E . x or v = n (n . u) with the
 * fitted normals (ASM_GEOMETRY_NORMALS), without restructuring. */
static int own_velocity(double *v, const asm_mesh *mesh, const double *G, const double *x,
                        size_t n, int normal) {
  double *nn = normal ? geometry(mesh, NULL, ASM_GEOMETRY_NORMALS, n) : NULL;
  size_t i;
  int a;
  if (normal && !nn) return 1;
  for (i = 0; i < n; ++i) {
    double u[3], un = 0;
    for (a = 0; a < 3; ++a)
      u[a] = G[3 * a] * x[3 * i] + G[3 * a + 1] * x[3 * i + 1] + G[3 * a + 2] * x[3 * i + 2];
    if (normal) {
      for (a = 0; a < 3; ++a) un += u[a] * nn[3 * i + a];
      for (a = 0; a < 3; ++a) u[a] = un * nn[3 * i + a];
    }
    memcpy(v + 3 * i, u, sizeof u);
  }
  free(nn);
  return 0;
}

static int own_heun(asm_mesh *mesh, const double *G, double dt, int normal) {
  size_t n = 0, i;
  double *x, *x1, *v0, *v1;
  int rc = 1;
  if (failed(asm_mesh_vertex_count(&n, mesh), "vertex count")) return 1;
  x = xmalloc(3 * n * sizeof *x);
  x1 = xmalloc(3 * n * sizeof *x1);
  v0 = xmalloc(3 * n * sizeof *v0);
  v1 = xmalloc(3 * n * sizeof *v1);
  if (failed(asm_mesh_get_vertices(x, n, mesh), "get vertices") ||
      own_velocity(v0, mesh, G, x, n, normal))
    goto done;
  for (i = 0; i < 3 * n; ++i) x1[i] = x[i] + dt * v0[i];
  if (failed(asm_mesh_set_vertices(mesh, x1, n), "set vertices") ||
      own_velocity(v1, mesh, G, x1, n, normal))
    goto done;
  for (i = 0; i < 3 * n; ++i) x1[i] = x[i] + 0.5 * dt * (v0[i] + v1[i]);
  if (failed(asm_mesh_set_vertices(mesh, x1, n), "set vertices")) goto done;
  rc = 0;
done:
  free(x);
  free(x1);
  free(v0);
  free(v1);
  return rc;
}

/* Signed distance (+ outside) of (x, y, z) from the spheroid
 * (x^2 + y^2) / b^2 + z^2 / a^2 = 1: Newton on the meridian ellipse's
 * parametric angle. */
static double spheroid_distance(double a, double b, const double *x) {
  const double r = sqrt(x[0] * x[0] + x[1] * x[1]), z = x[2];
  double t = atan2(r / b, z / a), er, ez;
  int it;
  for (it = 0; it < 50; ++it) {
    const double sr = b * sin(t), sz = a * cos(t), dr = b * cos(t), dz = -a * sin(t);
    const double f = (sr - r) * dr + (sz - z) * dz;
    const double fp = dr * dr + dz * dz - (sr - r) * sr - (sz - z) * sz;
    const double step = f / fp;
    t -= step;
    if (fabs(step) < 1e-15) break;
  }
  er = b * sin(t);
  ez = a * cos(t);
  return (r * r / (b * b) + z * z / (a * a) >= 1.0 ? 1.0 : -1.0) *
         sqrt((r - er) * (r - er) + (z - ez) * (z - ez));
}

/* A fixed spheroid (a = e, b = a^-1/2: the strained sphere at t = 1, tip
 * curvature e^2) restructured `calls` times with alpha alternating 0.3 and
 * 0.27, so that every call moves, adds and removes nodes; no flow. Prints
 * the tip curvature and where the nodes are against the exact surface. */
static int fixed_spheroid(int calls) {
  const double a = exp(1.0), b = 1.0 / sqrt(a), k_tip = a / (b * b), r_tip = 1.0 / k_tip;
  asm_mesh *mesh = NULL;
  asm_params *p = NULL;
  int c, rc = 1;
  printf("Fixed spheroid a = %.4f, b = %.4f (tip curvature %.3f, radius r = %.4f), level-4 "
         "input, restructured with alpha 0.3 / 0.27 alternately:\n",
         a, b, k_tip, r_tip);
  printf("%6s %6s %8s %9s %9s %12s %12s %12s\n", "calls", "N", "kmax", "vs exact", "short/r",
         "apex d/r", "shoulder d/r", "mean d");
  if (failed(asm_mesh_create_ellipsoid(&mesh, 4, b, b, a, NULL), "ellipsoid")) goto done;
  for (c = 1; c <= calls; ++c) {
    asm_restructure_report rep;
    if (params_alpha(&p, c % 2 ? 0.3 : 0.27) || restructure(mesh, p, &rep)) goto done;
    asm_params_destroy(p);
    p = NULL;
    if (c == 1 || c == 10 || c == 100 || c == calls) {
      mesh_data d;
      double kmax = 0, top = 0, apex = 0, shoulder = 0, mean = 0;
      size_t i, na = 0, ns = 0;
      if (params_alpha(&p, 0.3) || max_curvature(&kmax, mesh, p) || mesh_data_get(&d, mesh))
        goto done;
      for (i = 0; i < d.n; ++i) {
        const double *x = d.xyz + 3 * i, depth = (a - fabs(x[2])) / r_tip;
        const double dist = spheroid_distance(a, b, x);
        if (fabs(x[2]) > top) top = fabs(x[2]);
        mean += dist / (double)d.n;
        if (depth < 0.5) {
          apex += dist;
          ++na;
        } else if (depth >= 1 && depth < 8) {
          shoulder += dist;
          ++ns;
        }
      }
      printf("%6d %6zu %8.3f %+8.1f%% %9.4f %+12.4f %+12.4f %+12.2e\n", c, d.n, kmax,
             100.0 * (kmax / k_tip - 1.0), (a - top) / r_tip, na ? apex / na / r_tip : 0.0,
             ns ? shoulder / ns / r_tip : 0.0, mean);
      mesh_data_free(&d);
    }
  }
  printf("  (apex: nodes within 0.5 r of the tip height, shoulders 1-8 r below it; d the "
         "signed distance from the exact spheroid, + outside)\n");
  rc = 0;
done:
  asm_params_destroy(p);
  asm_mesh_destroy(mesh);
  return rc;
}

/* Where the blunting of the strained tip comes from: the same flow stepped
 * with and without restructuring, with the full or the normal velocity.
 * The reference is the exact image of the unit sphere under the Heun steps
 * themselves (for the linear u, Heun is x -> (I + dt E + dt^2 E^2 / 2) x:
 * the spheroid a = (1 + dt + dt^2/2)^n, b = (1 - dt/2 + dt^2/8)^n, tip
 * curvature a / b^2), so any dt -- 1, 10 or 100 restructurings up to t = 1
 * with --dt 1, 0.1, 0.01 -- is compared with its own exact surface. */
static int cmd_tip(double dt, double t_end) {
  static const char *how[3] = {"by hand, no restructuring", "by hand + asm_restructure",
                               "asm_step"};
  double G[9], A, B;
  int mode, normal, k, steps;
  asm_params *p = NULL;
  if (dt <= 0) dt = 0.02;
  if (t_end <= 0) t_end = 1.0;
  steps = (int)floor(t_end / dt + 0.5);
  A = pow(1.0 + dt + 0.5 * dt * dt, steps);
  B = pow(1.0 - 0.5 * dt + 0.125 * dt * dt, steps);
  if (params_alpha(&p, 0.3) ||
      failed(asm_flow_gradient(G, ASM_FLOW_AXISYMMETRIC_STRAIN), "asm_flow_gradient"))
    return 1;
  printf("Tip of the strained sphere at t = %g (dt %g, %d Heun steps), alpha 0.3: exact tip "
         "z = %.4f, tip curvature %.3f (Heun's image of the sphere; e^t = %.4f, e^2t = %.3f)\n",
         steps * dt, dt, steps, A, A / (B * B), exp(steps * dt), exp(2.0 * steps * dt));
  printf("%-28s %-9s %6s %8s %9s %8s %9s\n", "stepping", "velocity", "N", "top z", "short by",
         "kmax", "vs exact");
  for (mode = 0; mode < 3; ++mode)
    for (normal = 0; normal < 2; ++normal) {
      asm_mesh *mesh = NULL;
      asm_velocity *vel = NULL;
      mesh_data d;
      double kmax = 0, top = -INFINITY;
      size_t i;
      int rc = 1;
      asm_restructure_report rep;
      /* without restructuring: a fixed fine mesh (level 4, 2562 nodes);
       * with it: the Fig. 2 start (level 2 restructured at alpha 0.3) */
      if (failed(asm_mesh_create_sphere(&mesh, mode == 0 ? 4 : 2, 1.0, NULL), "sphere") ||
          failed(asm_params_set_int(p, ASM_PARAM_NORMAL_VELOCITY, normal), "normal velocity") ||
          failed(asm_velocity_create_linear(&vel, G, NULL), "velocity") ||
          (mode > 0 && restructure(mesh, p, &rep)))
        goto next;
      for (k = 0; k < steps; ++k) {
        if (mode == 2) {
          if (failed(asm_step(mesh, p, vel, dt, NULL), "asm_step")) goto next;
        } else {
          if (own_heun(mesh, G, dt, normal)) goto next;
          if (mode == 1 && restructure(mesh, p, &rep)) goto next;
        }
      }
      if (max_curvature(&kmax, mesh, p) || mesh_data_get(&d, mesh)) goto next;
      for (i = 0; i < d.n; ++i)
        if (d.xyz[3 * i + 2] > top) top = d.xyz[3 * i + 2];
      printf("%-28s %-9s %6zu %8.4f %9.4f %8.3f %+8.1f%%\n", how[mode], normal ? "n (n.u)" : "u",
             d.n, top, A - top, kmax, 100.0 * (kmax / (A / (B * B)) - 1.0));
      mesh_data_free(&d);
      rc = 0;
    next:
      asm_velocity_destroy(vel);
      asm_mesh_destroy(mesh);
      if (rc) {
        asm_params_destroy(p);
        return 1;
      }
    }
  asm_params_destroy(p);
  return 0;
}

/* ---------------------------------------------------------------- gap --- */

/* Writes the surface s of a mesh alone, as STEM.off. */
static int write_surface(const mesh_data *d, int32_t s, const char *stem) {
  int32_t *map = xmalloc(d->n * sizeof *map), *tri = xmalloc(3 * d->nt * sizeof *tri);
  double *xyz = xmalloc(3 * d->n * sizeof *xyz);
  size_t i, nv = 0, nt = 0;
  asm_mesh *m = NULL;
  char name[512];
  int rc = 1;
  for (i = 0; i < d->n; ++i) {
    map[i] = -1;
    if (d->surface[i] == s) {
      memcpy(xyz + 3 * nv, d->xyz + 3 * i, 3 * sizeof *xyz);
      map[i] = (int32_t)nv++;
    }
  }
  for (i = 0; i < d->nt; ++i)
    if (d->surface[d->tri[3 * i]] == s) {
      tri[3 * nt] = map[d->tri[3 * i]];
      tri[3 * nt + 1] = map[d->tri[3 * i + 1]];
      tri[3 * nt + 2] = map[d->tri[3 * i + 2]];
      ++nt;
    }
  snprintf(name, sizeof name, "%s.off", stem);
  if (!failed(asm_mesh_create(&m, xyz, nv, tri, nt), "surface mesh") &&
      !failed(asm_mesh_write(m, path(name), ASM_FORMAT_OFF, NULL), path(name)))
    rc = 0;
  asm_mesh_destroy(m);
  free(map);
  free(tri);
  free(xyz);
  return rc;
}

static int gap_case(double h, double alpha, int level) {
  const double c2 = 0.5;
  const double ca[3] = {0.0, 0.0, -(1.0 + 0.5 * h)}, cb[3] = {0.0, 0.0, 1.0 + 0.5 * h};
  asm_mesh *a = NULL, *b = NULL, *mesh = NULL;
  asm_params *p = NULL;
  asm_restructure_report rep;
  asm_quality q;
  mesh_data d;
  double *gap = NULL, *L = NULL, *curv = NULL, *l0 = NULL, *nodeL2 = NULL, *nrm = NULL,
         *wgt = NULL;
  double t0, sum_l = 0, sum_pred = 0, sum_L = 0, sum_l0 = 0, hmin = INFINITY, vol[2] = {0, 0};
  const double exact = two_sphere_target(h, c2, alpha),
               exact_unweighted = two_sphere_target_unweighted(h, c2, alpha),
               exact_nogap = 2.0 * 4.0 * M_PI * rho0(1.0, alpha);
  size_t i, e, n_gap = 0, n_far = 0, n_w0 = 0;
  char stem[64], name[96];
  FILE *f = NULL;
  int rc = 1;
  memset(&d, 0, sizeof d);
  if (params_alpha(&p, alpha) ||
      failed(asm_params_set_double(p, ASM_PARAM_GAP_COEFFICIENT, c2), "gap coefficient") ||
      failed(asm_mesh_create_sphere(&a, level, 1.0, ca), "create sphere") ||
      failed(asm_mesh_create_sphere(&b, level, 1.0, cb), "create sphere") ||
      failed(asm_mesh_merge(&mesh, a, b), "asm_mesh_merge"))
    goto done;
  t0 = now();
  if (restructure(mesh, p, &rep) || quality(&q, mesh, p) || mesh_data_get(&d, mesh)) goto done;
  gap = geometry(mesh, p, ASM_GEOMETRY_GAP, d.n);
  L = geometry(mesh, p, ASM_GEOMETRY_LENGTH_SCALE, d.n);
  curv = geometry(mesh, p, ASM_GEOMETRY_CURVATURES, d.n);
  nrm = geometry(mesh, p, ASM_GEOMETRY_NORMALS, d.n);
  l0 = edge_l0(mesh, p, &d);
  if (!gap || !L || !curv || !nrm || !l0 || failed(asm_mesh_volume(&vol[0], mesh, 0), "volume") ||
      failed(asm_mesh_volume(&vol[1], mesh, 1), "volume"))
    goto done;

  /* L at each node from eq. (5-8) with the facing weight: h from
   * ASM_GEOMETRY_GAP, L1 from the node's curvatures, L1' and the normal n'
   * from those of the nearest node of the other surface (closest point,
   * eq. 8), L0 the surface's volume radius. Brute force: a few thousand
   * nodes. */
  nodeL2 = xmalloc(d.n * sizeof *nodeL2);
  wgt = xmalloc(d.n * sizeof *wgt);
  for (i = 0; i < d.n; ++i) {
    size_t j, best = i;
    double bd = INFINITY, L1, L1p, LR, Lb, c = 0, in = 0;
    const double L0s = cbrt(3.0 * vol[d.surface[i]] / (4.0 * M_PI));
    int a;
    for (j = 0; j < d.n; ++j) {
      double dx, dy, dz, dd;
      if (d.surface[j] == d.surface[i]) continue;
      dx = d.xyz[3 * i] - d.xyz[3 * j];
      dy = d.xyz[3 * i + 1] - d.xyz[3 * j + 1];
      dz = d.xyz[3 * i + 2] - d.xyz[3 * j + 2];
      dd = dx * dx + dy * dy + dz * dz;
      if (dd < bd) {
        bd = dd;
        best = j;
      }
    }
    L1 = curvature_length(curv[2 * i], curv[2 * i + 1]);
    L1p = curvature_length(curv[2 * best], curv[2 * best + 1]);
    LR = 1.0 / (1.0 / L1 + 1.0 / L1p);
    for (a = 0; a < 3; ++a) {
      c -= nrm[3 * i + a] * nrm[3 * best + a];
      in += nrm[3 * best + a] * (d.xyz[3 * i + a] - d.xyz[3 * best + a]);
    }
    wgt[i] = facing_weight(c, in);
    Lb = L1 < L0s ? L1 : L0s;
    nodeL2[i] = gap_length(Lb, c2 * sqrt(LR * gap[i]), wgt[i]);
    if (gap[i] < hmin) hmin = gap[i];
    if (wgt[i] == 0) ++n_w0;
    /* the far hemispheres: beyond each sphere's centre, seen from the gap */
    if (d.surface[i] == 0 ? d.xyz[3 * i + 2] < ca[2] : d.xyz[3 * i + 2] > cb[2]) ++n_far;
  }

  snprintf(stem, sizeof stem, "gap_h%g", h);
  snprintf(name, sizeof name, "%s_edges.csv", stem);
  f = open_csv(name);
  if (!f) goto done;
  fprintf(f, "surface,rho,z,l,l0,alpha_L,alpha_L_eq5_8,h,alpha,c2,facing_weight\n");
  for (e = 0; e < d.ne; ++e) {
    const int32_t u = d.edge[2 * e], v = d.edge[2 * e + 1];
    const double *x = d.xyz + 3 * u, *y = d.xyz + 3 * v;
    const double mx = 0.5 * (x[0] + y[0]), my = 0.5 * (x[1] + y[1]), mz = 0.5 * (x[2] + y[2]);
    const double rho = sqrt(mx * mx + my * my), l = edge_length(&d, e);
    const double aL = alpha * 0.5 * (L[u] + L[v]), aL2 = alpha * 0.5 * (nodeL2[u] + nodeL2[v]);
    const double hh = 0.5 * (gap[u] + gap[v]);
    fprintf(f, "%d,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%g,%g,%.6g\n", d.surface[u], rho, mz, l,
            l0[e], aL, aL2, hh, alpha, c2, 0.5 * (wgt[u] + wgt[v]));
    /* "near the gap": the film where the gap is at most 2 h (rho^2 <~ h) */
    if (hh <= 2.0 * h) {
      sum_l += l;
      sum_pred += aL2;
      sum_L += aL;
      sum_l0 += l0[e];
      ++n_gap;
    }
  }
  fclose(f);
  f = NULL;
  if (write_mesh(mesh, stem)) goto done;
  snprintf(name, sizeof name, "%s_surface0", stem);
  if (write_surface(&d, 0, name)) goto done;

  printf("h = %g, c2 = %.1f, alpha = %.2f, two level-%d icospheres (%lld nodes in):\n", h, c2,
         alpha, level, (long long)rep.nodes_in);
  printf("  restructured: %lld nodes (%s, %d passes, %.1f s); int rho0 dS: mesh %.2f, exact "
         "surfaces %.2f; without the gap scale (c2 = 0) %.1f; eq. 7 unweighted %.1f\n",
         (long long)q.vertices, rep.converged ? "converged" : "NOT converged", rep.passes,
         now() - t0, q.target_nodes, exact, exact_nogap, exact_unweighted);
  printf("  far hemispheres: %zu nodes, %.1f per unit area (one sphere's rho0 = c0 / alpha^2 = "
         "%.1f, ratio %.3f); facing weight 0 at %zu of %zu nodes\n",
         n_far, (double)n_far / (4.0 * M_PI), rho0(1.0, alpha),
         (double)n_far / (4.0 * M_PI) / rho0(1.0, alpha), n_w0, d.n);
  printf("  smallest node gap %.5f; %zu edges where the gap <= 2h:\n", hmin, n_gap);
  if (n_gap) {
    printf("    mean l %.5f, mean alpha L (eq. 5-8, weighted) %.5f (ratio %.3f), mean alpha L "
           "(LENGTH_SCALE) %.5f, mean l0 (A.4) %.5f (l / l0 %.3f)\n",
           sum_l / n_gap, sum_pred / n_gap, sum_l / sum_pred, sum_L / n_gap, sum_l0 / n_gap,
           sum_l / sum_l0);
    printf("    alpha c2 (L_R h)^1/2 with L_R = 1/2 at the gap centre: %.5f\n",
           alpha * c2 * sqrt(0.5 * h));
  }
  print_valence(&q);
  check(n_gap > 0, "gap h %g: no edge in the gap", h);
  if (n_gap) {
    check(sum_l / sum_pred > 0.75 && sum_l / sum_pred < 1.35,
          "gap h %g: mean edge %.5f vs alpha L2 %.5f (ratio %.3f, outside 0.75..1.35)", h,
          sum_l / n_gap, sum_pred / n_gap, sum_l / sum_pred);
    check(fabs(sum_L / sum_pred - 1.0) < 0.15,
          "gap h %g: the library's alpha L %.5f differs from eq. 7-8's %.5f by > 15 %%", h,
          sum_L / n_gap, sum_pred / n_gap);
  }
  /* The far sides are not refined: their node density is an isolated
   * sphere's (within 10 %: the count scatters by a few % about int rho0). */
  check(fabs((double)n_far / (4.0 * M_PI) / rho0(1.0, alpha) - 1.0) < 0.10,
        "gap h %g: %zu nodes on the far hemispheres, not within 10 %% of an isolated "
        "sphere's %.1f",
        h, n_far, 4.0 * M_PI * rho0(1.0, alpha));
  check(fabs((double)q.vertices - exact) < 0.10 * exact,
        "gap h %g: %lld nodes, not within 10 %% of int rho0 = %.1f on the exact spheres", h,
        (long long)q.vertices, exact);
  check(valence_below(&q, 5) == 0, "gap h %g: nodes with Nc < 5", h);
  rc = 0;
done:
  if (f) fclose(f);
  free(gap);
  free(L);
  free(curv);
  free(l0);
  free(nodeL2);
  free(nrm);
  free(wgt);
  mesh_data_free(&d);
  asm_mesh_destroy(a);
  asm_mesh_destroy(b);
  asm_mesh_destroy(mesh);
  asm_params_destroy(p);
  return rc;
}

static int cmd_gap(double h, double alpha, int level) {
  printf("Two spheres at a small gap (eq. 7-8, c2 = 0.5 as in Sec. 4.4)\n");
  if (alpha <= 0) alpha = quick ? 0.3 : 0.2;
  if (level < 0) level = quick ? 3 : 4;
  if (h > 0) return gap_case(h, alpha, level);
  if (gap_case(0.05, alpha, level)) return 1;
  return quick ? 0 : gap_case(0.01, alpha, level);
}

/* --------------------------------------------------------------- main --- */

static int usage(void) {
  fprintf(stderr,
          "usage: example_paper sphere|particle|strain|gap|tip [--quick] [--out DIR]\n"
          "         [--level K] [--dt T] [--kmax K] [--normal] [--h H] [--alpha A] [--t T]\n"
          "         [--calls N]\n");
  return 2;
}

/* mkdir -p: creates the directory and any missing parents. */
static int make_directories(const char *dir) {
  char buf[4096];
  size_t i, n = strlen(dir);
  if (n == 0 || n >= sizeof buf) {
    errno = ENAMETOOLONG;
    return 1;
  }
  memcpy(buf, dir, n + 1);
  for (i = 1; i <= n; ++i) {
    if (buf[i] != '/' && buf[i] != '\0') continue;
    buf[i] = '\0';
    if (mkdir(buf, 0777) != 0 && errno != EEXIST) return 1;
    buf[i] = dir[i];
  }
  return 0;
}

static int number(double *out, const char *text, const char *what) {
  char *end = NULL;
  errno = 0;
  *out = strtod(text, &end);
  if (*text == '\0' || *end != '\0' || errno || !isfinite(*out) || *out <= 0) {
    fprintf(stderr, "example_paper: %s '%s' is not a positive number\n", what, text);
    return 1;
  }
  return 0;
}

int main(int argc, char **argv) {
  const char *cmd;
  double dt = 0, kmax = 0, h = 0, alpha = 0, tend = 0, value;
  int level = -1, normal = 0, calls = 0, i, rc;
  if (argc < 2) return usage();
  cmd = argv[1];
  for (i = 2; i < argc; ++i) {
    const char *o = argv[i];
    if (strcmp(o, "--quick") == 0) {
      quick = 1;
    } else if (strcmp(o, "--normal") == 0) {
      normal = 1;
    } else if (i + 1 < argc && strcmp(o, "--out") == 0) {
      outdir = argv[++i];
    } else if (i + 1 < argc && (strcmp(o, "--level") == 0 || strcmp(o, "--dt") == 0 ||
                                strcmp(o, "--kmax") == 0 || strcmp(o, "--h") == 0 ||
                                strcmp(o, "--alpha") == 0 || strcmp(o, "--t") == 0 ||
                                strcmp(o, "--calls") == 0)) {
      if (number(&value, argv[++i], o)) return 2;
      if (strcmp(o, "--level") == 0) {
        if (value != floor(value) || value > 8) {
          fprintf(stderr, "example_paper: --level must be 0..8\n");
          return 2;
        }
        level = (int)value;
      } else if (strcmp(o, "--dt") == 0) {
        dt = value;
      } else if (strcmp(o, "--kmax") == 0) {
        kmax = value;
      } else if (strcmp(o, "--h") == 0) {
        h = value;
      } else if (strcmp(o, "--calls") == 0) {
        if (value != floor(value) || value > 100000) {
          fprintf(stderr, "example_paper: --calls must be 1..100000\n");
          return 2;
        }
        calls = (int)value;
      } else if (strcmp(o, "--t") == 0) {
        tend = value;
      } else {
        alpha = value;
      }
    } else {
      return usage();
    }
  }
  if (make_directories(outdir)) {
    fprintf(stderr, "example_paper: cannot create directory '%s': %s\n", outdir,
            strerror(errno));
    return 1;
  }
  if (strcmp(cmd, "sphere") == 0)
    rc = cmd_sphere();
  else if (strcmp(cmd, "particle") == 0)
    rc = cmd_particle(level);
  else if (strcmp(cmd, "strain") == 0)
    rc = cmd_strain(dt, kmax, normal);
  else if (strcmp(cmd, "gap") == 0)
    rc = cmd_gap(h, alpha, level);
  else if (strcmp(cmd, "tip") == 0)
    rc = calls > 0 ? fixed_spheroid(calls) : cmd_tip(dt, tend);
  else
    return usage();
  if (rc) return 1;
  if (checks_failed) {
    fprintf(stderr, "example_paper %s: %d check(s) failed\n", cmd, checks_failed);
    return 3;
  }
  return 0;
}
