/*
 * c.restructure: asm_restructure and its report, length-scale callbacks,
 * asm_mesh_geometry and asm_mesh_quality through the public C API.
 *
 * What the numbers are compared with:
 *  - node counts on the unit sphere: the paper's Sec. 3 (162 nodes at
 *    alpha = 0.3, 362 at alpha = 0.2), within 5 %;
 *  - the geometry of a sphere of radius R: n = (x - c) / R, kmin = kmax =
 *    1 / R, L = min(L0, L1) with L0 the volume-equivalent radius of the
 *    polyhedron (eq. 5) and L1 = R (eq. 6), rho0 = c0 / (alpha L)^2 (eq. 14);
 *  - the quality measures: recomputed here from the triangles and from the
 *    per-vertex DENSITY and EDGE_LENGTH quantities (node area = a third of
 *    the adjacent triangles; l0 = (l0'_a + l0'_b) / 2, eq. A.4; E = 1/2 sum
 *    (l - l0)^2, eq. 1), and the icosphere's known valences (12 of 5, the
 *    rest 6).
 */
#include <math.h>

#include "test_util.h"

#define C0 1.1547005383792515 /* 2 / sqrt(3), eq. (14) */
#define PI 3.14159265358979323846

static asm_params* params_alpha(double alpha) {
  asm_params* p = NULL;
  TU_OK(asm_params_create(&p));
  TU_OK(asm_params_set_double(p, ASM_PARAM_ALPHA, alpha));
  TU_OK(asm_params_set_int(p, ASM_PARAM_MAX_THREADS, 1));
  return p;
}

static size_t vertex_count(const asm_mesh* m) {
  size_t n = 0;
  TU_OK(asm_mesh_vertex_count(&n, m));
  return n;
}

static asm_restructure_report new_report(void) {
  asm_restructure_report r;
  memset(&r, 0, sizeof r);
  r.struct_size = sizeof r;
  return r;
}

/* Snapshot of a mesh's arrays, to check "unchanged" bit for bit. */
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

/* Consistency of a filled report with the mesh it describes. */
static void check_report(const asm_restructure_report* r, const asm_mesh* m, size_t nodes_in) {
  assert_int_equal(r->struct_size, sizeof *r);
  assert_int_equal(r->nodes_in, (int64_t)nodes_in);
  assert_int_equal(r->nodes_out, (int64_t)vertex_count(m));
  assert_int_equal(r->nodes_in + r->nodes_added - r->nodes_removed, r->nodes_out);
  assert_true(r->passes >= 1);
  assert_true(r->relax_iterations >= 0 && r->flips >= 0);
  assert_true(r->energy_before >= 0 && r->energy_after >= 0);
  assert_true(isfinite(r->max_tension) && r->max_tension >= 0);
  assert_true(isfinite(r->max_speed) && r->max_speed >= 0);
  assert_true(r->target_nodes > 0);
  assert_true(r->seconds >= 0);
}

/* ------------------------------------------------------------ node counts */

static void sphere_count(int32_t level, double alpha, double paper) {
  asm_mesh* m = tu_sphere(level, 1.0, NULL);
  asm_params* p = params_alpha(alpha);
  asm_restructure_report r = new_report();
  const size_t n0 = vertex_count(m);
  size_t n;
  TU_OK(asm_restructure(m, p, &r));
  check_report(&r, m, n0);
  assert_int_equal(r.converged, 1);
  n = vertex_count(m);
  if (fabs((double)n - paper) > 0.05 * paper)
    fail_msg("level %d, alpha %g: %zu nodes, paper %g", level, alpha, n, paper);
  /* The count follows the integral of rho0 on the output (Sec. 2.1). */
  assert_true(fabs((double)n - r.target_nodes) < 0.05 * r.target_nodes);
  asm_params_destroy(p);
  asm_mesh_destroy(m);
}

static void test_sphere_alpha03(void** state) {
  (void)state;
  sphere_count(3, 0.3, 162);
}

static void test_sphere_alpha02(void** state) {
  (void)state;
  sphere_count(3, 0.2, 362);
}

static void test_refinement_report(void** state) {
  asm_mesh* m = tu_sphere(2, 1.0, NULL);
  asm_params* p = params_alpha(0.2);
  asm_restructure_report r = new_report();
  (void)state;
  TU_OK(asm_restructure(m, p, &r));
  check_report(&r, m, 162);
  assert_int_equal(r.converged, 1);
  assert_true(r.nodes_out > r.nodes_in);
  assert_true(r.nodes_added > 0);
  /* Refinement relaxes the springs: the input's edges are ~1.5x too long. */
  assert_true(r.energy_after < r.energy_before);
  /* A NULL report is allowed. */
  TU_OK(asm_restructure(m, p, NULL));
  asm_params_destroy(p);
  asm_mesh_destroy(m);
}

static double max_radius_error(const asm_mesh* m) {
  double *xyz, worst = 0;
  int32_t* tri;
  size_t nv, nt, i;
  tu_arrays(m, &xyz, &nv, &tri, &nt);
  for (i = 0; i < nv; ++i) {
    const double* x = xyz + 3 * i;
    worst = fmax(worst, fabs(sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]) - 1.0));
  }
  free(xyz);
  free(tri);
  return worst;
}

