/*
 * c.rigid_limit: the drop solver at lambda != 1 on strongly non-spherical
 * surfaces, against an exact result that does not come from small-deformation
 * theory. As lambda -> infinity (and Ca -> infinity, so that tension does not
 * matter) a drop moves as a rigid body, and a rigid ellipsoid in shear
 * u = G y e_x rotates as Jeffery (1922) found:
 *
 *  - axes along x, y, z (semi-axes a, b, c):   omega_z = -G b^2 / (a^2 + b^2);
 *  - a spheroid of aspect ratio r whose axis lies in the flow plane at angle
 *    phi to the flow: omega_z = dphi/dt = -G (r^2 sin^2 phi + cos^2 phi) / (r^2 + 1).
 *
 * The surface velocity from asm_mesh_velocities (eq. 17, double layer, the
 * deflated iteration) is fitted by a rigid motion U + omega x X in least
 * squares; omega_z must approach Jeffery's value as O(1/N) (the trapezoid
 * rule's order, docs/bem.md), the other components and U must vanish, and
 * the part of the velocity that is not rigid must fall as 1/lambda.
 */
#include <math.h>

#include "test_util.h"

typedef struct {
  double omega[3], u[3];
  double nonrigid; /* rms of (u - rigid fit) / rms of u */
} rigid_fit;

/* Least squares U + omega x X over the nodes (6 normal equations). */
static rigid_fit fit_rigid(const double *x, const double *u, size_t n) {
  double a[6][7] = {{0}};
  double w[6];
  double res = 0, norm = 0;
  rigid_fit out;
  size_t i;
  int r, s, k;
  for (i = 0; i < n; ++i) {
    const double *p = x + 3 * i;
    /* velocity component k as a linear function of (U, omega). */
    const double j[3][6] = {{1, 0, 0, 0, p[2], -p[1]},
                            {0, 1, 0, -p[2], 0, p[0]},
                            {0, 0, 1, p[1], -p[0], 0}};
    for (k = 0; k < 3; ++k)
      for (r = 0; r < 6; ++r) {
        for (s = 0; s < 6; ++s) a[r][s] += j[k][r] * j[k][s];
        a[r][6] += j[k][r] * u[3 * i + (size_t)k];
      }
  }
  for (r = 0; r < 6; ++r) { /* Gauss-Jordan with partial pivoting */
    int piv = r;
    for (s = r + 1; s < 6; ++s)
      if (fabs(a[s][r]) > fabs(a[piv][r])) piv = s;
    for (k = 0; k < 7; ++k) {
      const double t = a[r][k];
      a[r][k] = a[piv][k];
      a[piv][k] = t;
    }
    for (s = 0; s < 6; ++s) {
      double f;
      if (s == r) continue;
      f = a[s][r] / a[r][r];
      for (k = 0; k < 7; ++k) a[s][k] -= f * a[r][k];
    }
  }
  for (r = 0; r < 6; ++r) w[r] = a[r][6] / a[r][r];
  for (i = 0; i < n; ++i) {
    const double *p = x + 3 * i;
    const double rigid[3] = {w[0] + w[4] * p[2] - w[5] * p[1], w[1] - w[3] * p[2] + w[5] * p[0],
                             w[2] + w[3] * p[1] - w[4] * p[0]};
    for (k = 0; k < 3; ++k) {
      const double d = u[3 * i + (size_t)k] - rigid[k];
      res += d * d;
      norm += u[3 * i + (size_t)k] * u[3 * i + (size_t)k];
    }
  }
  for (k = 0; k < 3; ++k) {
    out.u[k] = w[k];
    out.omega[k] = w[3 + k];
  }
  out.nonrigid = sqrt(res / norm);
  return out;
}

/* An ellipsoid with semi-axes a, b, c, rotated by phi about z, at the given
 * icosahedral level. */
static asm_mesh *ellipsoid(int level, double a, double b, double c, double phi) {
  asm_mesh *e = NULL, *m = NULL;
  double *x;
  int32_t *t;
  size_t nv, nt, i;
  TU_OK(asm_mesh_create_ellipsoid(&e, level, a, b, c, NULL));
  tu_arrays(e, &x, &nv, &t, &nt);
  for (i = 0; i < nv; ++i) {
    const double px = x[3 * i], py = x[3 * i + 1];
    x[3 * i] = cos(phi) * px - sin(phi) * py;
    x[3 * i + 1] = sin(phi) * px + cos(phi) * py;
  }
  TU_OK(asm_mesh_create(&m, x, nv, t, nt));
  asm_mesh_destroy(e);
  free(x);
  free(t);
  return m;
}

