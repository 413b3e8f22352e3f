// Heun time stepping of eq. (15) with the fold check (see time_step.hpp).
#include "evolve/time_step.hpp"

#include <omp.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "core/error.hpp"

namespace asmesh {

namespace {

// Caps the OpenMP team size for one call and restores the caller's setting
// (0 = leave the host's setting alone).
class ThreadCap {
 public:
  explicit ThreadCap(int cap) : old_(omp_get_max_threads()), set_(cap > 0) {
    if (set_) omp_set_num_threads(cap);
  }
  ~ThreadCap() {
    if (set_) omp_set_num_threads(old_);
  }
  ThreadCap(const ThreadCap&) = delete;
  ThreadCap& operator=(const ThreadCap&) = delete;

 private:
  int old_;
  bool set_;
};

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

struct Stage {
  std::vector<double> u;  // full velocity, 3 per slot
  std::vector<double> v;  // what moves the nodes: u or n (n . u)
  VelocityStats stats;
  double max_speed = 0.0;
};

// Evaluates the source on `mesh` and forms the node velocity of the stage.
Stage evaluate_stage(const SurfaceMesh& mesh, const VelocitySource& source, double time,
                     const StepOptions& o, const std::vector<double>* warm, const char* stage) {
  Stage s;
  GeometryCache geometry(mesh);
  VelocityRequest req;
  req.time = time;
  req.bem_tolerance = o.bem_tolerance;
  req.bem_max_iterations = o.bem_max_iterations;
  req.warm = warm;
  s.stats = source.evaluate(mesh, req, geometry, s.u);
  for (index_t v = 0; v < mesh.vertex_slots(); ++v) {
    if (mesh.vertex_deleted(v)) continue;
    const Vec3 u(s.u[3 * v], s.u[3 * v + 1], s.u[3 * v + 2]);
    if (!u.allFinite())
      fail(ASM_E_INVALID_MESH, stage, ": the velocity at vertex ", v, " is not finite (", u.x(),
           ", ", u.y(), ", ", u.z(), ")");
    s.max_speed = std::max(s.max_speed, u.norm());
  }
  if (!o.normal_velocity) {
    s.v = s.u;
    return s;
  }
  // The projection's normal is the two-ring cubic one (third order; the
  // paraboloid's second-order error times the tangential speed would move
  // the surface: docs/evolve.md, "Normal velocity"). It changes the net flux
  // of n . u by sum w (n' - n) . u, which the drop source had zeroed with the
  // paraboloid normals (its flux correction): that difference is removed per
  // surface as a uniform normal speed (w: the node's area weight).
  const VertexGeometry& g = geometry.checked();
  const std::vector<Vec3> normal = two_ring_cubic_normals(mesh, g);
  std::vector<double> flux(static_cast<std::size_t>(mesh.surface_count()), 0.0),
      weight(flux.size(), 0.0);
  for (index_t v = 0; v < mesh.vertex_slots(); ++v) {
    if (mesh.vertex_deleted(v)) continue;
    const Vec3 u(s.u[3 * v], s.u[3 * v + 1], s.u[3 * v + 2]);
    const double w = area_weighted_normal(mesh, v).norm();
    const auto surface = static_cast<std::size_t>(mesh.surface_of(v));
    flux[surface] += w * (normal[v] - g.normal[v]).dot(u);
    weight[surface] += w;
  }
  s.v.assign(s.u.size(), 0.0);
  for (index_t v = 0; v < mesh.vertex_slots(); ++v) {
    if (mesh.vertex_deleted(v)) continue;
    const Vec3 u(s.u[3 * v], s.u[3 * v + 1], s.u[3 * v + 2]);
    const auto surface = static_cast<std::size_t>(mesh.surface_of(v));
    const double mean = weight[surface] > 0.0 ? flux[surface] / weight[surface] : 0.0;
    const Vec3 w = normal[v] * (normal[v].dot(u) - mean);
    for (int a = 0; a < 3; ++a) s.v[3 * v + a] = w[a];
  }
  return s;
}

// x0 + dt * sum_k c_k v_k, per live slot (deleted slots keep x0).
std::vector<Vec3> advance(const SurfaceMesh& mesh, double dt, const std::vector<double>& va,
                          double ca, const std::vector<double>* vb, double cb) {
  std::vector<Vec3> x = mesh.positions();
  for (index_t v = 0; v < mesh.vertex_slots(); ++v) {
    if (mesh.vertex_deleted(v)) continue;
    for (int a = 0; a < 3; ++a) {
      double d = ca * va[3 * v + a];
      if (vb) d += cb * (*vb)[3 * v + a];
      x[v][a] += dt * d;
    }
  }
  return x;
}

// The fold check of a stage: every triangle keeps its orientation within 90
// degrees of the start of the step and a non-zero area, and every surface a
// positive volume. Throws Error(ASM_E_INVALID_MESH) naming the first failure.
void check_stage(const SurfaceMesh& mesh, const std::vector<Vec3>& x, double dt,
                 const char* stage) {
  const auto area_vector = [](const Vec3& a, const Vec3& b, const Vec3& c) {
    return Vec3((b - a).cross(c - a));
  };
  for (index_t v = 0; v < mesh.vertex_slots(); ++v)
    if (!mesh.vertex_deleted(v) && !x[v].allFinite())
      fail(ASM_E_INVALID_MESH, "the step dt = ", dt, " moves vertex ", v, " to a non-finite ",
           "position in the ", stage, "; take a smaller dt");
  std::vector<double> volume(static_cast<std::size_t>(mesh.surface_count()), 0.0);
  for (index_t f = 0; f < mesh.face_slots(); ++f) {
    if (mesh.face_deleted(f)) continue;
    const index_t i = mesh.corner(f, 0), j = mesh.corner(f, 1), k = mesh.corner(f, 2);
    const Vec3 before = mesh.face_area_vector(f);
    const Vec3 after = area_vector(x[i], x[j], x[k]);
    const double lmax2 = std::max(
        {(x[j] - x[i]).squaredNorm(), (x[k] - x[j]).squaredNorm(), (x[i] - x[k]).squaredNorm()});
    const double cosine = before.dot(after) / (before.norm() * after.norm());
    if (!(after.norm() > 1e-14 * lmax2) || !(cosine > 0.0)) {
      const double deg = std::acos(std::clamp(cosine, -1.0, 1.0)) * 180.0 / M_PI;
      if (!(after.norm() > 1e-14 * lmax2))
        fail(ASM_E_INVALID_MESH, "the step dt = ", dt, " collapses triangle ", f, " (vertices ", i,
             ", ", j, ", ", k, ") in the ", stage, ": take a smaller dt");
      fail(ASM_E_INVALID_MESH, "the step dt = ", dt, " folds triangle ", f, " (vertices ", i, ", ",
           j, ", ", k, "): its normal turns by ", std::round(deg), " degrees in the ", stage,
           "; take a smaller dt");
    }
    volume[static_cast<std::size_t>(mesh.surface_of(i))] += x[i].dot(x[j].cross(x[k])) / 6.0;
  }
  for (std::size_t s = 0; s < volume.size(); ++s)
    if (!(volume[s] > 0.0))
      fail(ASM_E_INVALID_MESH, "the step dt = ", dt, " gives surface ", s, " the volume ",
           volume[s], " in the ", stage, ": the surface inverts; take a smaller dt");
}

void check_options(const StepOptions& o) {
  if (!(o.dt > 0.0) || !std::isfinite(o.dt))
    fail(ASM_E_INVALID_ARGUMENT, "dt = ", o.dt, " must be finite and > 0");
  if (!(o.bem_tolerance > 0.0 && o.bem_tolerance < 1.0))
    fail(ASM_E_INVALID_ARGUMENT, "bem_tolerance = ", o.bem_tolerance, " must lie in (0, 1)");
  if (o.bem_max_iterations < 1)
    fail(ASM_E_INVALID_ARGUMENT, "bem_max_iterations = ", o.bem_max_iterations, " must be >= 1");
}

}  // namespace

double shortest_edge(const SurfaceMesh& mesh) {
  double l2 = std::numeric_limits<double>::infinity();
  for (index_t f = 0; f < mesh.face_slots(); ++f) {
    if (mesh.face_deleted(f)) continue;
    for (int k = 0; k < 3; ++k) {
      const index_t h = SurfaceMesh::halfedge(f, k);
      l2 = std::min(l2, (mesh.position(mesh.to(h)) - mesh.position(mesh.from(h))).squaredNorm());
    }
  }
  return std::sqrt(l2);
}

double automatic_time_step(const SurfaceMesh& mesh, double factor) {
  if (!(factor > 0.0) || !std::isfinite(factor))
    fail(ASM_E_INVALID_ARGUMENT, "time step factor = ", factor, " must be finite and > 0");
  return factor * shortest_edge(mesh);
}

StepResult heun_step(SurfaceMesh& mesh, const VelocitySource& source, double time,
                     const StepOptions& options, std::vector<double>* warm) {
  check_options(options);
  if (!std::isfinite(time)) fail(ASM_E_INVALID_ARGUMENT, "time = ", time, " is not finite");
  const double dt = options.dt;
  ThreadCap threads(options.max_threads);
  StepResult r;
  r.dt = dt;

  // Stage 1 at (x0, t).
  auto t0 = std::chrono::steady_clock::now();
  const Stage s0 = evaluate_stage(mesh, source, time, options, warm, "first stage");
  r.seconds_velocity += seconds_since(t0);
  SurfaceMesh predicted = mesh;
  {
    std::vector<Vec3> x1 = advance(mesh, dt, s0.v, 1.0, nullptr, 0.0);
    check_stage(mesh, x1, dt, "first stage");
    predicted.positions() = std::move(x1);
  }

  // Stage 2 at (x1, t + dt), warm-started from the first stage.
  t0 = std::chrono::steady_clock::now();
  Stage s1 = evaluate_stage(predicted, source, time + dt, options, &s0.u, "second stage");
  r.seconds_velocity += seconds_since(t0);
  std::vector<Vec3> x2 = advance(mesh, dt, s0.v, 0.5, &s1.v, 0.5);
  check_stage(mesh, x2, dt, "second stage");

  r.iterations = static_cast<long>(s0.stats.iterations) + s1.stats.iterations;
  r.residual = std::max(s0.stats.residual, s1.stats.residual);
  r.max_speed = std::max(s0.max_speed, s1.max_speed);
  // Commit (no-throw from here).
  mesh.positions().swap(x2);
  if (warm) warm->swap(s1.u);
  return r;
}

VelocityStats evaluate_velocity(const SurfaceMesh& mesh, const VelocitySource& source, double time,
                                const StepOptions& options, const std::vector<double>* warm,
                                std::vector<double>& u) {
  if (!(options.bem_tolerance > 0.0 && options.bem_tolerance < 1.0))
    fail(ASM_E_INVALID_ARGUMENT, "bem_tolerance = ", options.bem_tolerance, " must lie in (0, 1)");
  if (options.bem_max_iterations < 1)
    fail(ASM_E_INVALID_ARGUMENT, "bem_max_iterations = ", options.bem_max_iterations,
         " must be >= 1");
  ThreadCap threads(options.max_threads);
  GeometryCache geometry(mesh);
  VelocityRequest req;
  req.time = time;
  req.bem_tolerance = options.bem_tolerance;
  req.bem_max_iterations = options.bem_max_iterations;
  req.warm = warm;
  std::vector<double> w;
  const VelocityStats s = source.evaluate(mesh, req, geometry, w);
  u.swap(w);
  return s;
}

}  // namespace asmesh
