// Direct summation of the subtracted single- and double-layer integrals of
// eq. (17). The inner loops run over a contiguous source range with no
// branch: the own-surface / other-surface distinction and the skipped node
// j = i are handled by splitting the source range at the target's surface
// and at the target itself, and the subtracted reference value (kappa_i,
// v_i) is 0 on the other surfaces. Each loop is a `#pragma omp simd`
// reduction, so its order is fixed by the code, not by the thread count.
//
// 1/r comes from inverse_sqrt() (a bit-level seed and four Newton steps, all
// multiply-adds): under the library's default -fmath-errno g++ 12 does not
// vectorise 1.0 / std::sqrt at all, and where it may (-fno-math-errno) the
// vsqrtpd + vdivpd pair is slower than the Newton steps on the FMA units.
//
// Flops per source-target pair, nominal (an FMA counted as 2, 1/sqrt as 2):
// single layer 32, double layer 34, both 50; inverse_sqrt() executes 17
// instead of 2, hence 47, 49, 65 executed (docs/bem.md).
#include "bem/stokes_operator.hpp"

#include <cmath>

#include "core/error.hpp"
#include "core/parallel.hpp"

namespace asmesh {

Eigen::Vector3d stokeslet_apply(const Eigen::Vector3d& r, const Eigen::Vector3d& a) {
  const double rn = r.norm();
  return kStokesletFactor * (a / rn + r * (r.dot(a) / (rn * rn * rn)));
}

Eigen::Vector3d stresslet_apply(const Eigen::Vector3d& r, const Eigen::Vector3d& v,
                                const Eigen::Vector3d& n) {
  const double rn = r.norm();
  return kStressletFactor * r * (r.dot(v) * r.dot(n) / std::pow(rn, 5));
}

void StokesOperator::apply_single_double(const NodeVectors& v, NodeVectors& single,
                                         NodeVectors& dbl) const {
  apply_single(single);
  apply_double(v, dbl);
}

namespace {

// Source arrays of one pass, restrict-qualified for the vectoriser.
struct Sources {
  const double* __restrict x;
  const double* __restrict y;
  const double* __restrict z;
  const double* __restrict wnx;  // w n
  const double* __restrict wny;
  const double* __restrict wnz;
  const double* __restrict kappa;
  const double* __restrict vx;  // double-layer density (may be null)
  const double* __restrict vy;
  const double* __restrict vz;
};

struct Acc {
  double x = 0, y = 0, z = 0;
};

// The hot loops get 512-bit vectors where the target has them (g++ prefers
// 256-bit ones for many AVX-512 CPUs; the 512-bit kernel measured ~1.5x
// faster here, docs/benchmarks.md). Elsewhere this changes nothing.
#if defined(__GNUC__) && !defined(__clang__)
#define ASMESH_BEM_KERNEL __attribute__((target("prefer-vector-width=512")))
#else
#define ASMESH_BEM_KERNEL
#endif

// Single layer over sources [j0, j1): sum w_j (kappa_j - kr) G'(x_j - xi) . n_j
// with G' = I/r + r r/r^3 (the 1/(8 pi) is applied once per target).
ASMESH_BEM_KERNEL void single_range(const Sources& s, std::int32_t j0, std::int32_t j1, double xi,
                                    double yi, double zi, double kr, Acc& out) {
  const double* __restrict x = s.x;
  const double* __restrict y = s.y;
  const double* __restrict z = s.z;
  const double* __restrict wnx = s.wnx;
  const double* __restrict wny = s.wny;
  const double* __restrict wnz = s.wnz;
  const double* __restrict kappa = s.kappa;
  double ax = 0, ay = 0, az = 0;
#pragma omp simd reduction(+ : ax, ay, az)
  for (std::int32_t j = j0; j < j1; ++j) {
    const double dx = x[j] - xi, dy = y[j] - yi, dz = z[j] - zi;
    const double r2 = dx * dx + dy * dy + dz * dz;
    const double ri = inverse_sqrt(r2);
    const double a = (kappa[j] - kr) * ri;                      // (kappa_j - kr) / r
    const double dn = dx * wnx[j] + dy * wny[j] + dz * wnz[j];  // r . w n
    const double b = a * dn * (ri * ri);                        // (kappa_j - kr) r.wn / r^3
    // Two updates per component: two FMAs (a * wn + b * d + ax as one
    // expression costs a multiply, an FMA and an add without reassociation).
    ax += a * wnx[j];
    ax += b * dx;
    ay += a * wny[j];
    ay += b * dy;
    az += a * wnz[j];
    az += b * dz;
  }
  out.x += ax;
  out.y += ay;
  out.z += az;
}

// Double layer over sources [j0, j1): sum w_j [T'(x_j - xi) . (v_j - vr)] . n_j
// with T' = r r r / r^5 (the 3/(2 pi) is applied once per target).
ASMESH_BEM_KERNEL void double_range(const Sources& s, std::int32_t j0, std::int32_t j1, double xi,
                                    double yi, double zi, double vrx, double vry, double vrz,
                                    Acc& out) {
  const double* __restrict x = s.x;
  const double* __restrict y = s.y;
  const double* __restrict z = s.z;
  const double* __restrict wnx = s.wnx;
  const double* __restrict wny = s.wny;
  const double* __restrict wnz = s.wnz;
  const double* __restrict vx = s.vx;
  const double* __restrict vy = s.vy;
  const double* __restrict vz = s.vz;
  double ax = 0, ay = 0, az = 0;
#pragma omp simd reduction(+ : ax, ay, az)
  for (std::int32_t j = j0; j < j1; ++j) {
    const double dx = x[j] - xi, dy = y[j] - yi, dz = z[j] - zi;
    const double r2 = dx * dx + dy * dy + dz * dz;
    const double ri = inverse_sqrt(r2);
    const double ri2 = ri * ri;
    const double dn = dx * wnx[j] + dy * wny[j] + dz * wnz[j];
    const double du = dx * (vx[j] - vrx) + dy * (vy[j] - vry) + dz * (vz[j] - vrz);
    const double c = du * dn * (ri2 * ri2 * ri);  // (r.dv)(r.wn)/r^5
    ax += c * dx;
    ay += c * dy;
    az += c * dz;
  }
  out.x += ax;
  out.y += ay;
  out.z += az;
}

// Both layers over sources [j0, j1), sharing r, 1/r and r.wn.
ASMESH_BEM_KERNEL void both_range(const Sources& s, std::int32_t j0, std::int32_t j1, double xi,
                                  double yi, double zi, double kr, double vrx, double vry,
                                  double vrz, Acc& sl, Acc& dl) {
  const double* __restrict x = s.x;
  const double* __restrict y = s.y;
  const double* __restrict z = s.z;
  const double* __restrict wnx = s.wnx;
  const double* __restrict wny = s.wny;
  const double* __restrict wnz = s.wnz;
  const double* __restrict kappa = s.kappa;
  const double* __restrict vx = s.vx;
  const double* __restrict vy = s.vy;
  const double* __restrict vz = s.vz;
  double ax = 0, ay = 0, az = 0, bx = 0, by = 0, bz = 0;
#pragma omp simd reduction(+ : ax, ay, az, bx, by, bz)
  for (std::int32_t j = j0; j < j1; ++j) {
    const double dx = x[j] - xi, dy = y[j] - yi, dz = z[j] - zi;
    const double r2 = dx * dx + dy * dy + dz * dz;
    const double ri = inverse_sqrt(r2);
    const double ri2 = ri * ri;
    const double dn = dx * wnx[j] + dy * wny[j] + dz * wnz[j];
    const double a = (kappa[j] - kr) * ri;
    const double b = a * dn * ri2;
    // Two updates per component: two FMAs (a * wn + b * d + ax as one
    // expression costs a multiply, an FMA and an add without reassociation).
    ax += a * wnx[j];
    ax += b * dx;
    ay += a * wny[j];
    ay += b * dy;
    az += a * wnz[j];
    az += b * dz;
    const double du = dx * (vx[j] - vrx) + dy * (vy[j] - vry) + dz * (vz[j] - vrz);
    const double c = du * dn * (ri2 * ri2 * ri);
    bx += c * dx;
    by += c * dy;
    bz += c * dz;
  }
  sl.x += ax;
  sl.y += ay;
  sl.z += az;
  dl.x += bx;
  dl.y += by;
  dl.z += bz;
}

struct Acc2 {
  Acc s, d;  // single, double layer
};

// Below ~2e5 pairs (N ~ 450) a team costs more than it saves.
bool parallel_worthwhile(std::int32_t n) { return std::int64_t(n) * n >= 200000; }

// For every target i (OpenMP over targets) calls range(i, j0, j1, own, acc)
// for its four source ranges: the other surfaces before and after its own
// surface [b, e) (own = false), and its own surface on either side of i
// (own = true; j = i is skipped); then store(i, acc). Each target's sum is
// formed by one thread in a fixed order, so the result does not depend on
// the thread count. (Blocking the sources for L1 was tried: no measurable
// gain up to N = 16000, whose source arrays fit in L2.)
template <class Range, class Store>
void sweep(std::int32_t n, const std::int32_t* surface_begin, const std::int32_t* surface,
           Range&& range, Store&& store) {
  ParallelErrors errors;  // no exception may leave the region (core/parallel.hpp)
#pragma omp parallel for schedule(static) if (parallel_worthwhile(n))
  for (std::int32_t i = 0; i < n; ++i) errors.run([&] {
    const std::int32_t b = surface_begin[surface[i]], e = surface_begin[surface[i] + 1];
    Acc2 a;
    range(i, 0, b, false, a);
    range(i, b, i, true, a);
    range(i, i + 1, e, true, a);
    range(i, e, n, false, a);
    store(i, a);
  });
  errors.rethrow();
}

void check_size(const NodeVectors& v, std::size_t n, const char* what) {
  if (v.x.size() != n || v.y.size() != n || v.z.size() != n)
    fail(ASM_E_INVALID_ARGUMENT, "StokesOperator: ", what, " has ", v.x.size(), "/", v.y.size(),
         "/", v.z.size(), " entries for ", n, " nodes");
}

void prepare_out(NodeVectors& out, std::size_t n) {
  out.x.resize(n);
  out.y.resize(n);
  out.z.resize(n);
}

}  // namespace

DirectStokesOperator::DirectStokesOperator(BemSurfaceData data) : d_(std::move(data)) {
  d_.index_surfaces();
  const std::size_t n = d_.size();
  if (n > static_cast<std::size_t>(INT32_MAX))
    fail(ASM_E_LIMIT, "DirectStokesOperator: ", n, " nodes exceed the index range");
  wnx_.resize(n);
  wny_.resize(n);
  wnz_.resize(n);
  for (std::size_t j = 0; j < n; ++j) {
    wnx_[j] = d_.w[j] * d_.nx[j];
    wny_[j] = d_.w[j] * d_.ny[j];
    wnz_[j] = d_.w[j] * d_.nz[j];
  }
}

void DirectStokesOperator::apply_single(NodeVectors& out) const {
  const std::int32_t n = static_cast<std::int32_t>(d_.size());
  prepare_out(out, d_.size());
  const Sources s{d_.x.data(), d_.y.data(),     d_.z.data(), wnx_.data(), wny_.data(),
                  wnz_.data(), d_.kappa.data(), nullptr,     nullptr,     nullptr};
  sweep(
      n, d_.surface_begin.data(), d_.surface.data(),
      [&](std::int32_t i, std::int32_t j0, std::int32_t j1, bool own, Acc2& a) {
        single_range(s, j0, j1, s.x[i], s.y[i], s.z[i], own ? s.kappa[i] : 0.0, a.s);
      },
      [&](std::int32_t i, const Acc2& a) {
        out.x[i] = kStokesletFactor * a.s.x;
        out.y[i] = kStokesletFactor * a.s.y;
        out.z[i] = kStokesletFactor * a.s.z;
      });
}

void DirectStokesOperator::apply_double(const NodeVectors& v, NodeVectors& out) const {
  const std::int32_t n = static_cast<std::int32_t>(d_.size());
  check_size(v, d_.size(), "the density");
  if (&out == &v) fail(ASM_E_INVALID_ARGUMENT, "StokesOperator::apply_double: out aliases v");
  prepare_out(out, d_.size());
  const Sources s{d_.x.data(), d_.y.data(),     d_.z.data(), wnx_.data(), wny_.data(),
                  wnz_.data(), d_.kappa.data(), v.x.data(),  v.y.data(),  v.z.data()};
  sweep(
      n, d_.surface_begin.data(), d_.surface.data(),
      [&](std::int32_t i, std::int32_t j0, std::int32_t j1, bool own, Acc2& a) {
        double_range(s, j0, j1, s.x[i], s.y[i], s.z[i], own ? s.vx[i] : 0.0, own ? s.vy[i] : 0.0,
                     own ? s.vz[i] : 0.0, a.d);
      },
      [&](std::int32_t i, const Acc2& a) {
        // + v_i: the PV integral of T . n over the own surface is I.
        out.x[i] = kStressletFactor * a.d.x + s.vx[i];
        out.y[i] = kStressletFactor * a.d.y + s.vy[i];
        out.z[i] = kStressletFactor * a.d.z + s.vz[i];
      });
}

void DirectStokesOperator::apply_single_double(const NodeVectors& v, NodeVectors& single,
                                               NodeVectors& dbl) const {
  const std::int32_t n = static_cast<std::int32_t>(d_.size());
  check_size(v, d_.size(), "the density");
  if (&dbl == &v || &single == &v || &single == &dbl)
    fail(ASM_E_INVALID_ARGUMENT, "StokesOperator::apply_single_double: outputs alias");
  prepare_out(single, d_.size());
  prepare_out(dbl, d_.size());
  const Sources s{d_.x.data(), d_.y.data(),     d_.z.data(), wnx_.data(), wny_.data(),
                  wnz_.data(), d_.kappa.data(), v.x.data(),  v.y.data(),  v.z.data()};
  sweep(
      n, d_.surface_begin.data(), d_.surface.data(),
      [&](std::int32_t i, std::int32_t j0, std::int32_t j1, bool own, Acc2& a) {
        both_range(s, j0, j1, s.x[i], s.y[i], s.z[i], own ? s.kappa[i] : 0.0, own ? s.vx[i] : 0.0,
                   own ? s.vy[i] : 0.0, own ? s.vz[i] : 0.0, a.s, a.d);
      },
      [&](std::int32_t i, const Acc2& a) {
        single.x[i] = kStokesletFactor * a.s.x;
        single.y[i] = kStokesletFactor * a.s.y;
        single.z[i] = kStokesletFactor * a.s.z;
        dbl.x[i] = kStressletFactor * a.d.x + s.vx[i];
        dbl.y[i] = kStressletFactor * a.d.y + s.vy[i];
        dbl.z[i] = kStressletFactor * a.d.z + s.vz[i];
      });
}

}  // namespace asmesh
