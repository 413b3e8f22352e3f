// Solution of eq. (17) for the node velocities; see velocity_solver.hpp and
// docs/bem.md for the deflation. Vector operations here are O(N) and
// serial, in node order, so that the result does not depend on the thread
// count (the O(N^2) operator is the parallel part).
#include "bem/velocity_solver.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <vector>

#include "core/error.hpp"

namespace asmesh {

LinearFlow LinearFlow::shear() {
  LinearFlow f;
  f.grad(0, 1) = 1.0;
  return f;
}

LinearFlow LinearFlow::axisymmetric_strain() {
  LinearFlow f;
  f.grad.diagonal() << -0.5, -0.5, 1.0;
  return f;
}

LinearFlow LinearFlow::planar_extension() {
  LinearFlow f;
  f.grad.diagonal() << 1.0, -1.0, 0.0;
  return f;
}

void imposed_velocity(const BemSurfaceData& d, const LinearFlow& flow, NodeVectors& out) {
  const std::size_t n = d.size();
  out.x.resize(n);
  out.y.resize(n);
  out.z.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d u = flow(Eigen::Vector3d(d.x[i], d.y[i], d.z[i]));
    out.x[i] = u.x();
    out.y[i] = u.y();
    out.z[i] = u.z();
  }
}

namespace {

using Vec = Eigen::Vector3d;

Vec at(const NodeVectors& v, std::size_t i) { return Vec(v.x[i], v.y[i], v.z[i]); }
void put(NodeVectors& v, std::size_t i, const Vec& a) {
  v.x[i] = a.x();
  v.y[i] = a.y();
  v.z[i] = a.z();
}

// <a, b>_w = sum w_i a_i . b_i, in node order.
double wdot(const BemSurfaceData& d, const NodeVectors& a, const NodeVectors& b) {
  double s = 0.0;
  for (std::size_t i = 0; i < d.size(); ++i)
    s += d.w[i] * (a.x[i] * b.x[i] + a.y[i] * b.y[i] + a.z[i] * b.z[i]);
  return s;
}
double wnorm(const BemSurfaceData& d, const NodeVectors& a) { return std::sqrt(wdot(d, a, a)); }

// y += alpha x
void axpy(double alpha, const NodeVectors& x, NodeVectors& y) {
  for (std::size_t i = 0; i < x.size(); ++i) {
    y.x[i] += alpha * x.x[i];
    y.y[i] += alpha * x.y[i];
    y.z[i] += alpha * x.z[i];
  }
}
void scale(double alpha, NodeVectors& y) {
  for (std::size_t i = 0; i < y.size(); ++i) {
    y.x[i] *= alpha;
    y.y[i] *= alpha;
    y.z[i] *= alpha;
  }
}

// The equation (I - k K~) v = b with K~ = K - P + Q (velocity_solver.hpp).
class DeflatedSystem {
 public:
  DeflatedSystem(const StokesOperator& op, double k, bool deflate)
      : op_(op), d_(op.data()), k_(k), deflate_(deflate), kv_(d_.size()), pv_(d_.size()) {}

  // out = v - k K~ v. Counts the operator applications.
  void apply(const NodeVectors& v, NodeVectors& out) {
    op_.apply_double(v, kv_);
    ++matvecs_;
    if (deflate_) {
      rigid_projection(d_, v, pv_);
      axpy(-1.0, pv_, kv_);
      normal_projection(d_, v, pv_);
      axpy(1.0, pv_, kv_);
    }
    out = v;
    axpy(-k_, kv_, out);
  }
  int matvecs() const { return matvecs_; }
  const BemSurfaceData& data() const { return d_; }

