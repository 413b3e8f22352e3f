// Tests of the boundary-integral node data and operators (src/bem):
// kernel normalisation identities, the direct sum against a naive Eigen
// reference, the exact P2 single layer (VALIDATION.md, BEM section), node
// weights and area estimates, the own-surface subtraction with several
// surfaces, thread-count independence.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstring>
#include <random>

#include "bem/stokes_operator.hpp"
#include "bem/surface_data.hpp"
#include "core/error.hpp"
#include "core/generators.hpp"

using namespace asmesh;
using Eigen::Vector3d;

namespace {

// Exact outward normals and a curvature field kappa(unit direction) of a
// sphere mesh (radius r, centre c), as 3 + 1 doubles per vertex.
template <class Kappa>
void sphere_fields(const SurfaceMesh& m, const Vector3d& c, Kappa kappa, std::vector<double>& nrm,
                   std::vector<double>& k) {
  const std::size_t nv = static_cast<std::size_t>(m.vertex_slots());
  nrm.resize(3 * nv);
  k.resize(nv);
  for (std::size_t v = 0; v < nv; ++v) {
    const Vector3d d = (m.position(static_cast<index_t>(v)) - c).normalized();
    for (int a = 0; a < 3; ++a) nrm[3 * v + a] = d[a];
    k[v] = kappa(d);
  }
}

// Node data of a sphere; kRescaled uses the exact area 4 pi r^2.
template <class Kappa>
BemSurfaceData sphere_data(int level, double r, const Vector3d& c, Kappa kappa,
                           BemWeightRule rule = BemWeightRule::kRescaled, bool exact_area = true) {
  SurfaceMesh m = make_sphere(level, r, c);
  std::vector<double> nrm, k;
  sphere_fields(m, c, kappa, nrm, k);
  BemDataOptions o;
  o.weights = rule;
  if (exact_area) o.surface_area = {4.0 * M_PI * r * r};
  return make_bem_surface_data(m, nrm.data(), k.data(), o);
}

// Concatenates node data of separate surfaces (surface ids renumbered).
BemSurfaceData concat(const BemSurfaceData& a, const BemSurfaceData& b) {
  BemSurfaceData d = a;
  const std::int32_t off = a.surface_count();
  auto app = [](std::vector<double>& x, const std::vector<double>& y) {
    x.insert(x.end(), y.begin(), y.end());
  };
  app(d.x, b.x), app(d.y, b.y), app(d.z, b.z), app(d.nx, b.nx), app(d.ny, b.ny), app(d.nz, b.nz),
      app(d.w, b.w), app(d.kappa, b.kappa);
  for (std::int32_t s : b.surface) d.surface.push_back(s + off);
  d.vertex.insert(d.vertex.end(), b.size(), -1);
  d.index_surfaces();
  return d;
}

double p2(double c) { return 0.5 * (3 * c * c - 1); }

// Naive reference: the subtracted sums of stokes_operator.hpp written
// directly with the scalar Eigen kernels.
void naive(const BemSurfaceData& d, const NodeVectors& v, NodeVectors& sl, NodeVectors& dl) {
  const std::size_t n = d.size();
  sl = NodeVectors(n);
  dl = NodeVectors(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vector3d xi(d.x[i], d.y[i], d.z[i]), vi(v.x[i], v.y[i], v.z[i]);
    Vector3d s = Vector3d::Zero(), t = vi;
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      const bool own = d.surface[j] == d.surface[i];
      const Vector3d r = Vector3d(d.x[j], d.y[j], d.z[j]) - xi;
      const Vector3d nj(d.nx[j], d.ny[j], d.nz[j]);
      const Vector3d vj(v.x[j], v.y[j], v.z[j]);
      s += d.w[j] * (d.kappa[j] - (own ? d.kappa[i] : 0.0)) * stokeslet_apply(r, nj);
      t += d.w[j] * stresslet_apply(r, vj - (own ? vi : Vector3d::Zero()), nj);
    }
    sl.x[i] = s.x(), sl.y[i] = s.y(), sl.z[i] = s.z();
    dl.x[i] = t.x(), dl.y[i] = t.y(), dl.z[i] = t.z();
  }
}

double max_abs_diff(const NodeVectors& a, const NodeVectors& b) {
  double m = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    m = std::max(
        {m, std::abs(a.x[i] - b.x[i]), std::abs(a.y[i] - b.y[i]), std::abs(a.z[i] - b.z[i])});
  return m;
}

