/*
 * shapes.h: star-shaped test surfaces for asm_mesh_create_star().
 *
 * Header-only, plain C99 (compiles as C++ too), shared by the examples and the
 * asmesh command-line tool so that "the particle" is defined in one place.
 * Each function has the asm_radius_fn signature: for n unit directions dirs
 * (interleaved xyz) it writes n radii into out_r and returns 0.
 */
#ifndef ASMESH_EXAMPLES_SHAPES_H
#define ASMESH_EXAMPLES_SHAPES_H

#include <math.h>
#include <stddef.h>

/*
 * The irregular particle with high-curvature asperities: the project's
 * stand-in for the particle of Fig. 1 of Cristini, Blawzdziewicz & Loewenberg
 * (2001). The paper shows the shape but gives no formula; this one is our
 * choice:
 *
 *     r(d) = s * (1 + sum_k a_k exp(-(1 - d . d_k) / w_k)),
 *
 * six Gaussian-like asperities along fixed, deliberately unsymmetric
 * directions d_k (normalised here), amplitudes a_k in 0.25..0.5 and widths
 * w_k in 0.03..0.15: bump k falls to 1/e of its height at about sqrt(2 w_k)
 * from its axis (14 to 31 degrees), and the sharpest tip has a radius of
 * curvature of about 0.12 (against 1 for the body).
 * user_data: NULL, or a pointer to a double scale s (default 1).
 */
static inline int shape_particle_radius(double *out_r, const double *dirs,
                                        size_t n, void *user_data) {
  /* direction x, y, z (not normalised), amplitude a_k, width w_k */
  static const double asperities[6][5] = {
      {0.95, -0.10, 0.30, 0.50, 0.030},  /* the sharpest, tallest spike */
      {-0.35, 0.15, 0.92, 0.40, 0.045},
      {-0.45, -0.85, 0.10, 0.45, 0.035},
      {0.20, 0.90, -0.35, 0.35, 0.060},
      {-0.80, 0.35, -0.45, 0.30, 0.100},
      {0.30, -0.45, -0.85, 0.25, 0.150}, /* the broadest, a low mound */
  };
  const double scale = user_data ? *(const double *)user_data : 1.0;
  double unit[6][3];
  size_t i;
  int k;
  for (k = 0; k < 6; ++k) {
    const double *a = asperities[k];
    const double len = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    unit[k][0] = a[0] / len;
    unit[k][1] = a[1] / len;
    unit[k][2] = a[2] / len;
  }
  for (i = 0; i < n; ++i) {
    const double *d = dirs + 3 * i;
    double r = 1.0;
    for (k = 0; k < 6; ++k) {
      const double c = d[0] * unit[k][0] + d[1] * unit[k][1] + d[2] * unit[k][2];
      r += asperities[k][3] * exp(-(1.0 - c) / asperities[k][4]);
    }
    out_r[i] = scale * r;
  }
  return 0;
}

/*
 * The bumpy sphere of the remeshing benchmark (design/PERFORMANCE.md):
 *
 *     r = radius * (1 + amplitude * sin(m theta) * cos(n phi)),
 *
 * theta the polar angle from +z, phi the azimuth from +x. The radius stays
 * positive for |amplitude| < 1.
 */
typedef struct shape_bumpy_params {
  double radius;    /* 1    */
  double amplitude; /* 0.3  */
  int m;            /* 5    */
  int n;            /* 4    */
} shape_bumpy_params;

/* user_data: a pointer to a shape_bumpy_params, or NULL for the defaults. */
static inline int shape_bumpy_radius(double *out_r, const double *dirs,
                                     size_t n, void *user_data) {
  shape_bumpy_params p = {1.0, 0.3, 5, 4};
  size_t i;
  if (user_data) p = *(const shape_bumpy_params *)user_data;
  for (i = 0; i < n; ++i) {
    const double *d = dirs + 3 * i;
    const double z = d[2] > 1.0 ? 1.0 : (d[2] < -1.0 ? -1.0 : d[2]);
    const double theta = acos(z);
    const double phi = atan2(d[1], d[0]);
    out_r[i] = p.radius * (1.0 + p.amplitude * sin(p.m * theta) * cos(p.n * phi));
  }
  return 0;
}

#endif /* ASMESH_EXAMPLES_SHAPES_H */