/* The rigid fit of the drop velocity, divided by Ca (so for G = 1). */
static rigid_fit drop_motion(const asm_mesh *m, double ca, double lambda) {
  asm_params *p = NULL;
  asm_velocity *v = NULL;
  double g[9], *x, *u;
  size_t n = 0, i;
  rigid_fit f;
  TU_OK(asm_params_create(&p));
  TU_OK(asm_params_set_int(p, ASM_PARAM_BEM_MAX_ITERATIONS, 1000));
  TU_OK(asm_flow_gradient(g, ASM_FLOW_SHEAR));
  TU_OK(asm_velocity_create_drops(&v, g, ca, lambda));
  TU_OK(asm_mesh_vertex_count(&n, m));
  x = malloc(3 * n * sizeof *x);
  u = malloc(3 * n * sizeof *u);
  assert_non_null(x);
  assert_non_null(u);
  TU_OK(asm_mesh_get_vertices(x, n, m));
  TU_OK(asm_mesh_velocities(u, n, m, p, v));
  for (i = 0; i < 3 * n; ++i) u[i] /= ca;
  f = fit_rigid(x, u, n);
  free(x);
  free(u);
  asm_velocity_destroy(v);
  asm_params_destroy(p);
  return f;
}

static void expect_symmetric_motion(const rigid_fit *f) {
  int k;
  for (k = 0; k < 3; ++k) assert_true(fabs(f->u[k]) < 1e-12);
  assert_true(fabs(f->omega[0]) < 1e-12);
  assert_true(fabs(f->omega[1]) < 1e-12);
}

/* Relative error of omega_z against Jeffery at levels 3 and 4 (642, 2562
 * nodes); returns them through e3, e4. */
static void jeffery_errors(double a, double b, double c, double phi, double exact, double lambda,
                           double *e3, double *e4) {
  int level;
  for (level = 3; level <= 4; ++level) {
    asm_mesh *m = ellipsoid(level, a, b, c, phi);
    const rigid_fit f = drop_motion(m, 1e6, lambda);
    const double err = fabs(f.omega[2] - exact) / fabs(exact);
    expect_symmetric_motion(&f);
    if (getenv("ASMESH_TEST_VERBOSE"))
      printf("  %g:%g:%g phi %g lambda %g level %d: omega_z %.6f (Jeffery %.6f, error %.2e), "
             "not rigid %.2e\n",
             a, b, c, phi, lambda, level, f.omega[2], exact, err, f.nonrigid);
    *(level == 3 ? e3 : e4) = err;
    asm_mesh_destroy(m);
  }
}

/* Triaxial 2 : 1 : 0.7, axes along the flow, gradient and vorticity. */
static void test_triaxial_ellipsoid_rotates_as_jeffery(void **state) {
  double e3, e4;
  (void)state;
  jeffery_errors(2, 1, 0.7, 0, -1.0 / 5, 1e4, &e3, &e4);
  /* Measured 1.1e-2 and 2.9e-3: O(1/N) (4x the nodes, 3.8x smaller). */
  assert_true(e3 < 0.015);
  assert_true(e4 < 0.004);
  assert_true(e4 < e3 / 2.5);
}

/* Spheroid of aspect ratio 3 tilted 30 degrees from the flow direction: no
 * mirror symmetry about the flow plane's axes is left to help. */
static void test_tilted_spheroid_rotates_as_jeffery(void **state) {
  const double r = 3, phi = 3.14159265358979323846 / 6;
  const double exact = -(r * r * sin(phi) * sin(phi) + cos(phi) * cos(phi)) / (r * r + 1);
  double e3, e4;
  (void)state;
  jeffery_errors(r, 1, 1, phi, exact, 1e4, &e3, &e4);
  /* Measured 3.4e-3 and 8.9e-4. */
  assert_true(e3 < 0.006);
  assert_true(e4 < 0.0015);
  assert_true(e4 < e3 / 2.5);
}

/* The sphere: omega_z = -1/2 (half the vorticity) to round-off, and the
 * non-rigid part of the motion of a 3:1:1 spheroid falls as 1/lambda. */
static void test_sphere_and_the_approach_to_rigidity(void **state) {
  asm_mesh *m = ellipsoid(3, 1, 1, 1, 0);
  rigid_fit f = drop_motion(m, 1e6, 1e4), g;
  (void)state;
  assert_true(fabs(f.omega[2] + 0.5) < 1e-9);
  asm_mesh_destroy(m);
  m = ellipsoid(3, 3, 1, 1, 0);
  f = drop_motion(m, 1e6, 1e2);
  g = drop_motion(m, 1e6, 1e3);
  if (getenv("ASMESH_TEST_VERBOSE"))
    printf("  not rigid: %.3e at lambda 100, %.3e at 1000\n", f.nonrigid, g.nonrigid);
  assert_true(f.nonrigid > 7 * g.nonrigid && f.nonrigid < 13 * g.nonrigid);
  asm_mesh_destroy(m);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_triaxial_ellipsoid_rotates_as_jeffery),
      cmocka_unit_test(test_tilted_spheroid_rotates_as_jeffery),
      cmocka_unit_test(test_sphere_and_the_approach_to_rigidity),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
