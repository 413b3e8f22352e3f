// Independent check of a drop shape's normal velocity (lambda = 1) in shear:
//
//   asmesh_bem_reference MESH CA [DEGREE [LEVEL...]]     (defaults 16, 5 6)
//
// Fits a smooth surface to MESH's nodes (smooth_drop.hpp: spherical
// harmonics of degree DEGREE in the inertia-scaled frame), meshes it with
// icosahedral direction sets of the given levels, and evaluates
//   u(x) = Ca y e_x - 1/(8 pi) sum_j w_j (kappa_j - kappa(x)) G'(x_j - x) . n_j
// (eq. 17 at lambda = 1; trapezoid rule with node weights one third of the
// flat triangle areas, exact normals and curvatures of the smooth surface,
// own code: it shares nothing with the library's solver or fits). Prints
// for each level: the rigid-body part of u.n (least squares, removed: a
// drop off the origin translates with the flow), the rms of the rest, and
// its mean in 12 slabs along the major axis (tips at the ends). Then the
// library on the same smooth surface: the surface meshed by asm_restructure
// at alpha 0.2 and 0.1 from a level-4 sphere map, the nodes put back onto the
// smooth surface, u from asm_mesh_velocities, and the difference of n.u
// (exact normals) against the reference quadrature at those nodes.
// docs/validation.md section 5 has what it measured.
#include <asmesh/asmesh.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "smooth_drop.hpp"

using asmesh_diag::SmoothDrop;
using asmesh_diag::Vec3;

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Surface {
  std::vector<Vec3> x, n;
  std::vector<double> kappa, w;
  std::vector<int32_t> tri;  // the icosahedral sphere's triangles
};

// A whole argument as a number (strtod, nothing left over).
bool parse_number(const char* text, double& out) {
  char* end = nullptr;
  out = std::strtod(text, &end);
  return end != text && *end == '\0';
}

bool check(asm_status s, const char* what) {
  if (s == ASM_OK) return true;
  std::fprintf(stderr, "%s: %s (%s)\n", what, asm_status_string(s), asm_last_error());
  return false;
}

bool mesh_arrays(const asm_mesh* m, std::vector<double>& xyz, std::vector<int>& tri) {
  std::size_t nv = 0, nt = 0;
  if (!check(asm_mesh_vertex_count(&nv, m), "vertex count") ||
      !check(asm_mesh_triangle_count(&nt, m), "triangle count"))
    return false;
  xyz.resize(3 * nv);
  std::vector<int32_t> t(3 * nt);
  if (!check(asm_mesh_get_vertices(xyz.data(), nv, m), "vertices") ||
      !check(asm_mesh_get_triangles(t.data(), nt, m), "triangles"))
    return false;
  tri.assign(t.begin(), t.end());
  return true;
}

// The smooth surface sampled at a level-`level` icosahedral direction set.
bool sample(const SmoothDrop& drop, int level, Surface& s) {
  asm_mesh* sphere = nullptr;
  if (!check(asm_mesh_create_sphere(&sphere, level, 1.0, nullptr), "sphere")) return false;
  std::vector<double> xyz;
  std::vector<int> tri;
  const bool ok = mesh_arrays(sphere, xyz, tri);
  asm_mesh_destroy(sphere);
  if (!ok) return false;
  s.tri.assign(tri.begin(), tri.end());
  const std::size_t n = xyz.size() / 3;
  s.x.resize(n);
  s.n.resize(n);
  s.kappa.resize(n);
  s.w.assign(n, 0.0);
#pragma omp parallel for schedule(dynamic, 64)
  for (std::size_t i = 0; i < n; ++i) {
    s.x[i] = drop.point(Vec3(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]).normalized());
    drop.geometry(s.x[i], s.n[i], s.kappa[i]);
  }
  for (std::size_t t = 0; t + 2 < tri.size(); t += 3) {
    const auto i = static_cast<std::size_t>(tri[t]), j = static_cast<std::size_t>(tri[t + 1]),
               k = static_cast<std::size_t>(tri[t + 2]);
    const double a = 0.5 * (s.x[j] - s.x[i]).cross(s.x[k] - s.x[i]).norm();
    s.w[i] += a / 3;
    s.w[j] += a / 3;
    s.w[k] += a / 3;
  }
  return true;
}