double max_abs(const NodeVectors& a) { return max_abs_diff(a, NodeVectors(a.size())); }

// Max relative error of -S f against the exact lambda = 1 P2 velocity
// u_r = -4/35 P2, u_theta = -1/35 dP2/dtheta (VALIDATION.md).
double p2_single_layer_error(const BemSurfaceData& d) {
  DirectStokesOperator op(d);
  NodeVectors s;
  op.apply_single(s);
  double err = 0;
  for (std::size_t i = 0; i < d.size(); ++i) {
    const Vector3d e = Vector3d(d.x[i], d.y[i], d.z[i]).normalized();
    const double c = e.z(), st = std::sqrt(std::max(0.0, 1 - c * c));
    const Vector3d eth =
        st > 1e-12 ? Vector3d(c * e.x() / st, c * e.y() / st, -st) : Vector3d::Zero();
    const Vector3d exact = -4.0 / 35 * p2(c) * e + 3.0 / 35 * c * st * eth;
    err = std::max(err, (Vector3d(-s.x[i], -s.y[i], -s.z[i]) - exact).norm());
  }
  return err / (4.0 / 35);  // max |u| = 4/35 at the poles
}

// Surface area of the ellipsoid with semi-axes a >= b >= c (Legendre's
// formula with incomplete elliptic integrals).
double ellipsoid_area(double a, double b, double c) {
  const double phi = std::acos(c / a);
  const double k = std::sqrt(a * a * (b * b - c * c) / (b * b * (a * a - c * c)));
  const double s = std::sin(phi);
  return 2 * M_PI * c * c +
         2 * M_PI * a * b / s *
             (std::ellint_2(k, phi) * s * s + std::ellint_1(k, phi) * (1 - s * s));
}

}  // namespace

TEST(BemKernel, InverseSqrtIsAccurateToAboutOneUlp) {
  double worst = 0;
  for (int k = 0; k < 75000; ++k) {  // x from 1e-12 to ~1e12, log-spaced
    const double x = 1e-12 * std::pow(1.000731, k);
    worst = std::max(worst, std::abs(inverse_sqrt(x) * std::sqrt(x) - 1.0));
  }
  EXPECT_LT(worst, 4e-16);
}

// VALIDATION.md (signs): the closed-surface identities that pin the
// normalisation G = (I/r + rr/r^3)/(8 pi), T = (3/(2 pi)) rrr/r^5, r = x' - x:
// integral G.n = 0 everywhere, integral T.n = 2I inside, 0 outside, and on
// the surface (PV, with the subtraction) I, which makes the subtracted
// double layer of a constant density exact.
TEST(BemKernel, NormalisationIdentities) {
  const BemSurfaceData d =
      sphere_data(4, 1.0, Vector3d::Zero(), [](const Vector3d&) { return 1.0; });
  for (const Vector3d& x :
       {Vector3d(0, 0, 0), Vector3d(0.3, -0.2, 0.1), Vector3d(2.5, 0.5, -1.0)}) {
    const bool inside = x.norm() < 1.0;
    Eigen::Matrix3d tn = Eigen::Matrix3d::Zero();
    Vector3d gn = Vector3d::Zero();
    for (std::size_t j = 0; j < d.size(); ++j) {
      const Vector3d r = Vector3d(d.x[j], d.y[j], d.z[j]) - x, n(d.nx[j], d.ny[j], d.nz[j]);
      gn += d.w[j] * stokeslet_apply(r, n);
      for (int a = 0; a < 3; ++a) tn.col(a) += d.w[j] * stresslet_apply(r, Vector3d::Unit(a), n);
    }
    EXPECT_LT(gn.norm(), 1e-3) << x.transpose();
    const Eigen::Matrix3d expect = (inside ? 2.0 : 0.0) * Eigen::Matrix3d::Identity();
    EXPECT_LT((tn - expect).norm(), 2e-3) << x.transpose() << "\n" << tn;
  }
  DirectStokesOperator op(d);
  NodeVectors one(d.size()), out;
  one.x.assign(d.size(), 1.0);
  one.z.assign(d.size(), -0.5);
  op.apply_double(one, out);
  EXPECT_LT(max_abs_diff(out, one), 1e-14);
}

