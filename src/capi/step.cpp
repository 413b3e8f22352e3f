// Evolution section of asmesh.h: imposed flows, velocity sources, the mesh
// time, asm_mesh_velocities, asm_step and asm_advance (Sec. 2.3.2, 4). The
// time stepping itself is src/evolve; restructuring after a step goes
// through restructure_mesh() (capi/restructure_call.hpp), which carries the
// drop solver's warm start to the new nodes. See docs/evolve.md.
#include <chrono>
#include <cmath>
#include <cstring>
#include <memory>
#include <sstream>
#include <string>
#include <utility>

#include "bem/velocity_solver.hpp"
#include "capi/guard.hpp"
#include "capi/restructure_call.hpp"
#include "core/log.hpp"
#include "evolve/time_step.hpp"
#include "evolve/velocity_source.hpp"

struct asm_velocity {
  std::unique_ptr<asmesh::VelocitySource> source;
};

using asmesh::fail;
using asmesh::capi::guarded;
using asmesh::capi::require;

namespace {

Eigen::Matrix3d gradient_from(const double* g) {
  Eigen::Matrix3d m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = g[3 * i + j];  // row-major, u_i = G_ij x_j
  return m;
}

asmesh::StepOptions step_options(const asmesh::Params& p) {
  asmesh::StepOptions o;
  o.normal_velocity = p.get_int(ASM_PARAM_NORMAL_VELOCITY) != 0;
  o.bem_tolerance = p.get(ASM_PARAM_BEM_TOLERANCE);
  o.bem_max_iterations = static_cast<int>(p.get_int(ASM_PARAM_BEM_MAX_ITERATIONS));
  o.max_threads = static_cast<int>(p.get_int(ASM_PARAM_MAX_THREADS));
  return o;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Sums over the steps of one asm_step / asm_advance call.
struct Totals {
  double dt = 0.0;
  int64_t steps = 0;
  int64_t iterations = 0;
  double residual = 0.0;
  double max_speed = 0.0;
  int64_t added = 0, removed = 0, flips = 0;
  bool converged = true;
  double seconds_velocity = 0.0, seconds_restructure = 0.0;
};

// One step of `mesh` (strong guarantee: a copy is stepped and restructured,
// then moved in). dt > 0: that step; dt = 0: the automatic one, clipped to
// land on *t_end when given.
void step_once(asm_mesh& mesh, const asmesh::Params& params, const asmesh::VelocitySource& src,
               double dt, const double* t_end, Totals& tot) {
  asm_mesh work(mesh);
  asmesh::StepOptions o = step_options(params);
  bool lands = false;
  if (dt > 0.0) {
    o.dt = dt;
  } else {
    o.dt = asmesh::automatic_time_step(work.mesh, params.get(ASM_PARAM_TIME_STEP_FACTOR));
    if (t_end && !(work.time + o.dt < *t_end)) {
      o.dt = *t_end - work.time;
      lands = true;
    }
  }
  const asmesh::StepResult r = asmesh::heun_step(work.mesh, src, work.time, o, &work.warm_velocity);
  work.time = lands ? *t_end : work.time + o.dt;

  const auto t0 = std::chrono::steady_clock::now();
  asmesh::RestructureReport rr, on_failure;
  bool converged = true;
  try {
    rr = asmesh::capi::restructure_mesh(work, params, &on_failure);
  } catch (const asmesh::Error& e) {
    if (e.status() != ASM_E_NOT_CONVERGED) throw;
    rr = on_failure;  // the restructured (valid, not fully equilibrated) mesh is in work
    converged = false;
    std::ostringstream msg;
    asmesh::detail::append(msg, "asm_step: restructuring after the step to t = ", work.time,
                           " reached its pass cap (", e.what(),
                           "); the mesh is valid but not fully equilibrated");
    asmesh::log_message(ASM_LOG_WARNING, msg.str());
  }
  const double seconds_restructure = seconds_since(t0);
  asm_restructure_report c;
  std::memset(&c, 0, sizeof c);
  c.struct_size = sizeof c;
  asmesh::capi::fill_restructure_report(&c, rr);

  mesh = std::move(work);  // commit: no-throw from here
  tot.dt = o.dt;
  tot.steps += 1;
  tot.iterations += r.iterations;
  tot.residual = std::max(tot.residual, r.residual);
  tot.max_speed = r.max_speed;
  tot.added += c.nodes_added;
  tot.removed += c.nodes_removed;
  tot.flips += c.flips;
  tot.converged = tot.converged && converged;
  tot.seconds_velocity += r.seconds_velocity;
  tot.seconds_restructure += seconds_restructure;
}

void fill_step_report(asm_step_report* out, const asm_mesh& mesh, const Totals& t) {
  if (!out) return;
  asm_step_report full;
  std::memset(&full, 0, sizeof full);
  full.struct_size = out->struct_size;
  full.time = mesh.time;
  full.dt = t.dt;
  full.steps = t.steps;
  full.vertices = mesh.mesh.vertex_count();
  full.iterations = t.iterations;
  full.residual = t.residual;
  full.max_speed = t.max_speed;
  full.volume = mesh.mesh.volume(-1);
  full.nodes_added = t.added;
  full.nodes_removed = t.removed;
  full.flips = t.flips;
  full.restructure_converged = t.converged ? 1 : 0;
  full.seconds_velocity = t.seconds_velocity;
  full.seconds_restructure = t.seconds_restructure;
  std::memcpy(out, &full, std::min(out->struct_size, sizeof full));
}

void check_report(const asm_step_report* report) {
  if (report) asmesh::capi::check_struct_size(report->struct_size, "report");
}

void require_velocity(const asm_velocity* v) {
  require(v, "velocity");
  if (!v->source) fail(ASM_E_INVALID_ARGUMENT, "argument 'velocity' holds no source");
}

}  // namespace

extern "C" {

ASM_API asm_status asm_flow_gradient(double* out, int32_t flow) {
  return guarded("asm_flow_gradient", [&] {
    require(out, "out");
    asmesh::LinearFlow f;
    switch (flow) {
      case ASM_FLOW_NONE:
        break;
      case ASM_FLOW_SHEAR:
        f = asmesh::LinearFlow::shear();
        break;
      case ASM_FLOW_AXISYMMETRIC_STRAIN:
        f = asmesh::LinearFlow::axisymmetric_strain();
        break;
      case ASM_FLOW_PLANAR_EXTENSION:
        f = asmesh::LinearFlow::planar_extension();
        break;
      default:
        fail(ASM_E_INVALID_ARGUMENT, "flow = ", flow, " is not an ASM_FLOW_* value (0..3)");
    }
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) out[3 * i + j] = f.grad(i, j);
  });
}

ASM_API asm_status asm_velocity_create_linear(asm_velocity** out, const double* gradient,
                                              const double* u0) {
  return guarded("asm_velocity_create_linear", [&] {
    require(out, "out");
    *out = nullptr;
    require(gradient, "gradient");
    const Eigen::Vector3d u = u0 ? Eigen::Vector3d(u0[0], u0[1], u0[2]) : Eigen::Vector3d::Zero();
    auto v = std::make_unique<asm_velocity>();
    v->source = std::make_unique<asmesh::LinearVelocity>(gradient_from(gradient), u);
    *out = v.release();
  });
}

ASM_API asm_status asm_velocity_create_callback(asm_velocity** out, asm_velocity_fn fn,
                                                void* user_data) {
  return guarded("asm_velocity_create_callback", [&] {
    require(out, "out");
    *out = nullptr;
    if (!fn) fail(ASM_E_INVALID_ARGUMENT, "argument 'fn' is NULL");
    auto v = std::make_unique<asm_velocity>();
    v->source = std::make_unique<asmesh::CallbackVelocity>(fn, user_data);
    *out = v.release();
  });
}

ASM_API asm_status asm_velocity_create_drops(asm_velocity** out, const double* gradient,
                                             double capillary_number, double viscosity_ratio) {
  return guarded("asm_velocity_create_drops", [&] {
    require(out, "out");
    *out = nullptr;
    const Eigen::Matrix3d g = gradient ? gradient_from(gradient) : Eigen::Matrix3d::Zero();
    auto v = std::make_unique<asm_velocity>();
    v->source = std::make_unique<asmesh::DropsVelocity>(g, capillary_number, viscosity_ratio);
    *out = v.release();
  });
}

ASM_API void asm_velocity_destroy(asm_velocity* velocity) { delete velocity; }

ASM_API asm_status asm_mesh_time(double* out, const asm_mesh* mesh) {
  return guarded("asm_mesh_time", [&] {
    require(out, "out");
    require(mesh, "mesh");
    *out = mesh->time;
  });
}

ASM_API asm_status asm_mesh_set_time(asm_mesh* mesh, double time) {
  return guarded("asm_mesh_set_time", [&] {
    require(mesh, "mesh");
    if (!std::isfinite(time)) fail(ASM_E_INVALID_ARGUMENT, "time = ", time, " is not finite");
    mesh->time = time;
  });
}

ASM_API asm_status asm_mesh_velocities(double* out, size_t capacity, const asm_mesh* mesh,
                                       const asm_params* params, const asm_velocity* velocity) {
  return guarded("asm_mesh_velocities", [&] {
    require(out, "out");
    require(mesh, "mesh");
    require_velocity(velocity);
    const asmesh::SurfaceMesh& m = mesh->mesh;
    const size_t n = static_cast<size_t>(m.vertex_count());
    if (capacity < n)
      fail(ASM_E_INVALID_ARGUMENT, "capacity ", capacity, " is too small: ", n,
           " vertices are needed");
    const asmesh::StepOptions o = step_options(asmesh::capi::params_or_default(params));
    std::vector<double> u;
    asmesh::evaluate_velocity(m, *velocity->source, mesh->time, o, &mesh->warm_velocity, u);
    size_t i = 0;
    for (asmesh::index_t v = 0; v < m.vertex_slots(); ++v) {
      if (m.vertex_deleted(v)) continue;
      std::memcpy(out + 3 * i, u.data() + 3 * static_cast<size_t>(v), 3 * sizeof(double));
      ++i;
    }
  });
}

ASM_API asm_status asm_step(asm_mesh* mesh, const asm_params* params, const asm_velocity* velocity,
                            double dt, asm_step_report* report) {
  return guarded("asm_step", [&] {
    require(mesh, "mesh");
    require_velocity(velocity);
    check_report(report);
    if (!(dt >= 0.0) || !std::isfinite(dt))
      fail(ASM_E_INVALID_ARGUMENT, "dt = ", dt, " must be finite and >= 0 (0 = automatic)");
    Totals t;
    step_once(*mesh, asmesh::capi::params_or_default(params), *velocity->source, dt, nullptr, t);
    fill_step_report(report, *mesh, t);
  });
}

ASM_API asm_status asm_advance(asm_mesh* mesh, const asm_params* params,
                               const asm_velocity* velocity, double t_end, int64_t max_steps,
                               asm_step_report* report) {
  return guarded("asm_advance", [&] {
    require(mesh, "mesh");
    require_velocity(velocity);
    check_report(report);
    if (!std::isfinite(t_end)) fail(ASM_E_INVALID_ARGUMENT, "t_end = ", t_end, " is not finite");
    if (max_steps < 0) fail(ASM_E_INVALID_ARGUMENT, "max_steps = ", max_steps, " must be >= 0");
    const asmesh::Params& p = asmesh::capi::params_or_default(params);
    Totals t;
    try {
      while (mesh->time < t_end) {
        if (t.steps >= max_steps)
          fail(ASM_E_LIMIT, "max_steps = ", max_steps, " steps reached at t = ", mesh->time,
               ", before t_end = ", t_end);
        step_once(*mesh, p, *velocity->source, 0.0, &t_end, t);
      }
    } catch (...) {
      fill_step_report(report, *mesh, t);  // how far it got
      throw;
    }
    fill_step_report(report, *mesh, t);
  });
}

}  // extern "C"