// u at target points (on the surface, with their curvature sums) from the
// sources of `s`; a source within 1e-12 of the target is skipped (its
// subtracted integrand is bounded, so this is the trapezoid rule's j = i).
std::vector<Vec3> velocity(const Surface& s, const std::vector<Vec3>& x,
                           const std::vector<double>& kappa, double ca) {
  std::vector<Vec3> u(x.size());
#pragma omp parallel for schedule(dynamic, 16)
  for (std::size_t i = 0; i < x.size(); ++i) {
    Vec3 acc = Vec3::Zero();
    for (std::size_t j = 0; j < s.x.size(); ++j) {
      const Vec3 r = s.x[j] - x[i];
      const double rn = r.norm();
      if (rn < 1e-12) continue;
      acc +=
          s.w[j] * (s.kappa[j] - kappa[i]) * (s.n[j] / rn + r * (r.dot(s.n[j]) / (rn * rn * rn)));
    }
    u[i] = Vec3(ca * x[i].y(), 0, 0) - acc / (8 * kPi);
  }
  return u;
}

// Mean of v (weights w) in 12 slabs along the major axis.
void print_slabs(const SmoothDrop& drop, const std::vector<Vec3>& x, const std::vector<double>& v,
                 const std::vector<double>& w) {
  double extent = 0;
  for (const Vec3& p : x)
    extent = std::max(extent, std::fabs((p - drop.centroid()).dot(drop.major_axis())));
  constexpr int kSlabs = 12;
  double sum[kSlabs] = {}, wsum[kSlabs] = {};
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double f = (x[i] - drop.centroid()).dot(drop.major_axis()) / extent;
    const int b = std::min(kSlabs - 1, std::max(0, static_cast<int>((f + 1) / 2 * kSlabs)));
    sum[b] += w[i] * v[i];
    wsum[b] += w[i];
  }
  std::printf("   slabs:");
  for (int b = 0; b < kSlabs; ++b) std::printf(" %+.2e", wsum[b] > 0 ? sum[b] / wsum[b] : 0.0);
  std::printf("\n");
}

// Removes the least-squares rigid-body part U.n + (Om x (x - c)).n from un.
void remove_rigid(const SmoothDrop& drop, const Surface& s, std::vector<double>& un) {
  const std::size_t n = s.x.size();
  Eigen::MatrixXd b(static_cast<Eigen::Index>(n), 6);
  Eigen::VectorXd y(static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < n; ++i) {
    const double sw = std::sqrt(s.w[i]);
    const Vec3 rx = (s.x[i] - drop.centroid()).cross(s.n[i]);
    const auto r = static_cast<Eigen::Index>(i);
    for (int q = 0; q < 3; ++q) {
      b(r, q) = sw * s.n[i][q];
      b(r, 3 + q) = sw * rx[q];
    }
    y[r] = sw * un[i];
  }
  const Eigen::VectorXd c = b.colPivHouseholderQr().solve(y);
  std::printf("   rigid part: U = (%.2e, %.2e, %.2e), Omega = (%.2e, %.2e, %.2e)\n", c[0], c[1],
              c[2], c[3], c[4], c[5]);
  for (std::size_t i = 0; i < n; ++i)
    un[i] -= Vec3(c[0], c[1], c[2]).dot(s.n[i]) +
             Vec3(c[3], c[4], c[5]).dot((s.x[i] - drop.centroid()).cross(s.n[i]));
}

double weighted_rms(const std::vector<double>& v, const std::vector<double>& w) {
  double s = 0, sw = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    s += w[i] * v[i] * v[i];
    sw += w[i];
  }
  return std::sqrt(s / sw);
}