TEST(BemKernel, DirectSumMatchesNaiveReference) {
  // Two surfaces (one of them no longer a sphere), random fields.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  BemSurfaceData a =
      sphere_data(2, 1.0, Vector3d(0, 0, 0), [&](const Vector3d&) { return 2 + 0.3 * u(rng); });
  BemSurfaceData b = sphere_data(2, 0.7, Vector3d(2.2, 0.3, -0.4),
                                 [&](const Vector3d&) { return 3 + 0.3 * u(rng); });
  for (std::size_t i = 0; i < a.size(); ++i) a.x[i] *= 1.3;
  const BemSurfaceData d = concat(a, b);
  NodeVectors v(d.size());
  for (std::size_t i = 0; i < d.size(); ++i) v.x[i] = u(rng), v.y[i] = u(rng), v.z[i] = u(rng);
  NodeVectors sl0, dl0, sl, dl, sl2, dl2;
  naive(d, v, sl0, dl0);
  DirectStokesOperator op(d);
  op.apply_single(sl);
  op.apply_double(v, dl);
  op.apply_single_double(v, sl2, dl2);
  const double ss = max_abs(sl0), sd = max_abs(dl0);
  EXPECT_LT(max_abs_diff(sl, sl0), 1e-13 * ss);
  EXPECT_LT(max_abs_diff(dl, dl0), 1e-13 * sd);
  EXPECT_LT(max_abs_diff(sl2, sl0), 1e-13 * ss);
  EXPECT_LT(max_abs_diff(dl2, dl0), 1e-13 * sd);
  EXPECT_THROW(op.apply_double(v, v), Error);
}

// VALIDATION.md: lambda = 1 P2 single layer at 162, 642, 2562 nodes, weights
// rescaled to the exact area: about 4e-3, 1.2e-3, 3.7e-4; first order in 1/N.
TEST(BemKernel, SingleLayerP2ConvergesAtFirstOrderInOneOverN) {
  const auto kp2 = [](const Vector3d& x) { return p2(x.z()); };
  double e[3], n[3];
  for (int l = 2; l <= 4; ++l) {
    const BemSurfaceData d = sphere_data(l, 1.0, Vector3d::Zero(), kp2);
    e[l - 2] = p2_single_layer_error(d);
    n[l - 2] = static_cast<double>(d.size());
  }
  EXPECT_LT(e[0], 4.2e-3);
  EXPECT_LT(e[1], 1.3e-3);
  EXPECT_LT(e[2], 4.0e-4);
  const double order = std::log(e[0] / e[2]) / std::log(n[2] / n[0]);
  EXPECT_GT(order, 0.8);
  EXPECT_LT(order, 1.2);
}

// VALIDATION.md: without the rescaling the error is about 4x larger; the
// built-in curvature-corrected area estimate does as well as the exact area.
TEST(BemKernel, RescaledWeightsBeatThirdAreas) {
  const auto kp2 = [](const Vector3d& x) { return p2(x.z()); };
  for (int l = 2; l <= 4; ++l) {
    const double exact = p2_single_layer_error(sphere_data(l, 1.0, Vector3d::Zero(), kp2));
    const double flat = p2_single_layer_error(
        sphere_data(l, 1.0, Vector3d::Zero(), kp2, BemWeightRule::kThirdArea));
    // kRescaled without a given area uses estimate_surface_areas(); its
    // curvature field here is P2, not the sphere's 2, so pass 2 for the area.
    SurfaceMesh m = make_sphere(l, 1.0, Vector3d::Zero());
    std::vector<double> nrm, k, k2;
    sphere_fields(m, Vector3d::Zero(), kp2, nrm, k);
    k2.assign(k.size(), 2.0);
    BemDataOptions o;
    o.surface_area = estimate_surface_areas(m, k2.data());
    const double est = p2_single_layer_error(make_bem_surface_data(m, nrm.data(), k.data(), o));
    EXPECT_GT(flat / exact, 2.5) << "level " << l;
    EXPECT_LT(est, 1.05 * exact) << "level " << l;
  }
}