/* Restructuring a restructured mesh again changes (almost) nothing
 * (docs/remesher.md, "Surface drift"):
 *  - node count within 1 %, at alpha 0.2 (~362 nodes; at 0.3, ~163 nodes,
 *    the second call's curvature fits on the coarser mesh bias rho0 and the
 *    count can move by 1-2 %, see the C API section of docs/remesher.md);
 *  - every node within 1e-4 of the unit sphere after both calls (nodes stay
 *    on the input's smooth surface);
 *  - polyhedral volume and area within 1e-4 of what the change of node count
 *    alone gives: the inscribed polyhedron's deficit d = 1 - V / (4 pi / 3)
 *    (or 1 - A / 4 pi) scales as 1 / N, so N -> N + dN changes V by
 *    d dN / N. */
static void test_again_changes_little(void** state) {
  asm_mesh* m = tu_sphere(3, 1.0, NULL);
  asm_params* p = params_alpha(0.2);
  asm_restructure_report r = new_report();
  double v1, a1, v2, a2, dn, dv, da;
  size_t n1, n2;
  (void)state;
  TU_OK(asm_restructure(m, p, NULL));
  assert_true(max_radius_error(m) < 1e-4);
  n1 = vertex_count(m);
  TU_OK(asm_mesh_volume(&v1, m, ASM_ALL_SURFACES));
  TU_OK(asm_mesh_area(&a1, m, ASM_ALL_SURFACES));
  TU_OK(asm_restructure(m, p, &r));
  assert_true(max_radius_error(m) < 1e-4);
  n2 = vertex_count(m);
  TU_OK(asm_mesh_volume(&v2, m, ASM_ALL_SURFACES));
  TU_OK(asm_mesh_area(&a2, m, ASM_ALL_SURFACES));
  assert_int_equal(r.converged, 1);
  if (fabs((double)n2 - (double)n1) > 0.01 * (double)n1 + 0.5)
    fail_msg("%zu -> %zu nodes on the second restructuring", n1, n2);
  dn = ((double)n2 - (double)n1) / (double)n1;
  dv = v2 / v1 - 1 - (1 - v1 / (4.0 * PI / 3.0)) * dn;
  da = a2 / a1 - 1 - (1 - a1 / (4.0 * PI)) * dn;
  if (fabs(dv) > 1e-4 || fabs(da) > 1e-4)
    fail_msg("%zu -> %zu nodes: volume %.9g -> %.9g, area %.9g -> %.9g (drift %g, %g)", n1, n2, v1,
             v2, a1, a2, dv, da);
  asm_params_destroy(p);
  asm_mesh_destroy(m);
}

/* The "restructuring an already restructured mesh changes little:
 * under 1 % of nodes added or removed", on the inputs where one engine call
 * did not meet it (docs/remesher.md, "Rounds"; measured 2026-12-22 with a
 * single call: 26 %, 12 %, 4.8 %, 7.8 %; asm_restructure now repeats itself
 * on its own output while a round changes more than 1 %): ellipsoids far
 * from their targets, refined from coarse inputs or coarsened at alpha 0.3,
 * where the output's own fits see the surface differently from the input's. */
static void test_again_changes_little_on_ellipsoids(void** state) {
  static const struct {
    int32_t level;
    double c, alpha;
  } cases[] = {{4, 4.0, 0.3}, {2, 4.0, 0.2}, {2, 2.0, 0.2}, {3, 2.0, 0.3}};
  size_t k;
  (void)state;
  for (k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
    asm_mesh* m = NULL;
    asm_params* p = params_alpha(cases[k].alpha);
    asm_restructure_report r1 = new_report(), r2 = new_report();
    TU_OK(asm_mesh_create_ellipsoid(&m, cases[k].level, 1.0, 1.0, cases[k].c, NULL));
    TU_OK(asm_restructure(m, p, &r1));
    TU_OK(asm_restructure(m, p, &r2));
    assert_int_equal(r2.converged, 1);
    if ((double)(r2.nodes_added + r2.nodes_removed) > 0.01 * (double)r2.nodes_out)
      fail_msg("1:1:%g from level %d at alpha %g: %lld -> %lld nodes, then +%lld -%lld", cases[k].c,
               (int)cases[k].level, cases[k].alpha, (long long)r1.nodes_in, (long long)r1.nodes_out,
               (long long)r2.nodes_added, (long long)r2.nodes_removed);
    asm_params_destroy(p);
    asm_mesh_destroy(m);
  }
}

/* History independence (Sec. 2: the mesh depends on the shape, not on how
 * it was reached): the ellipsoid 1:1:2 at alpha 0.2 from the generator's
 * level-3 mesh and from the same connectivity with every node moved
 * tangentially at random by up to 0.3 edge lengths (on the ellipsoid: a
 * jittered unit sphere, renormalised, then scaled). Node counts within 3 %,
 * std of l / l0 within 0.02. */
static asm_mesh* jittered_ellipsoid(int32_t level, double c) {
  asm_mesh *s = tu_sphere(level, 1.0, NULL), *m = NULL;
  double* xyz;
  int32_t* tri;
  size_t nv, nt, i;
  unsigned long seed = 12345;
  int d;
  tu_arrays(s, &xyz, &nv, &tri, &nt);
  for (i = 0; i < nv; ++i) {
    double *x = xyz + 3 * i, r;
    for (d = 0; d < 3; ++d) {
      seed = seed * 6364136223846793005UL + 1442695040888963407UL;
      x[d] += 0.3 * 0.15 * (2.0 * (double)(seed >> 11) / 9007199254740992.0 - 1.0);
    }
    r = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
    for (d = 0; d < 3; ++d) x[d] /= r;
    x[2] *= c;
  }
  TU_OK(asm_mesh_create(&m, xyz, nv, tri, nt));
  free(xyz);
  free(tri);
  asm_mesh_destroy(s);
  return m;
}