// The library's n.u on a remeshed copy of the smooth surface (from its
// sampling `start`) against the reference quadrature `ref` at the same nodes.
bool compare_library(const SmoothDrop& drop, const Surface& start, const Surface& ref, double ca,
                     double alpha) {
  asm_mesh* m = nullptr;
  asm_params* p = nullptr;
  asm_velocity* v = nullptr;
  std::vector<double> xyz(3 * start.x.size());
  for (std::size_t i = 0; i < start.x.size(); ++i)
    for (int q = 0; q < 3; ++q) xyz[3 * i + static_cast<std::size_t>(q)] = start.x[i][q];
  std::vector<int> tri;
  bool ok =
      check(asm_params_create(&p), "params") &&
      check(asm_mesh_create(&m, xyz.data(), start.x.size(), start.tri.data(), start.tri.size() / 3),
            "create") &&
      check(asm_params_set_double(p, ASM_PARAM_ALPHA, alpha), "alpha") &&
      check(asm_restructure(m, p, nullptr), "restructure") && mesh_arrays(m, xyz, tri);
  if (!ok) {
    asm_params_destroy(p);
    asm_mesh_destroy(m);
    return false;
  }
  const std::size_t n = xyz.size() / 3;
  std::vector<Vec3> x(n), nrm(n);
  std::vector<double> kappa(n), w(n, 1.0);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = drop.point(drop.direction(Vec3(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2])));
    drop.geometry(x[i], nrm[i], kappa[i]);
    for (int q = 0; q < 3; ++q) xyz[3 * i + static_cast<std::size_t>(q)] = x[i][q];
  }
  double grad[9];
  std::vector<double> u(3 * n);
  ok = check(asm_mesh_set_vertices(m, xyz.data(), n), "set vertices") &&
       check(asm_flow_gradient(grad, ASM_FLOW_SHEAR), "gradient") &&
       check(asm_velocity_create_drops(&v, grad, ca, 1.0), "drops") &&
       check(asm_mesh_velocities(u.data(), n, m, p, v), "velocities");
  if (ok) {
    const std::vector<Vec3> ue = velocity(ref, x, kappa, ca);
    std::vector<double> d(n), une(n);
    double dmax = 0;
    for (std::size_t i = 0; i < n; ++i) {
      une[i] = ue[i].dot(nrm[i]);
      d[i] = Vec3(u[3 * i], u[3 * i + 1], u[3 * i + 2]).dot(nrm[i]) - une[i];
      dmax = std::max(dmax, std::fabs(d[i]));
    }
    std::printf(
        " library at alpha %g (%zu nodes): n.u - reference rms %.2e, max %.2e "
        "(reference n.u rms %.2e)\n",
        alpha, n, weighted_rms(d, w), dmax, weighted_rms(une, w));
    print_slabs(drop, x, d, w);
  }
  asm_velocity_destroy(v);
  asm_params_destroy(p);
  asm_mesh_destroy(m);
  return ok;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s MESH CA [DEGREE [LEVEL...]]\n", argv[0]);
    return 2;
  }
  double ca = 0;
  if (!parse_number(argv[2], ca) || !(ca >= 0) || !std::isfinite(ca)) {
    std::fprintf(stderr, "CA must be a finite number >= 0, not '%s'\n", argv[2]);
    return 2;
  }
  double degree = 16;
  if (argc > 3 && (!parse_number(argv[3], degree) || degree != std::floor(degree) || degree < 2 ||
                   degree > 40)) {
    std::fprintf(stderr, "DEGREE must be an integer in 2..40, not '%s'\n", argv[3]);
    return 2;
  }
  std::vector<int> levels;
  for (int a = 4; a < argc; ++a) {
    double level = 0;
    if (!parse_number(argv[a], level) || level != std::floor(level) || level < 2 || level > 7) {
      std::fprintf(stderr, "LEVEL must be an integer in 2..7, not '%s'\n", argv[a]);
      return 2;
    }
    levels.push_back(static_cast<int>(level));
  }
  if (levels.empty()) levels = {5, 6};
  asm_mesh* input = nullptr;
  std::vector<double> xyz;
  std::vector<int> tri;
  if (!check(asm_mesh_read(&input, argv[1], ASM_FORMAT_AUTO, nullptr), argv[1])) return 1;
  std::size_t surfaces = 0;
  const bool ok = mesh_arrays(input, xyz, tri) &&
                  check(asm_mesh_surface_count(&surfaces, input), "surface count");
  asm_mesh_destroy(input);
  if (!ok) return 1;
  const auto nb = static_cast<std::size_t>((degree + 1) * (degree + 1));
  if (surfaces != 1 || xyz.size() / 3 < nb) {
    std::fprintf(stderr,
                 "%s: %zu surfaces and %zu nodes; the reference takes one drop with at least "
                 "(DEGREE + 1)^2 = %zu nodes\n",
                 argv[1], surfaces, xyz.size() / 3, nb);
    return 1;
  }
  const SmoothDrop drop(xyz, tri, static_cast<int>(degree));
  std::printf("%s: %zu nodes, degree %d: fit distance rms %.2e, max %.2e\n", argv[1],
              xyz.size() / 3, static_cast<int>(degree), drop.fit_rms(), drop.fit_max());
  Surface finest;
  for (int level : levels) {
    Surface s;
    if (!sample(drop, level, s)) return 1;
    const std::vector<Vec3> u = velocity(s, s.x, s.kappa, ca);
    std::vector<double> un(s.x.size());
    double area = 0, kmax = 0;
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      un[i] = u[i].dot(s.n[i]);
      area += s.w[i];
      kmax = std::max(kmax, s.kappa[i]);
    }
    std::printf(" level %d (%zu nodes): area %.5f, largest curvature sum %.3f, n.u rms %.2e\n",
                level, s.x.size(), area, kmax, weighted_rms(un, s.w));
    remove_rigid(drop, s, un);
    std::printf("   without it: n.u rms %.2e\n", weighted_rms(un, s.w));
    print_slabs(drop, s.x, un, s.w);
    finest = std::move(s);
  }
  Surface start;  // the library's meshes start from the level-4 sampling
  if (!sample(drop, 4, start)) return 1;
  for (double alpha : {0.2, 0.1})
    if (!compare_library(drop, start, finest, ca, alpha)) return 1;
  return 0;
}