// estimate_surface_areas: O(h^4) on spheres (the flat polyhedron is O(h^2)),
// and better than the polyhedron on an ellipsoid.
TEST(BemKernel, CurvatureCorrectedAreaEstimate) {
  double prev = 0;
  for (int l = 2; l <= 5; ++l) {
    SurfaceMesh m = make_sphere(l, 2.0, Vector3d(1, 0, 0));
    std::vector<double> k(static_cast<std::size_t>(m.vertex_slots()), 1.0);  // 2/R
    const double exact = 16 * M_PI;
    const double est = estimate_surface_areas(m, k.data())[0];
    const double err = std::abs(est - exact) / exact, flat = std::abs(m.area(0) - exact) / exact;
    EXPECT_LT(err, 0.05 * flat) << "level " << l;
    if (l > 2) {
      EXPECT_GT(prev / err, 10.0) << "level " << l;  // ~16: fourth order
    }
    prev = err;
  }
  const double a = 1.6, b = 1.0, c = 0.7;
  SurfaceMesh m = make_ellipsoid(4, Vector3d(a, b, c), Vector3d::Zero());
  std::vector<double> k(static_cast<std::size_t>(m.vertex_slots()));
  for (index_t v = 0; v < m.vertex_slots(); ++v) {
    const Vector3d& p = m.position(v);
    const double h = 1.0 / Vector3d(p.x() / (a * a), p.y() / (b * b), p.z() / (c * c)).norm();
    k[v] = h * h * h * (a * a + b * b + c * c - p.squaredNorm()) / (a * a * b * b * c * c);
  }
  const double exact = ellipsoid_area(a, b, c);
  const double err = std::abs(estimate_surface_areas(m, k.data())[0] - exact) / exact;
  const double flat = std::abs(m.area(0) - exact) / exact;
  EXPECT_LT(err, 0.5 * flat);
}

TEST(BemKernel, SurfaceDataSortsNodesBySurface) {
  // Two spheres whose vertices are interleaved in the mesh.
  MeshData a = icosphere_data(1), b = icosphere_data(1);
  const std::size_t na = a.vertex_count(), nb = b.vertex_count();
  MeshData d;
  std::vector<std::int32_t> map_a(na), map_b(nb);
  for (std::size_t v = 0, i = 0; v < std::max(na, nb); ++v) {
    if (v < na) {
      map_a[v] = static_cast<std::int32_t>(i++);
      d.xyz.insert(d.xyz.end(), {a.xyz[3 * v], a.xyz[3 * v + 1], a.xyz[3 * v + 2]});
    }
    if (v < nb) {
      map_b[v] = static_cast<std::int32_t>(i++);
      d.xyz.insert(d.xyz.end(),
                   {0.5 * b.xyz[3 * v] + 3, 0.5 * b.xyz[3 * v + 1], 0.5 * b.xyz[3 * v + 2]});
    }
  }
  for (std::int32_t t : a.tri) d.tri.push_back(map_a[t]);
  for (std::int32_t t : b.tri) d.tri.push_back(map_b[t]);
  SurfaceMesh m = SurfaceMesh::from_data(d, 1000);
  ASSERT_EQ(m.surface_count(), 2);
  const std::size_t nv = static_cast<std::size_t>(m.vertex_slots());
  std::vector<double> nrm(3 * nv), k(nv);
  for (std::size_t v = 0; v < nv; ++v) {
    const Vector3d c =
        m.position(static_cast<index_t>(v)).x() > 1.5 ? Vector3d(3, 0, 0) : Vector3d::Zero();
    const Vector3d e = (m.position(static_cast<index_t>(v)) - c).normalized();
    for (int q = 0; q < 3; ++q) nrm[3 * v + q] = e[q];
    k[v] = c.x() > 0 ? 4.0 : 2.0;
  }
  BemDataOptions o;
  o.surface_area = {0.0, 0.0};  // use the estimate for both
  const BemSurfaceData bd = make_bem_surface_data(m, nrm.data(), k.data(), o);
  ASSERT_EQ(bd.size(), nv);
  ASSERT_EQ(bd.surface_count(), 2);
  for (int s = 0; s < 2; ++s) {
    double wsum = 0;
    for (std::int32_t i = bd.surface_begin[s]; i < bd.surface_begin[s + 1]; ++i) {
      EXPECT_EQ(bd.surface[i], s);
      EXPECT_EQ(m.surface_of(bd.vertex[i]), s);
      EXPECT_EQ(bd.x[i], m.position(bd.vertex[i]).x());
      wsum += bd.w[i];
    }
    const double r = m.surface_of(0) == s ? 1.0 : 0.5;
    EXPECT_NEAR(wsum / (4 * M_PI * r * r), 1.0, 1e-2) << "surface " << s;  // 42 nodes
  }
  // scatter/gather round trip
  std::vector<double> xyz(3 * nv, -7.0);
  NodeVectors u(bd.size());
  for (std::size_t i = 0; i < bd.size(); ++i) u.x[i] = double(i), u.y[i] = -double(i), u.z[i] = 0.5;
  scatter_to_vertices(bd, u, xyz.data());
  for (std::size_t i = 0; i < bd.size(); ++i)
    EXPECT_EQ(xyz[3 * std::size_t(bd.vertex[i])], double(i));
  const NodeVectors back = gather_from_vertices(bd, xyz.data());
  EXPECT_EQ(max_abs_diff(back, u), 0.0);
}