static void test_history_independence(void** state) {
  asm_mesh *a = NULL, *b = jittered_ellipsoid(3, 2.0);
  asm_params* p = params_alpha(0.2);
  asm_quality qa, qb;
  (void)state;
  TU_OK(asm_mesh_create_ellipsoid(&a, 3, 1.0, 1.0, 2.0, NULL));
  TU_OK(asm_restructure(a, p, NULL));
  TU_OK(asm_restructure(b, p, NULL));
  memset(&qa, 0, sizeof qa);
  qa.struct_size = sizeof qa;
  qb = qa;
  TU_OK(asm_mesh_quality(&qa, a, p));
  TU_OK(asm_mesh_quality(&qb, b, p));
  if (fabs((double)qa.vertices - (double)qb.vertices) > 0.03 * (double)qa.vertices ||
      fabs(qa.edge_ratio_std - qb.edge_ratio_std) > 0.02)
    fail_msg("generator: %lld nodes, std %.4f; jittered: %lld nodes, std %.4f",
             (long long)qa.vertices, qa.edge_ratio_std, (long long)qb.vertices, qb.edge_ratio_std);
  asm_params_destroy(p);
  asm_mesh_destroy(a);
  asm_mesh_destroy(b);
}

/* ------------------------------------------------------ length callbacks */

typedef struct hemi_state {
  int calls;
  size_t n;
  int not_infinite; /* out_length did not arrive filled with +INFINITY */
  double worst_normal, worst_curvature;
} hemi_state;

/* Halves L where the field "refine" is > 0.5 (the upper hemisphere). */
static int hemi_fn(double* out, const asm_mesh* mesh, const double* xyz, const double* nrm,
                   const double* curv, size_t n, void* user_data) {
  hemi_state* h = (hemi_state*)user_data;
  double* f = (double*)malloc(n * sizeof *f);
  size_t i;
  h->calls++;
  h->n = n;
  if (!f || asm_mesh_field_get(f, n, mesh, "refine") != ASM_OK) {
    free(f);
    return 1;
  }
  for (i = 0; i < n; ++i) {
    const double *x = xyz + 3 * i, *nv = nrm + 3 * i;
    const double r = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
    double e = 0;
    int c;
    if (!(isinf(out[i]) && out[i] > 0)) h->not_infinite = 1;
    for (c = 0; c < 3; ++c) e += (nv[c] - x[c] / r) * (nv[c] - x[c] / r);
    if (sqrt(e) > h->worst_normal) h->worst_normal = sqrt(e);
    for (c = 0; c < 2; ++c)
      if (fabs(curv[2 * i + c] - 1.0) > h->worst_curvature)
        h->worst_curvature = fabs(curv[2 * i + c] - 1.0);
    if (f[i] > 0.5) out[i] = 0.5;
  }
  free(f);
  return 0;
}

static void hemisphere_counts(const asm_mesh* m, size_t* upper, size_t* lower) {
  double* xyz;
  int32_t* tri;
  size_t nv, nt, i;
  tu_arrays(m, &xyz, &nv, &tri, &nt);
  *upper = *lower = 0;
  for (i = 0; i < nv; ++i) {
    if (xyz[3 * i + 2] > 0.1) ++*upper;
    if (xyz[3 * i + 2] < -0.1) ++*lower;
  }
  free(xyz);
  free(tri);
}

static void test_callback_refines_a_hemisphere(void** state) {
  asm_mesh* m = tu_sphere(3, 1.0, NULL);
  asm_params* p = params_alpha(0.3);
  hemi_state h;
  double *xyz, *f;
  int32_t* tri;
  size_t nv, nt, i, up0, low0, up, low;
  (void)state;
  memset(&h, 0, sizeof h);
  TU_OK(asm_mesh_field_add(m, "refine", 1, 0));
  tu_arrays(m, &xyz, &nv, &tri, &nt);
  f = (double*)calloc(nv, sizeof *f);
  assert_non_null(f);
  for (i = 0; i < nv; ++i) f[i] = xyz[3 * i + 2] > 0 ? 1.0 : 0.0;
  TU_OK(asm_mesh_field_set(m, "refine", f, nv));
  free(f);
  free(xyz);
  free(tri);

  /* Reference: the same sphere without the callback. */
  {
    asm_mesh* ref = NULL;
    TU_OK(asm_mesh_clone(&ref, m));
    TU_OK(asm_restructure(ref, p, NULL));
    hemisphere_counts(ref, &up0, &low0);
    asm_mesh_destroy(ref);
  }
  TU_OK(asm_mesh_add_length_scale(m, hemi_fn, &h));
  TU_OK(asm_restructure(m, p, NULL));
  assert_int_equal(h.calls, 1); /* once per asm_restructure */
  assert_int_equal(h.n, 642);
  assert_int_equal(h.not_infinite, 0);
  assert_true(h.worst_normal < 1e-3);    /* fitted normals of the unit sphere */
  assert_true(h.worst_curvature < 1e-2); /* kmin = kmax = 1 */
  hemisphere_counts(m, &up, &low);
  /* L halved: four times the density above, the same below. */
  if (!(up > 3 * up0 && (double)low < 1.25 * (double)low0 && (double)low > 0.75 * (double)low0))
    fail_msg("upper %zu (without the callback %zu), lower %zu (%zu)", up, up0, low, low0);
  asm_params_destroy(p);
  asm_mesh_destroy(m);
}

typedef struct bad_state {
  int rc;
  int32_t vertex;
  double value;
  int calls;
} bad_state;