 private:
  const StokesOperator& op_;
  const BemSurfaceData& d_;
  double k_;
  bool deflate_;
  NodeVectors kv_, pv_;
  int matvecs_ = 0;
};

// Picard iteration v <- b + k K~ v = v + (b - A v). Returns the relative
// residual of the last iterate tested.
double picard(DeflatedSystem& sys, const NodeVectors& b, double bnorm, const BemSolveParams& p,
              NodeVectors& v) {
  const BemSurfaceData& d = sys.data();
  NodeVectors av(d.size()), r(d.size());
  double rel = INFINITY;
  while (sys.matvecs() < p.max_iterations) {
    sys.apply(v, av);
    r = b;
    axpy(-1.0, av, r);
    rel = wnorm(d, r) / bnorm;
    axpy(1.0, r, v);
    if (rel <= p.tolerance) break;
  }
  return rel;
}

// Restarted GMRES(m) in the weighted inner product, modified Gram-Schmidt
// with one re-orthogonalisation, Givens rotations. Returns the relative true
// residual at the end of the last cycle.
double gmres(DeflatedSystem& sys, const NodeVectors& b, double bnorm, const BemSolveParams& p,
             NodeVectors& x, bool x_is_zero) {
  const BemSurfaceData& d = sys.data();
  const std::size_t n = d.size();
  const int m = p.gmres_restart;
  NodeVectors r(n), w(n);
  if (x_is_zero) {
    r = b;
  } else {
    sys.apply(x, w);
    r = b;
    axpy(-1.0, w, r);
  }
  double beta = wnorm(d, r);
  double rel = beta / bnorm;
  std::vector<NodeVectors> V;
  Eigen::MatrixXd H(m + 1, m);
  Eigen::VectorXd cs(m), sn(m), g(m + 1);
  while (rel > p.tolerance && sys.matvecs() + 1 < p.max_iterations) {
    V.assign(1, r);
    scale(1.0 / beta, V[0]);
    H.setZero();
    g.setZero();
    g(0) = beta;
    int j = 0;
    for (; j < m && sys.matvecs() + 1 < p.max_iterations;) {  // one kept for the check
      sys.apply(V[j], w);
      for (int pass = 0; pass < 2; ++pass)
        for (int i = 0; i <= j; ++i) {
          const double h = wdot(d, w, V[i]);
          H(i, j) += h;
          axpy(-h, V[i], w);
        }
      const double hn = wnorm(d, w);
      H(j + 1, j) = hn;
      for (int i = 0; i < j; ++i) {  // previous rotations on column j
        const double t = cs(i) * H(i, j) + sn(i) * H(i + 1, j);
        H(i + 1, j) = -sn(i) * H(i, j) + cs(i) * H(i + 1, j);
        H(i, j) = t;
      }
      const double den = std::hypot(H(j, j), H(j + 1, j));
      cs(j) = den > 0 ? H(j, j) / den : 1.0;
      sn(j) = den > 0 ? H(j + 1, j) / den : 0.0;
      H(j, j) = den;
      H(j + 1, j) = 0.0;
      g(j + 1) = -sn(j) * g(j);
      g(j) = cs(j) * g(j);
      ++j;
      if (std::abs(g(j)) <= p.tolerance * bnorm || !(hn > 1e-300 * bnorm)) break;
      V.emplace_back(w);
      scale(1.0 / hn, V.back());
    }
    // x += V y, H(0:j, 0:j) y = g(0:j) (upper triangular).
    const Eigen::VectorXd y = H.topLeftCorner(j, j).triangularView<Eigen::Upper>().solve(g.head(j));
    for (int i = 0; i < j; ++i) axpy(y(i), V[static_cast<std::size_t>(i)], x);
    // True residual (one more application, for an honest report).
    sys.apply(x, w);
    r = b;
    axpy(-1.0, w, r);
    beta = wnorm(d, r);
    rel = beta / bnorm;
  }
  return rel;
}

void check_params(const BemSolveParams& p) {
  if (!(std::isfinite(p.lambda) && p.lambda > 0.0))
    fail(ASM_E_INVALID_ARGUMENT, "viscosity ratio lambda = ", p.lambda,
         " must be finite and positive");
  if (!std::isfinite(p.ca)) fail(ASM_E_INVALID_ARGUMENT, "capillary number Ca = ", p.ca);
  if (!(p.flow.u0.allFinite() && p.flow.grad.allFinite()))
    fail(ASM_E_INVALID_ARGUMENT, "the imposed flow has a non-finite coefficient");
  if (!(p.tolerance > 0.0 && p.tolerance < 1.0))
    fail(ASM_E_INVALID_ARGUMENT, "tolerance ", p.tolerance, " must lie in (0, 1)");
  if (p.max_iterations < 1)
    fail(ASM_E_INVALID_ARGUMENT, "max_iterations ", p.max_iterations, " must be >= 1");
  if (p.iteration == BemIteration::kGmres && p.gmres_restart < 1)
    fail(ASM_E_INVALID_ARGUMENT, "gmres_restart ", p.gmres_restart, " must be >= 1");
}

}  // namespace

