#include "bem/surface_data.hpp"

#include <cmath>

#include "core/error.hpp"

namespace asmesh {

void BemSurfaceData::resize(std::size_t n) {
  for (std::vector<double>* a : {&x, &y, &z, &nx, &ny, &nz, &w, &kappa}) a->resize(n);
  surface.resize(n);
  vertex.resize(n, -1);
}

void BemSurfaceData::index_surfaces() {
  const std::size_t n = size();
  for (const std::vector<double>* a : {&y, &z, &nx, &ny, &nz, &w, &kappa})
    if (a->size() != n)
      fail(ASM_E_INVALID_ARGUMENT, "BemSurfaceData: an array has ", a->size(), " entries, x has ",
           n);
  if (surface.size() != n || vertex.size() != n)
    fail(ASM_E_INVALID_ARGUMENT, "BemSurfaceData: surface/vertex arrays have ", surface.size(), "/",
         vertex.size(), " entries, x has ", n);
  surface_begin.clear();
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0 && surface[i] == surface[i - 1]) continue;
    const std::int32_t expected = static_cast<std::int32_t>(surface_begin.size());
    if (surface[i] != expected)
      fail(ASM_E_INVALID_ARGUMENT, "BemSurfaceData: node ", i, " starts surface ", surface[i],
           ", expected ", expected, " (surfaces must be numbered 0, 1, ... in node order)");
    surface_begin.push_back(static_cast<std::int32_t>(i));
  }
  surface_begin.push_back(static_cast<std::int32_t>(n));
}

namespace {

// Third of the adjacent triangle areas per vertex slot (trapezoid rule on
// the nodes, Sec. 4.1.1).
std::vector<double> third_areas(const SurfaceMesh& mesh) {
  std::vector<double> a(static_cast<std::size_t>(mesh.vertex_slots()), 0.0);
  for (index_t f = 0; f < mesh.face_slots(); ++f) {
    if (mesh.face_deleted(f)) continue;
    const double t = mesh.face_area(f) / 3.0;
    for (int k = 0; k < 3; ++k) a[static_cast<std::size_t>(mesh.corner(f, k))] += t;
  }
  return a;
}

}  // namespace

std::vector<double> estimate_surface_areas(const SurfaceMesh& mesh, const double* kappa) {
  std::vector<double> area(static_cast<std::size_t>(mesh.surface_count()), 0.0);
  for (index_t f = 0; f < mesh.face_slots(); ++f) {
    if (mesh.face_deleted(f)) continue;
    const index_t a = mesh.corner(f, 0), b = mesh.corner(f, 1), c = mesh.corner(f, 2);
    const Vec3& pa = mesh.position(a);
    const Vec3& pb = mesh.position(b);
    const Vec3& pc = mesh.position(c);
    const double l1 = (pb - pa).squaredNorm(), l2 = (pc - pb).squaredNorm(),
                 l3 = (pa - pc).squaredNorm();
    const double t = mesh.face_area(f);
    // Circumradius^2 = l1 l2 l3 / (4 |T|)^2.
    const double rc2 = l1 * l2 * l3 / (16.0 * t * t);
    const double h = (kappa[a] + kappa[b] + kappa[c]) / 6.0;  // mean curvature H
    area[static_cast<std::size_t>(mesh.surface_of(a))] +=
        t * (1.0 + h * h * ((l1 + l2 + l3) / 8.0 - 0.5 * rc2));
  }
  return area;
}

BemSurfaceData make_bem_surface_data(const SurfaceMesh& mesh, const double* normals,
                                     const double* kappa, const BemDataOptions& options) {
  const index_t slots = mesh.vertex_slots();
  for (index_t v = 0; v < slots; ++v) {
    if (mesh.vertex_deleted(v)) continue;
    const double* n = normals + 3 * static_cast<std::size_t>(v);
    const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (!(std::abs(len - 1.0) < 1e-6))
      fail(ASM_E_INVALID_ARGUMENT, "the normal of vertex ", v, " (", n[0], ", ", n[1], ", ", n[2],
           ") is not a finite unit vector");
    if (!std::isfinite(kappa[v]))
      fail(ASM_E_INVALID_ARGUMENT, "the curvature of vertex ", v, " is ", kappa[v]);
  }
  std::vector<double> third = third_areas(mesh);
  const int ns = mesh.surface_count();
  std::vector<double> scale(static_cast<std::size_t>(ns), 1.0);
  if (options.weights == BemWeightRule::kRescaled) {
    std::vector<double> flat(static_cast<std::size_t>(ns), 0.0);
    for (index_t v = 0; v < slots; ++v)
      if (!mesh.vertex_deleted(v)) flat[static_cast<std::size_t>(mesh.surface_of(v))] += third[v];
    std::vector<double> better = estimate_surface_areas(mesh, kappa);
    for (int s = 0; s < ns; ++s) {
      const std::size_t k = static_cast<std::size_t>(s);
      if (k < options.surface_area.size() && options.surface_area[k] > 0.0)
        better[k] = options.surface_area[k];
      scale[k] = better[k] / flat[k];
    }
  }

  // Counting sort of the live vertices by surface: nodes of a surface keep
  // their vertex order, surfaces follow in id order.
  std::vector<std::int32_t> begin(static_cast<std::size_t>(ns) + 1, 0);
  for (index_t v = 0; v < slots; ++v)
    if (!mesh.vertex_deleted(v)) ++begin[static_cast<std::size_t>(mesh.surface_of(v)) + 1];
  for (int s = 0; s < ns; ++s) begin[s + 1] += begin[s];
  BemSurfaceData d;
  d.resize(static_cast<std::size_t>(begin[ns]));
  std::vector<std::int32_t> next(begin.begin(), begin.end() - 1);
  for (index_t v = 0; v < slots; ++v) {
    if (mesh.vertex_deleted(v)) continue;
    const index_t s = mesh.surface_of(v);
    const std::size_t i = static_cast<std::size_t>(next[s]++);
    const Vec3& p = mesh.position(v);
    d.x[i] = p.x();
    d.y[i] = p.y();
    d.z[i] = p.z();
    const std::size_t k = 3 * static_cast<std::size_t>(v);
    d.nx[i] = normals[k];
    d.ny[i] = normals[k + 1];
    d.nz[i] = normals[k + 2];
    d.w[i] = third[v] * scale[s];
    d.kappa[i] = kappa[v];
    d.surface[i] = s;
    d.vertex[i] = v;
  }
  d.surface_begin = std::move(begin);
  return d;
}

void scatter_to_vertices(const BemSurfaceData& data, const NodeVectors& u, double* xyz) {
  for (std::size_t i = 0; i < data.size(); ++i) {
    if (data.vertex[i] < 0) continue;
    const std::size_t k = 3 * static_cast<std::size_t>(data.vertex[i]);
    xyz[k] = u.x[i];
    xyz[k + 1] = u.y[i];
    xyz[k + 2] = u.z[i];
  }
}

NodeVectors gather_from_vertices(const BemSurfaceData& data, const double* xyz) {
  NodeVectors u(data.size());
  for (std::size_t i = 0; i < data.size(); ++i) {
    if (data.vertex[i] < 0) continue;
    const std::size_t k = 3 * static_cast<std::size_t>(data.vertex[i]);
    u.x[i] = xyz[k];
    u.y[i] = xyz[k + 1];
    u.z[i] = xyz[k + 2];
  }
  return u;
}

}  // namespace asmesh