static int bad_fn(double* out, const asm_mesh* mesh, const double* xyz, const double* nrm,
                  const double* curv, size_t n, void* user_data) {
  bad_state* b = (bad_state*)user_data;
  (void)mesh;
  (void)xyz;
  (void)nrm;
  (void)curv;
  b->calls++;
  if (b->rc != 0) return b->rc;
  if ((size_t)b->vertex < n) out[b->vertex] = b->value;
  return 0;
}

static int calls_fn(double* out, const asm_mesh* mesh, const double* xyz, const double* nrm,
                    const double* curv, size_t n, void* user_data) {
  (void)out;
  (void)mesh;
  (void)xyz;
  (void)nrm;
  (void)curv;
  (void)n;
  ++*(int*)user_data;
  return 0;
}

static void test_callback_errors(void** state) {
  const double values[3] = {NAN, 0.0, -0.5};
  asm_params* p = params_alpha(0.2);
  int i, ok_calls = 0;
  (void)state;
  for (i = 0; i < 4; ++i) {
    asm_mesh* m = tu_sphere(2, 1.0, NULL);
    bad_state b;
    asm_restructure_report r = new_report();
    snapshot s;
    double geo[162];
    memset(&b, 0, sizeof b);
    b.vertex = 7;
    if (i == 3)
      b.rc = 3;
    else
      b.value = values[i];
    TU_OK(asm_mesh_field_add(m, "c", 1, ASM_FIELD_CONSERVED));
    TU_OK(asm_mesh_add_length_scale(m, calls_fn, &ok_calls));
    TU_OK(asm_mesh_add_length_scale(m, bad_fn, &b));
    s = take(m);
    r.nodes_out = -77;
    if (i == 3) {
      TU_EXPECT_ERROR(asm_restructure(m, p, &r), ASM_E_CALLBACK, "length-scale callback 1",
                      "returned 3");
    } else {
      TU_EXPECT_ERROR(asm_restructure(m, p, &r), ASM_E_CALLBACK, "length-scale callback 1",
                      "vertex 7");
    }
    expect_same(&s, m);
    assert_int_equal(r.nodes_out, -77); /* the report is not written */
    assert_int_equal(b.calls, 1);
    /* The same through asm_mesh_geometry and asm_mesh_quality; out untouched. */
    geo[0] = 42.0;
    assert_int_equal(asm_mesh_geometry(geo, 162, m, p, ASM_GEOMETRY_LENGTH_SCALE), ASM_E_CALLBACK);
    assert_true(geo[0] == 42.0);
    {
      asm_quality q;
      memset(&q, 0, sizeof q);
      q.struct_size = sizeof q;
      q.vertices = -5;
      assert_int_equal(asm_mesh_quality(&q, m, p), ASM_E_CALLBACK);
      assert_int_equal(q.vertices, -5);
    }
    /* Without the bad callback the same mesh restructures. */
    TU_OK(asm_mesh_clear_length_scales(m));
    TU_OK(asm_restructure(m, p, NULL));
    drop(&s);
    asm_mesh_destroy(m);
  }
  assert_true(ok_calls >= 4);
  asm_params_destroy(p);
}

static void test_length_scale_registration(void** state) {
  asm_mesh *a = tu_sphere(2, 1.0, NULL), *b = tu_sphere(2, 1.0, NULL), *c = NULL, *out;
  const double shift[3] = {3.0, 0.0, 0.0};
  int ca = 0, cb = 0, k;
  double t = 0;
  asm_quality q;
  (void)state;
  memset(&q, 0, sizeof q);
  q.struct_size = sizeof q;
  TU_EXPECT_ERROR(asm_mesh_add_length_scale(NULL, calls_fn, &ca), ASM_E_INVALID_ARGUMENT, "mesh");
  TU_EXPECT_ERROR(asm_mesh_add_length_scale(a, NULL, &ca), ASM_E_INVALID_ARGUMENT, "fn");
  TU_EXPECT_ERROR(asm_mesh_clear_length_scales(NULL), ASM_E_INVALID_ARGUMENT, "mesh");
  for (k = 0; k < ASM_MAX_LENGTH_SCALES; ++k) TU_OK(asm_mesh_add_length_scale(a, calls_fn, &ca));
  TU_EXPECT_ERROR(asm_mesh_add_length_scale(a, calls_fn, &ca), ASM_E_LIMIT,
                  "ASM_MAX_LENGTH_SCALES");
  TU_OK(asm_mesh_quality(&q, a, NULL));
  assert_int_equal(ca, ASM_MAX_LENGTH_SCALES); /* each once */
  TU_OK(asm_mesh_clear_length_scales(a));
  ca = 0;
  TU_OK(asm_mesh_quality(&q, a, NULL));
  assert_int_equal(ca, 0);

  /* Clone copies the callbacks and the time. */
  TU_OK(asm_mesh_add_length_scale(a, calls_fn, &ca));
  TU_OK(asm_mesh_set_time(a, 1.5));
  TU_OK(asm_mesh_clone(&c, a));
  TU_OK(asm_mesh_time(&t, c));
  assert_true(t == 1.5);
  TU_OK(asm_mesh_quality(&q, c, NULL));
  assert_int_equal(ca, 1);

  /* Merge concatenates both meshes' callbacks (cap on the sum). */
  asm_mesh_destroy(b);
  TU_OK(asm_mesh_create_sphere(&b, 2, 1.0, shift));
  TU_OK(asm_mesh_add_length_scale(b, calls_fn, &cb));
  out = NULL;
  TU_OK(asm_mesh_merge(&out, a, b));
  TU_OK(asm_mesh_time(&t, out));
  assert_true(t == 1.5);
  ca = cb = 0;
  TU_OK(asm_mesh_quality(&q, out, NULL));
  assert_int_equal(ca, 1);
  assert_int_equal(cb, 1);
  asm_mesh_destroy(out);
  for (k = 1; k < ASM_MAX_LENGTH_SCALES; ++k) TU_OK(asm_mesh_add_length_scale(b, calls_fn, &cb));
  out = (asm_mesh*)TU_POISON;
  TU_EXPECT_ERROR(asm_mesh_merge(&out, a, b), ASM_E_LIMIT, "ASM_MAX_LENGTH_SCALES");
  assert_null(out);
  asm_mesh_destroy(a);
  asm_mesh_destroy(b);
  asm_mesh_destroy(c);
}

