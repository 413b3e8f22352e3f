// Per-vertex paraboloid fits over a SurfaceMesh (see vertex_geometry.hpp).
#include "geometry/vertex_geometry.hpp"

#include <algorithm>

#include "core/parallel.hpp"

namespace asmesh {

namespace {

// Preference among outcomes: a converged fit, then a finite unconverged
// one, then the failures.
int rank(FitStatus s) {
  switch (s) {
    case FitStatus::kOk:
      return 0;
    case FitStatus::kNotConverged:
      return 1;
    default:
      return 2;
  }
}

FitResult placeholder() {
  // Zero guess: fit_paraboloid returns kInvalidInput with finite defaults.
  return fit_paraboloid(Vec3::Zero(), nullptr, 0, Vec3::Zero());
}

}  // namespace

Vec3 area_weighted_normal(const SurfaceMesh& mesh, index_t v) {
  Vec3 sum = Vec3::Zero();
  if (mesh.vertex_deleted(v)) return sum;
  mesh.for_each_outgoing(v,
                         [&](index_t h) { sum += mesh.face_area_vector(SurfaceMesh::face_of(h)); });
  return sum;
}

namespace {

// Appends to ids, which holds v's first ring, the second ring: the
// neighbours of the first ring that are neither v nor listed already (in
// the order met).
void append_second_ring(const SurfaceMesh& mesh, index_t v, std::vector<index_t>& ids) {
  const std::size_t n1 = ids.size();
  for (std::size_t i = 0; i < n1; ++i)
    mesh.for_each_outgoing(ids[i], [&](index_t h) {
      const index_t w = mesh.to(h);
      if (w != v && std::find(ids.begin(), ids.end(), w) == ids.end()) ids.push_back(w);
    });
}

// ids = v's first ring, and with `two` its second ring after it.
void ring_ids(const SurfaceMesh& mesh, index_t v, bool two, std::vector<index_t>& ids) {
  ids.clear();
  mesh.for_each_outgoing(v, [&](index_t h) { ids.push_back(mesh.to(h)); });
  if (two) append_second_ring(mesh, v, ids);
}

}  // namespace

FitResult fit_vertex(const SurfaceMesh& mesh, index_t v, const GeometryOptions& options,
                     FitWorkspace& work, int* rings_used) {
  if (rings_used) *rings_used = 0;
  if (v < 0 || v >= mesh.vertex_slots() || mesh.vertex_deleted(v)) return placeholder();

  const Vec3& x0 = mesh.position(v);
  const Vec3 guess = area_weighted_normal(mesh, v);
  work.ids.clear();
  work.points.clear();
  mesh.for_each_outgoing(v, [&](index_t h) {
    work.ids.push_back(mesh.to(h));
    work.points.push_back(mesh.position(mesh.to(h)));
  });
  const int n1 = static_cast<int>(work.points.size());

  // One ring: the paper's representation (it requires Nc >= 5, A.1.2).
  FitResult one;
  // The quadric term needs points at two distances (parabolic_fit.hpp).
  const bool tried_one = !options.always_two_rings && !options.fit.quadric && n1 >= 5;
  if (tried_one) {
    one = fit_paraboloid(x0, work.points.data(), n1, guess, options.fit);
    if (one.ok()) {
      if (rings_used) *rings_used = 1;
      return one;
    }
  }

  // First and second rings: more points where the one ring has too few or
  // does not determine the paraboloid (a conic through the node).
  append_second_ring(mesh, v, work.ids);
  for (std::size_t i = static_cast<std::size_t>(n1); i < work.ids.size(); ++i)
    work.points.push_back(mesh.position(work.ids[i]));
  FitResult two = fit_paraboloid(x0, work.points.data(), static_cast<int>(work.points.size()),
                                 guess, options.fit);
  if (options.fit.quadric && n1 >= 5) {
    // The quadric fit stands where it agrees with the paper's one-ring
    // paraboloid to within what the paraboloid's own error allows (normals
    // 0.1 rad, principal curvatures 20 % of the largest): on a resolved
    // smooth surface they differ by O(h^2), on scrambled or under-resolved
    // rings (remesh_repair_test) they need not. Else the one ring.
    FitOptions plain = options.fit;
    plain.quadric = false;
    one = fit_paraboloid(x0, work.points.data(), n1, guess, plain);
    const double kscale = std::max(std::abs(one.kmin), std::abs(one.kmax));
    const bool agree = two.quadric && two.ok() && one.ok() &&
                       two.normal.dot(one.normal) > std::cos(0.02) &&
                       std::abs(two.kmin - one.kmin) <= 0.05 * kscale &&
                       std::abs(two.kmax - one.kmax) <= 0.05 * kscale;
    if (!agree && rank(one.status) <= rank(two.status)) {
      if (rings_used) *rings_used = 1;
      return one;
    }
  }
  if (!tried_one || rank(two.status) < rank(one.status)) {
    if (rings_used) *rings_used = 2;
    return two;
  }
  if (rings_used) *rings_used = 1;
  return one;
}

void add_cubic_terms(const SurfaceMesh& mesh, VertexGeometry& g, bool set_normal) {
  const index_t n = mesh.vertex_slots();
  // The neighbours' normals are read from g; updated ones go to a copy.
  std::vector<Vec3> normal(g.normal);
  ParallelErrors errors;
#pragma omp parallel
  {
    std::vector<index_t> ids;
    std::vector<Vec3> pts, nrm;
#pragma omp for schedule(static)
    for (index_t v = 0; v < n; ++v) {
      errors.run([&] {
        if (mesh.vertex_deleted(v) || g.status[v] != FitStatus::kOk) return;
        // The points of the fit (one ring, or two), with their normals.
        ring_ids(mesh, v, g.rings[v] == 2, ids);
        pts.clear();
        nrm.clear();
        for (index_t w : ids) {
          pts.push_back(mesh.position(w));
          nrm.push_back(g.normal[w]);
        }
        if (add_cubic_terms(g.fit[v], pts.data(), nrm.data(), static_cast<int>(pts.size())) &&
            set_normal) {
          const LocalFit& f = g.fit[v];
          normal[v] = (f.n - f.d * f.t1 - f.e * f.t2).normalized();
        }
      });
    }
  }
  errors.rethrow();
  if (set_normal) g.normal = std::move(normal);
}

std::vector<Vec3> two_ring_cubic_normals(const SurfaceMesh& mesh, const VertexGeometry& g) {
  const index_t n = mesh.vertex_slots();
  std::vector<Vec3> normal(g.normal);
  ParallelErrors errors;
#pragma omp parallel
  {
    std::vector<index_t> ids;
    std::vector<Vec3> pts;
#pragma omp for schedule(static)
    for (index_t v = 0; v < n; ++v) {
      errors.run([&] {
        if (mesh.vertex_deleted(v) || g.status[v] != FitStatus::kOk) return;
        ring_ids(mesh, v, true, ids);
        pts.clear();
        for (index_t w : ids) pts.push_back(mesh.position(w));
        cubic_graph_normal(g.fit[v], pts.data(), static_cast<int>(pts.size()), normal[v]);
      });
    }
  }
  errors.rethrow();
  return normal;
}

VertexGeometry compute_vertex_geometry(const SurfaceMesh& mesh, const GeometryOptions& options) {
  const index_t n = mesh.vertex_slots();
  VertexGeometry g;
  g.normal.resize(n);
  g.kmin.resize(n);
  g.kmax.resize(n);
  g.dir_min.resize(n);
  g.dir_max.resize(n);
  g.fit.resize(n);
  g.status.resize(n);
  g.ok.resize(n);
  g.rings.resize(n);
  g.iterations.resize(n);

  // No exception may leave an OpenMP region (core/parallel.hpp); the only
  // possible one here is bad_alloc from a workspace, carried out and rethrown.
  ParallelErrors errors;
#pragma omp parallel
  {
    FitWorkspace work;
    errors.run([&] {
      work.ids.reserve(64);
      work.points.reserve(64);
    });
#pragma omp for schedule(static)
    for (index_t v = 0; v < n; ++v) {
      errors.run([&] {
        int rings = 0;
        const FitResult r = fit_vertex(mesh, v, options, work, &rings);
        g.normal[v] = r.normal;
        g.kmin[v] = r.kmin;
        g.kmax[v] = r.kmax;
        g.dir_min[v] = r.dir_min;
        g.dir_max[v] = r.dir_max;
        g.fit[v] = r.fit;
        g.status[v] = r.status;
        g.ok[v] = r.ok() ? 1 : 0;
        g.rings[v] = static_cast<std::uint8_t>(rings);
        g.iterations[v] = static_cast<std::uint8_t>(std::min(r.iterations, 255));
      });
    }
  }
  errors.rethrow();
  if (options.cubic) add_cubic_terms(mesh, g, options.cubic_normal);
  return g;
}

}  // namespace asmesh