void rigid_projection(const BemSurfaceData& d, const NodeVectors& v, NodeVectors& out) {
  out.x.resize(d.size());
  out.y.resize(d.size());
  out.z.resize(d.size());
  for (int s = 0; s < d.surface_count(); ++s) {
    const std::size_t b = static_cast<std::size_t>(d.surface_begin[s]);
    const std::size_t e = static_cast<std::size_t>(d.surface_begin[s + 1]);
    double area = 0.0;
    Vec c = Vec::Zero(), mean = Vec::Zero();
    for (std::size_t i = b; i < e; ++i) {
      area += d.w[i];
      c += d.w[i] * Vec(d.x[i], d.y[i], d.z[i]);
      mean += d.w[i] * at(v, i);
    }
    c /= area;
    mean /= area;  // translation part: the weighted mean velocity
    Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
    Vec torque = Vec::Zero();
    for (std::size_t i = b; i < e; ++i) {
      const Vec r = Vec(d.x[i], d.y[i], d.z[i]) - c;
      inertia += d.w[i] * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
      torque += d.w[i] * r.cross(at(v, i));
    }
    // Rotation part Omega x r, Omega = M^-1 sum w r x v: the weighted-L2
    // projection onto the rotations about the centroid (which are orthogonal
    // to the translations).
    const Vec omega = inertia.inverse() * torque;  // 3x3 SPD for any closed surface
    for (std::size_t i = b; i < e; ++i)
      put(out, i, mean + omega.cross(Vec(d.x[i], d.y[i], d.z[i]) - c));
  }
}

void normal_projection(const BemSurfaceData& d, const NodeVectors& v, NodeVectors& out) {
  out.x.resize(d.size());
  out.y.resize(d.size());
  out.z.resize(d.size());
  for (int s = 0; s < d.surface_count(); ++s) {
    const std::size_t b = static_cast<std::size_t>(d.surface_begin[s]);
    const std::size_t e = static_cast<std::size_t>(d.surface_begin[s + 1]);
    double nn = 0.0, nv = 0.0;
    for (std::size_t i = b; i < e; ++i) {
      nn += d.w[i] * (d.nx[i] * d.nx[i] + d.ny[i] * d.ny[i] + d.nz[i] * d.nz[i]);
      nv += d.w[i] * (d.nx[i] * v.x[i] + d.ny[i] * v.y[i] + d.nz[i] * v.z[i]);
    }
    const double a = nv / nn;
    for (std::size_t i = b; i < e; ++i) put(out, i, a * Vec(d.nx[i], d.ny[i], d.nz[i]));
  }
}

BemSolveResult solve_bem_velocity(const StokesOperator& op, const BemSolveParams& p,
                                  NodeVectors& u) {
  check_params(p);
  const BemSurfaceData& d = op.data();
  const std::size_t n = d.size();
  if (p.warm_start && (u.x.size() != n || u.y.size() != n || u.z.size() != n))
    fail(ASM_E_INVALID_ARGUMENT, "warm start: the initial guess has ", u.x.size(), " entries for ",
         n, " nodes");
  const double lam = p.lambda;
  const double k = (lam - 1.0) / (lam + 1.0);  // double-layer factor of eq. (17)
  const double c = 2.0 / (lam + 1.0);          // single-layer and u_inf factor

  // b = 2/(l+1) (Ca u_inf - S f), the explicit part of eq. (17).
  NodeVectors b(n), sf(n);
  op.apply_single(sf);
  imposed_velocity(d, p.flow, b);
  for (std::size_t i = 0; i < n; ++i) {
    b.x[i] = c * (p.ca * b.x[i] - sf.x[i]);
    b.y[i] = c * (p.ca * b.y[i] - sf.y[i]);
    b.z[i] = c * (p.ca * b.z[i] - sf.z[i]);
  }
  BemSolveResult res;
  if (lam == 1.0 || n == 0) {
    u = std::move(b);
    return res;
  }
  const double bnorm = wnorm(d, b);
  if (bnorm == 0.0) {
    u.assign(n, 0.0);
    return res;
  }

  DeflatedSystem sys(op, k, p.deflate);
  NodeVectors v(n), pv(n);
  bool v_is_zero = false;
  if (p.warm_start) {
    v = u;  // v = u - k P u inverts u = v + k/(1-k) P v
    if (p.deflate) {
      rigid_projection(d, u, pv);
      axpy(-k, pv, v);
    }
  } else if (p.iteration == BemIteration::kPicard) {
    v = b;
  } else {
    v.assign(n, 0.0);
    v_is_zero = true;
  }
  res.residual = p.iteration == BemIteration::kPicard ? picard(sys, b, bnorm, p, v)
                                                      : gmres(sys, b, bnorm, p, v, v_is_zero);
  res.iterations = sys.matvecs();
  u = v;
  if (p.deflate) {  // restore the rigid-body part: u = v + k/(1-k) P v
    rigid_projection(d, v, pv);
    axpy(k / (1.0 - k), pv, u);
  }
  if (!(res.residual <= p.tolerance))
    fail(ASM_E_NOT_CONVERGED, "boundary-integral iteration (lambda = ", lam, ") reached ",
         res.iterations, " operator applications with relative residual ", res.residual,
         " > tolerance ", p.tolerance);
  return res;
}

}  // namespace asmesh