/* ------------------------------------------------- params, caps, reports */

static void test_bad_params(void** state) {
  asm_params* p = NULL;
  asm_mesh* m = tu_sphere(2, 1.0, NULL);
  asm_restructure_report r = new_report();
  double alpha = 0;
  snapshot s = take(m);
  (void)state;
  TU_OK(asm_params_create(&p));
  TU_EXPECT_ERROR(asm_params_set_double(p, ASM_PARAM_ALPHA, 0.0), ASM_E_INVALID_ARGUMENT, "alpha");
  TU_EXPECT_ERROR(asm_params_set_double(p, ASM_PARAM_ALPHA, -0.1), ASM_E_INVALID_ARGUMENT, "alpha");
  TU_EXPECT_ERROR(asm_params_set_double(p, ASM_PARAM_ALPHA, NAN), ASM_E_INVALID_ARGUMENT, "alpha");
  TU_OK(asm_params_get_double(&alpha, p, ASM_PARAM_ALPHA));
  assert_true(alpha == 0.2); /* unchanged: the default */
  TU_EXPECT_ERROR(asm_restructure(NULL, p, &r), ASM_E_INVALID_ARGUMENT, "mesh");
  /* A report without a valid struct_size is refused before anything changes. */
  r.struct_size = 0;
  TU_EXPECT_ERROR(asm_restructure(m, p, &r), ASM_E_INVALID_ARGUMENT, "struct_size");
  r.struct_size = (size_t)1 << 30;
  TU_EXPECT_ERROR(asm_restructure(m, p, &r), ASM_E_INVALID_ARGUMENT, "struct_size");
  expect_same(&s, m);
  /* With a valid params object: alpha 0.3 keeps a level-2 sphere near 162. */
  TU_OK(asm_params_set_double(p, ASM_PARAM_ALPHA, 0.3));
  TU_OK(asm_params_set_int(p, ASM_PARAM_MAX_THREADS, 1));
  r = new_report();
  TU_OK(asm_restructure(m, p, &r));
  check_report(&r, m, 162);
  assert_true(fabs((double)vertex_count(m) - 162) <= 0.05 * 162);
  drop(&s);
  asm_params_destroy(p);
  asm_mesh_destroy(m);
}

/* asm_restructure of m under the node cap max_vertices fails with
 * ASM_E_LIMIT and leaves m as it was; frees m and p. */
static void expect_node_cap_keeps_the_mesh(asm_mesh* m, asm_params* p, int64_t max_vertices) {
  snapshot s = take(m);
  TU_OK(asm_params_set_int(p, ASM_PARAM_MAX_VERTICES, max_vertices));
  TU_EXPECT_ERROR(asm_restructure(m, p, NULL), ASM_E_LIMIT, "max_vertices");
  expect_same(&s, m);
  drop(&s);
  asm_params_destroy(p);
  asm_mesh_destroy(m);
}

static void test_node_cap(void** state) {
  (void)state;
  expect_node_cap_keeps_the_mesh(tu_sphere(2, 1.0, NULL), params_alpha(0.01) /* ~1.4e5 nodes */,
                                 10000);
}

/* A later round that fails puts back the mesh the host gave: the 1:1:4
 * ellipsoid of level 4 at alpha 0.3 needs about 467 nodes by its input's
 * fits (the first round's check passes: 467 x 1.05 <= 495) and about 500 by
 * the first round's output (the second round's check fails). */
static void test_failed_round_keeps_the_mesh(void** state) {
  asm_mesh* m = NULL;
  (void)state;
  TU_OK(asm_mesh_create_ellipsoid(&m, 4, 1.0, 1.0, 4.0, NULL));
  expect_node_cap_keeps_the_mesh(m, params_alpha(0.3), 495);
}

static void test_not_converged(void** state) {
  asm_mesh *m = tu_sphere(2, 1.0, NULL), *copy = NULL;
  asm_params* p = params_alpha(0.2);
  asm_restructure_report r = new_report();
  double* xyz;
  int32_t* tri;
  size_t nv, nt;
  (void)state;
  TU_OK(asm_params_set_int(p, ASM_PARAM_MAX_PASSES, 1));
  TU_EXPECT_ERROR(asm_restructure(m, p, &r), ASM_E_NOT_CONVERGED, "did not converge");
  check_report(&r, m, 162);
  assert_int_equal(r.converged, 0);
  /* The cap holds exactly, in each of the 3 rounds (a round that reaches it
   * is followed by another from its output: docs/remesher.md, "Rounds"). */
  assert_int_equal(r.passes, 3);
  assert_true(r.nodes_out > 162); /* restructured, only not equilibrated */
  /* The mesh is valid: its arrays pass asm_mesh_create's checks. */
  tu_arrays(m, &xyz, &nv, &tri, &nt);
  TU_OK(asm_mesh_create(&copy, xyz, nv, tri, nt));
  free(xyz);
  free(tri);
  asm_mesh_destroy(copy);
  asm_params_destroy(p);
  asm_mesh_destroy(m);
}

