// The velocity sources of asm_step (see velocity_source.hpp).
#include "evolve/velocity_source.hpp"

#include <cmath>
#include <cstddef>

#include "bem/stokes_operator.hpp"
#include "bem/surface_data.hpp"
#include "bem/velocity_solver.hpp"
#include "core/error.hpp"

namespace asmesh {

namespace {

bool all_finite(const Eigen::Matrix3d& m) { return m.allFinite(); }

}  // namespace

const VertexGeometry& GeometryCache::get() {
  if (!geo_) geo_ = compute_vertex_geometry(mesh_, surface_geometry());
  return *geo_;
}

const VertexGeometry& GeometryCache::checked() {
  const VertexGeometry& g = get();
  if (!checked_) {
    for (index_t v = 0; v < mesh_.vertex_slots(); ++v) {
      if (mesh_.vertex_deleted(v)) continue;
      const FitStatus s = g.status[v];
      if (s != FitStatus::kOk && s != FitStatus::kNotConverged)
        fail(ASM_E_INVALID_MESH, "the parabolic fit at vertex ", v, " failed (", to_string(s),
             "): its normal and curvatures are undefined; restructure the mesh or take a "
             "smaller dt");
    }
    checked_ = true;
  }
  return g;
}

// ---- host linear flow ------------------------------------------------------

LinearVelocity::LinearVelocity(const Eigen::Matrix3d& gradient, const Eigen::Vector3d& u0)
    : grad_(gradient), u0_(u0) {
  if (!all_finite(grad_)) fail(ASM_E_INVALID_ARGUMENT, "the velocity gradient is not finite");
  if (!u0_.allFinite()) fail(ASM_E_INVALID_ARGUMENT, "u0 is not finite");
}

VelocityStats LinearVelocity::evaluate(const SurfaceMesh& mesh, const VelocityRequest&,
                                       GeometryCache&, std::vector<double>& u) const {
  const index_t n = mesh.vertex_slots();
  u.assign(3 * static_cast<std::size_t>(n), 0.0);
  for (index_t v = 0; v < n; ++v) {
    if (mesh.vertex_deleted(v)) continue;
    const Vec3 w = u0_ + grad_ * mesh.position(v);
    for (int a = 0; a < 3; ++a) u[3 * static_cast<std::size_t>(v) + a] = w[a];
  }
  return {};
}

// ---- host callback ----------------------------------------------------------

CallbackVelocity::CallbackVelocity(asm_velocity_fn fn, void* user_data)
    : fn_(fn), user_data_(user_data) {
  if (!fn_) fail(ASM_E_INVALID_ARGUMENT, "argument 'fn' is NULL");
}

VelocityStats CallbackVelocity::evaluate(const SurfaceMesh& mesh, const VelocityRequest& request,
                                         GeometryCache&, std::vector<double>& u) const {
  const index_t slots = mesh.vertex_slots();
  std::vector<index_t> live;
  live.reserve(static_cast<std::size_t>(mesh.vertex_count()));
  for (index_t v = 0; v < slots; ++v)
    if (!mesh.vertex_deleted(v)) live.push_back(v);
  const std::size_t n = live.size();
  std::vector<double> xyz(3 * n), out(3 * n, 0.0);
  for (std::size_t i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a) xyz[3 * i + a] = mesh.position(live[i])[a];
  const int rc = fn_(out.data(), xyz.data(), n, request.time, user_data_);
  if (rc != 0)
    fail(ASM_E_CALLBACK, "the velocity callback returned ", rc, " (t = ", request.time, ")");
  u.assign(3 * static_cast<std::size_t>(slots), 0.0);
  for (std::size_t i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a) {
      const double w = out[3 * i + a];
      if (!std::isfinite(w))
        fail(ASM_E_CALLBACK, "the velocity callback gave a non-finite velocity at vertex ", live[i],
             " (component ", a, " = ", w, ", t = ", request.time, ")");
      u[3 * static_cast<std::size_t>(live[i]) + a] = w;
    }
  return {};
}

// ---- drops, eq. (17)-(18) -----------------------------------------------------

DropsVelocity::DropsVelocity(const Eigen::Matrix3d& gradient, double capillary_number,
                             double lambda, bool flux_correction)
    : grad_(gradient), ca_(capillary_number), lambda_(lambda), flux_correction_(flux_correction) {
  if (!(lambda > 0.0) || !std::isfinite(lambda))
    fail(ASM_E_INVALID_ARGUMENT, "viscosity ratio = ", lambda, " must be finite and > 0");
  if (!std::isfinite(capillary_number))
    fail(ASM_E_INVALID_ARGUMENT, "capillary number = ", capillary_number, " is not finite");
  if (!all_finite(grad_)) fail(ASM_E_INVALID_ARGUMENT, "the velocity gradient is not finite");
  const double scale = grad_.cwiseAbs().maxCoeff();
  if (std::abs(grad_.trace()) > 1e-12 * scale)
    fail(ASM_E_INVALID_ARGUMENT, "the velocity gradient has trace ", grad_.trace(),
         ": the imposed flow of eq. (17) must be incompressible (trace 0)");
}

VelocityStats DropsVelocity::evaluate(const SurfaceMesh& mesh, const VelocityRequest& request,
                                      GeometryCache& geometry, std::vector<double>& u) const {
  const VertexGeometry& g = geometry.checked();
  const index_t slots = mesh.vertex_slots();
  std::vector<double> normals(3 * static_cast<std::size_t>(slots), 0.0),
      kappa(static_cast<std::size_t>(slots), 0.0);
  for (index_t v = 0; v < slots; ++v) {
    if (mesh.vertex_deleted(v)) continue;
    for (int a = 0; a < 3; ++a) normals[3 * static_cast<std::size_t>(v) + a] = g.normal[v][a];
    kappa[static_cast<std::size_t>(v)] = g.curvature_sum(v);  // f = (kmin + kmax) n, eq. (18)
  }
  DirectStokesOperator op(make_bem_surface_data(mesh, normals.data(), kappa.data()));
  BemSolveParams p;
  p.lambda = lambda_;
  p.ca = ca_;
  p.flow.grad = grad_;
  p.tolerance = request.bem_tolerance;
  p.max_iterations = request.bem_max_iterations;
  NodeVectors nu;
  if (request.warm && request.warm->size() == 3 * static_cast<std::size_t>(slots)) {
    nu = gather_from_vertices(op.data(), request.warm->data());
    p.warm_start = true;
  }
  const BemSolveResult r = solve_bem_velocity(op, p, nu);
  if (flux_correction_) {
    // Zero net flux per drop (docs/evolve.md): u <- u - n <n, u>_w / <n, n>_w.
    NodeVectors q;
    normal_projection(op.data(), nu, q);
    for (std::size_t i = 0; i < nu.size(); ++i) {
      nu.x[i] -= q.x[i];
      nu.y[i] -= q.y[i];
      nu.z[i] -= q.z[i];
    }
  }
  u.assign(3 * static_cast<std::size_t>(slots), 0.0);
  scatter_to_vertices(op.data(), nu, u.data());
  VelocityStats s;
  s.iterations = r.iterations;
  s.residual = r.residual;
  return s;
}

}  // namespace asmesh