TEST(BemKernel, RejectsBadInput) {
  BemSurfaceData d = sphere_data(1, 1.0, Vector3d::Zero(), [](const Vector3d&) { return 2.0; });
  d.surface[5] = 1;  // surface 1 in the middle of surface 0
  EXPECT_THROW(d.index_surfaces(), Error);
  d.surface[5] = 0;
  d.w.pop_back();
  EXPECT_THROW(DirectStokesOperator{d}, Error);
  SurfaceMesh m = make_sphere(1, 1.0, Vector3d::Zero());
  std::vector<double> nrm(3 * static_cast<std::size_t>(m.vertex_slots()), 0.0),
      k(m.vertex_slots(), 2.0);
  try {
    make_bem_surface_data(m, nrm.data(), k.data());
    ADD_FAILURE() << "accepted zero normals";
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), ASM_E_INVALID_ARGUMENT);
    EXPECT_NE(std::string(e.what()).find("vertex 0"), std::string::npos) << e.what();
  }
}

// Several surfaces: the subtraction is over the target's own surface only,
// and the PV term v_i is added once, not per surface. A density that is
// constant on every surface is reproduced (its other-surface integrals
// vanish), and a rigid motion of one drop is an eigenvector of K per drop
// (eigenvalue 1 on that drop, 0 on the other).
TEST(BemKernel, OwnSurfaceSubtractionWithTwoSurfaces) {
  const auto two = [](const Vector3d&) { return 2.0; };
  const BemSurfaceData d = concat(sphere_data(3, 1.0, Vector3d::Zero(), two),
                                  sphere_data(3, 1.0, Vector3d(2.6, 0.4, 0), two));
  DirectStokesOperator op(d);
  NodeVectors one(d.size()), out;
  one.y.assign(d.size(), 1.0);
  op.apply_double(one, out);
  EXPECT_LT(max_abs_diff(out, one), 1e-3);  // (2 if v_i were added per surface)
  NodeVectors rot(d.size());                // rotation of drop 0 about its centre
  for (std::int32_t i = 0; i < d.surface_begin[1]; ++i) rot.x[i] = -d.y[i], rot.y[i] = d.x[i];
  op.apply_double(rot, out);
  EXPECT_LT(max_abs_diff(out, rot), 2e-3);
  // Both drops at rest (f = 2n on each): the single layer is exactly zero
  // from the own surface and quadrature-small from the other.
  op.apply_single(out);
  EXPECT_LT(max_abs(out), 1e-4);
}

// Each target's sum is formed by one thread in a fixed order: any thread
// count gives the same bits.
TEST(BemKernel, ThreadCountDoesNotChangeABit) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  const BemSurfaceData d =
      concat(sphere_data(3, 1.0, Vector3d::Zero(), [&](const Vector3d&) { return 2 + u(rng); }),
             sphere_data(2, 0.5, Vector3d(0, 0, 2), [&](const Vector3d&) { return 4 + u(rng); }));
  NodeVectors v(d.size());
  for (std::size_t i = 0; i < d.size(); ++i) v.x[i] = u(rng), v.y[i] = u(rng), v.z[i] = u(rng);
  DirectStokesOperator op(d);
  const int saved = omp_get_max_threads();
  NodeVectors s[3], t[3];
  const int teams[3] = {1, 2, 3};
  for (int k = 0; k < 3; ++k) {
    omp_set_num_threads(teams[k]);
    op.apply_single_double(v, s[k], t[k]);
  }
  omp_set_num_threads(saved);
  for (int k = 1; k < 3; ++k) {
    EXPECT_EQ(std::memcmp(s[0].x.data(), s[k].x.data(), d.size() * sizeof(double)), 0);
    EXPECT_EQ(std::memcmp(s[0].z.data(), s[k].z.data(), d.size() * sizeof(double)), 0);
    EXPECT_EQ(std::memcmp(t[0].y.data(), t[k].y.data(), d.size() * sizeof(double)), 0);
  }
}