static int all_bytes(const unsigned char* p, size_t n, unsigned char v) {
  size_t i;
  for (i = 0; i < n; ++i)
    if (p[i] != v) return 0;
  return 1;
}

static void test_report_prefix(void** state) {
  asm_mesh* m = tu_sphere(2, 1.0, NULL);
  asm_params* p = params_alpha(0.3);
  asm_restructure_report r;
  asm_quality q;
  const size_t rsize = offsetof(asm_restructure_report, passes);
  const size_t qsize = offsetof(asm_quality, edge_ratio_mean);
  (void)state;
  memset(&r, 0xab, sizeof r);
  r.struct_size = rsize;
  TU_OK(asm_restructure(m, p, &r));
  assert_int_equal(r.struct_size, rsize);
  assert_int_equal(r.nodes_in, 162);
  assert_int_equal(r.nodes_out, (int64_t)vertex_count(m));
  assert_true(all_bytes((const unsigned char*)&r + rsize, sizeof r - rsize, 0xab));

  memset(&q, 0xab, sizeof q);
  q.struct_size = qsize;
  TU_OK(asm_mesh_quality(&q, m, p));
  assert_int_equal(q.struct_size, qsize);
  assert_int_equal(q.vertices, (int64_t)vertex_count(m));
  assert_true(all_bytes((const unsigned char*)&q + qsize, sizeof q - qsize, 0xab));
  q.struct_size = 3;
  TU_EXPECT_ERROR(asm_mesh_quality(&q, m, p), ASM_E_INVALID_ARGUMENT, "struct_size");
  asm_params_destroy(p);
  asm_mesh_destroy(m);
}

/* -------------------------------------------------------------- geometry */

static void test_geometry_components(void** state) {
  static const int32_t want[8] = {0, 3, 2, 1, 1, 1, 1, 1};
  int32_t q, c = -1;
  (void)state;
  for (q = 1; q <= 7; ++q) {
    TU_OK(asm_geometry_components(&c, q));
    assert_int_equal(c, want[q]);
  }
  c = -1;
  TU_EXPECT_ERROR(asm_geometry_components(&c, 0), ASM_E_INVALID_ARGUMENT, "quantity");
  TU_EXPECT_ERROR(asm_geometry_components(&c, 8), ASM_E_INVALID_ARGUMENT, "quantity");
  assert_int_equal(c, -1);
  TU_EXPECT_ERROR(asm_geometry_components(NULL, 1), ASM_E_INVALID_ARGUMENT, "out");
}

static int const_fn(double* out, const asm_mesh* mesh, const double* xyz, const double* nrm,
                    const double* curv, size_t n, void* user_data) {
  size_t i;
  (void)mesh;
  (void)xyz;
  (void)nrm;
  (void)curv;
  for (i = 0; i < n; ++i) out[i] = *(const double*)user_data;
  return 0;
}

static void test_geometry_sphere_radius_2(void** state) {
  const double c[3] = {0.5, -1.0, 2.0}, R = 2.0, alpha = 0.2;
  asm_mesh* m = tu_sphere(3, R, c);
  double *xyz, *g, *k, *L, vol, L0, worst;
  int32_t* tri;
  size_t nv, nt, i;
  int d;
  (void)state;
  tu_arrays(m, &xyz, &nv, &tri, &nt);
  g = (double*)malloc(3 * nv * sizeof *g);
  k = (double*)malloc(2 * nv * sizeof *k);
  L = (double*)malloc(nv * sizeof *L);
  assert_true(g && k && L);

  TU_OK(asm_mesh_geometry(g, 3 * nv, m, NULL, ASM_GEOMETRY_NORMALS));
  worst = 0;
  for (i = 0; i < nv; ++i)
    for (d = 0; d < 3; ++d) worst = fmax(worst, fabs(g[3 * i + d] - (xyz[3 * i + d] - c[d]) / R));
  assert_true(worst < 1e-3);

  TU_OK(asm_mesh_geometry(k, 2 * nv, m, NULL, ASM_GEOMETRY_CURVATURES));
  worst = 0;
  for (i = 0; i < 2 * nv; ++i) worst = fmax(worst, fabs(k[i] - 1.0 / R));
  if (worst > 5e-3) fail_msg("curvature off 1/R = 0.5 by %g", worst);
  TU_OK(asm_mesh_geometry(g, nv, m, NULL, ASM_GEOMETRY_MEAN_CURVATURE));
  for (i = 0; i < nv; ++i) assert_true(fabs(g[i] - 0.5 * (k[2 * i] + k[2 * i + 1])) < 1e-15);

  /* L = min(L0, L1) (eq. 5): L0 the polyhedron's volume-equivalent radius
   * (just below R), L1 = 1 / sqrt((kmin^2 + kmax^2) / 2) (eq. 6) from the
   * remesher's fits, which are exact on a sphere (the quadric fits), so
   * L1 = R and L = L0 at every node. (The curvatures above are the solver's
   * one-ring fits, 0.7 % off at level 3.) */
  TU_OK(asm_mesh_volume(&vol, m, 0));
  L0 = cbrt(3.0 * vol / (4.0 * PI));
  assert_true(L0 < R && L0 > 0.99 * R);
  TU_OK(asm_mesh_geometry(L, nv, m, NULL, ASM_GEOMETRY_LENGTH_SCALE));
  for (i = 0; i < nv; ++i)
    if (fabs(L[i] / L0 - 1) > 1e-12) fail_msg("L at %zu is %.17g, L0 = %.17g", i, L[i], L0);
  /* rho0 = c0 / (alpha L)^2 with the default alpha 0.2. */
  TU_OK(asm_mesh_geometry(g, nv, m, NULL, ASM_GEOMETRY_DENSITY));
  for (i = 0; i < nv; ++i)
    assert_true(fabs(g[i] / (C0 / (alpha * alpha * L[i] * L[i])) - 1) < 1e-12);
  /* l0' (A.5) of a uniform density: the side of the equilateral triangle of
   * area A0 = 1 / (2 rho), i.e. alpha L (eq. 14 with c0 = 2 / sqrt(3)). */
  TU_OK(asm_mesh_geometry(g, nv, m, NULL, ASM_GEOMETRY_EDGE_LENGTH));
  for (i = 0; i < nv; ++i)
    if (fabs(g[i] / (alpha * L[i]) - 1) > 2e-3)
      fail_msg("l0' at %zu is %g, alpha L = %g", i, g[i], alpha * L[i]);
  /* One surface: no gap. */
  TU_OK(asm_mesh_geometry(g, nv, m, NULL, ASM_GEOMETRY_GAP));
  for (i = 0; i < nv; ++i) assert_true(isinf(g[i]) && g[i] > 0);

  /* MAX_LENGTH and a callback bound L. */
  {
    asm_params* p = params_alpha(alpha);
    const double bound = 0.7;
    TU_OK(asm_params_set_double(p, ASM_PARAM_MAX_LENGTH, 1.0));
    TU_OK(asm_mesh_geometry(L, nv, m, p, ASM_GEOMETRY_LENGTH_SCALE));
    for (i = 0; i < nv; ++i) assert_true(L[i] == 1.0);
    TU_OK(asm_mesh_add_length_scale(m, const_fn, (void*)&bound));
    TU_OK(asm_mesh_geometry(L, nv, m, p, ASM_GEOMETRY_LENGTH_SCALE));
    for (i = 0; i < nv; ++i) assert_true(L[i] == 0.7);
    asm_params_destroy(p);
  }

  /* Bad arguments; out untouched. */
  g[0] = 42;
  TU_EXPECT_ERROR(asm_mesh_geometry(g, 3 * nv - 1, m, NULL, ASM_GEOMETRY_NORMALS),
                  ASM_E_INVALID_ARGUMENT, "capacity");
  TU_EXPECT_ERROR(asm_mesh_geometry(g, 3 * nv, m, NULL, 99), ASM_E_INVALID_ARGUMENT, "quantity");
  TU_EXPECT_ERROR(asm_mesh_geometry(NULL, 3 * nv, m, NULL, 1), ASM_E_INVALID_ARGUMENT, "out");
  TU_EXPECT_ERROR(asm_mesh_geometry(g, 3 * nv, NULL, NULL, 1), ASM_E_INVALID_ARGUMENT, "mesh");
  assert_true(g[0] == 42);
  free(g);
  free(k);
  free(L);
  free(xyz);
  free(tri);
  asm_mesh_destroy(m);
}

/* Two unit spheres with centres 2.5 apart: the gap is 0.5 where they face. */
static void test_geometry_gap(void** state) {
  const double ca[3] = {0, 0, 0}, cb[3] = {2.5, 0, 0};
  asm_mesh *a = tu_sphere(3, 1.0, ca), *b = tu_sphere(3, 1.0, cb), *m = NULL;
  double *h, *xyz, hmin = INFINITY;
  int32_t* tri;
  size_t nv, nt, i;
  (void)state;
  TU_OK(asm_mesh_merge(&m, a, b));
  tu_arrays(m, &xyz, &nv, &tri, &nt);
  h = (double*)malloc(nv * sizeof *h);
  assert_non_null(h);
  TU_OK(asm_mesh_geometry(h, nv, m, NULL, ASM_GEOMETRY_GAP));
  for (i = 0; i < nv; ++i) {
    const double* x = xyz + 3 * i;
    /* The distance from x to the other sphere, |x - c_other| - 1. */
    const double* co = x[0] < 1.25 ? cb : ca;
    const double dx = x[0] - co[0], dy = x[1] - co[1], dz = x[2] - co[2];
    const double exact = sqrt(dx * dx + dy * dy + dz * dz) - 1.0;
    assert_true(isfinite(h[i]));
    if (exact < 1.0 && fabs(h[i] - exact) > 0.01)
      fail_msg("gap at %zu: %g, distance to the other sphere %g", i, h[i], exact);
    hmin = fmin(hmin, h[i]);
  }
  assert_true(hmin > 0.49 && hmin < 0.52);
  free(h);
  free(xyz);
  free(tri);
  asm_mesh_destroy(a);
  asm_mesh_destroy(b);
  asm_mesh_destroy(m);
}

/* --------------------------------------------------------------- quality */

static void check_quality(const asm_mesh* m, const asm_params* p) {
  asm_quality q;
  double *xyz, *rho, *l0p, *area, sum_rho = 0, energy = 0, mean = 0, var = 0, rmin = INFINITY,
                                  rmax = 0;
  int32_t* tri;
  size_t nv, nt, f, i, edges = 0;
  int64_t vsum = 0;
  int k;
  memset(&q, 0, sizeof q);
  q.struct_size = sizeof q;
  TU_OK(asm_mesh_quality(&q, m, p));
  tu_arrays(m, &xyz, &nv, &tri, &nt);
  rho = (double*)malloc(nv * sizeof *rho);
  l0p = (double*)malloc(nv * sizeof *l0p);
  area = (double*)calloc(nv, sizeof *area);
  assert_true(rho && l0p && area);
  TU_OK(asm_mesh_geometry(rho, nv, m, p, ASM_GEOMETRY_DENSITY));
  TU_OK(asm_mesh_geometry(l0p, nv, m, p, ASM_GEOMETRY_EDGE_LENGTH));
  assert_int_equal(q.vertices, (int64_t)nv);
  assert_int_equal(q.triangles, (int64_t)nt);
  for (k = 0; k < ASM_VALENCE_BINS; ++k) vsum += q.valence[k];
  assert_int_equal(vsum, (int64_t)nv);
  /* Each edge once: (a, b) of a triangle with a < b (closed manifold). */
  for (f = 0; f < nt; ++f) {
    const int32_t* t = tri + 3 * f;
    const double *A = xyz + 3 * t[0], *B = xyz + 3 * t[1], *C = xyz + 3 * t[2];
    const double u[3] = {B[0] - A[0], B[1] - A[1], B[2] - A[2]};
    const double w[3] = {C[0] - A[0], C[1] - A[1], C[2] - A[2]};
    const double cr[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2],
                          u[0] * w[1] - u[1] * w[0]};
    const double a3 = 0.5 * sqrt(cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]) / 3.0;
    for (k = 0; k < 3; ++k) {
      const int32_t va = t[k], vb = t[(k + 1) % 3];
      area[va] += a3;
      if (va < vb) {
        const double *X = xyz + 3 * va, *Y = xyz + 3 * vb;
        const double l = sqrt((X[0] - Y[0]) * (X[0] - Y[0]) + (X[1] - Y[1]) * (X[1] - Y[1]) +
                              (X[2] - Y[2]) * (X[2] - Y[2]));
        const double l0 = 0.5 * (l0p[va] + l0p[vb]);
        energy += 0.5 * (l - l0) * (l - l0);
        mean += l / l0;
        var += (l / l0) * (l / l0);
        rmin = fmin(rmin, l / l0);
        rmax = fmax(rmax, l / l0);
        ++edges;
      }
    }
  }
  for (i = 0; i < nv; ++i) sum_rho += rho[i] * area[i];
  mean /= (double)edges;
  var = var / (double)edges - mean * mean;
  assert_int_equal(edges, 3 * nt / 2);
  assert_true(fabs(q.target_nodes / sum_rho - 1) < 1e-12);
  assert_true(fabs(q.energy / energy - 1) < 1e-9);
  assert_true(fabs(q.edge_ratio_mean / mean - 1) < 1e-12);
  assert_true(fabs(q.edge_ratio_std - sqrt(fmax(var, 0))) < 1e-10);
  /* Lengths here are summed in another order than in the library. */
  assert_true(fabs(q.edge_ratio_min / rmin - 1) < 1e-12);
  assert_true(fabs(q.edge_ratio_max / rmax - 1) < 1e-12);
  assert_true(q.min_angle_deg > 0 && q.min_angle_deg <= 60);
  assert_true(q.max_angle_deg >= 60 && q.max_angle_deg < 180);
  free(rho);
  free(l0p);
  free(area);
  free(xyz);
  free(tri);
}

static void test_quality(void** state) {
  asm_mesh* m = tu_sphere(2, 1.0, NULL);
  asm_params* p = params_alpha(0.3);
  asm_quality q;
  int k;
  (void)state;
  memset(&q, 0, sizeof q);
  q.struct_size = sizeof q;
  /* The icosphere: 12 nodes of valence 5, the other 150 of valence 6. */
  TU_OK(asm_mesh_quality(&q, m, NULL));
  for (k = 0; k < ASM_VALENCE_BINS; ++k)
    assert_int_equal(q.valence[k], k == 5 ? 12 : k == 6 ? 150 : 0);
  check_quality(m, NULL);
  check_quality(m, p);
  /* After restructuring at alpha 0.3: edges near their targets. */
  TU_OK(asm_restructure(m, p, NULL));
  check_quality(m, p);
  TU_OK(asm_mesh_quality(&q, m, p));
  assert_true(fabs(q.edge_ratio_mean - 1) < 0.1);
  assert_true(q.edge_ratio_std < 0.15);
  assert_true(q.min_angle_deg > 20);
  assert_true(fabs(q.target_nodes - (double)q.vertices) < 0.05 * q.target_nodes);
  TU_EXPECT_ERROR(asm_mesh_quality(NULL, m, p), ASM_E_INVALID_ARGUMENT, "out");
  TU_EXPECT_ERROR(asm_mesh_quality(&q, NULL, p), ASM_E_INVALID_ARGUMENT, "mesh");
  asm_params_destroy(p);
  asm_mesh_destroy(m);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_sphere_alpha03),
      cmocka_unit_test(test_sphere_alpha02),
      cmocka_unit_test(test_refinement_report),
      cmocka_unit_test(test_again_changes_little),
      cmocka_unit_test(test_again_changes_little_on_ellipsoids),
      cmocka_unit_test(test_history_independence),
      cmocka_unit_test(test_callback_refines_a_hemisphere),
      cmocka_unit_test(test_callback_errors),
      cmocka_unit_test(test_length_scale_registration),
      cmocka_unit_test(test_bad_params),
      cmocka_unit_test(test_node_cap),
      cmocka_unit_test(test_failed_round_keeps_the_mesh),
      cmocka_unit_test(test_not_converged),
      cmocka_unit_test(test_report_prefix),
      cmocka_unit_test(test_geometry_components),
      cmocka_unit_test(test_geometry_sphere_radius_2),
      cmocka_unit_test(test_geometry_gap),
      cmocka_unit_test(test_quality),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
