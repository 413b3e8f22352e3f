#include "remesh/quality.hpp"

#include <algorithm>
#include <cmath>

#include "remesh/frozen_surface.hpp"
#include "remesh/relax.hpp"

namespace asmesh {

MeshQuality measure_quality(const SurfaceMesh& m, const Targets& t,
                            const std::vector<double>& rho0) {
  MeshQuality q;
  q.vertices = m.vertex_count();
  q.triangles = m.face_count();
  std::vector<double> r;
  r.reserve(static_cast<std::size_t>(3 * m.face_count() / 2));
  for (index_t h = 0; h < 3 * m.face_slots(); ++h) {
    if (m.face_deleted(SurfaceMesh::face_of(h)) || m.from(h) > m.to(h)) continue;
    r.push_back((m.position(m.to(h)) - m.position(m.from(h))).norm() / t.edge(m.from(h), m.to(h)));
  }
  q.edges = static_cast<long>(r.size());
  if (!r.empty()) {
    q.edge_ratio_min = *std::min_element(r.begin(), r.end());
    q.edge_ratio_max = *std::max_element(r.begin(), r.end());
    for (double x : r) q.edge_ratio_mean += x;
    q.edge_ratio_mean /= static_cast<double>(r.size());
    for (double x : r) q.edge_ratio_std += (x - q.edge_ratio_mean) * (x - q.edge_ratio_mean);
    q.edge_ratio_std = std::sqrt(q.edge_ratio_std / static_cast<double>(r.size()));
  }
  long good = 0;
  for (index_t v = 0; v < m.vertex_slots(); ++v) {
    if (m.vertex_deleted(v)) continue;
    const int nc = m.valence(v);
    if (nc >= static_cast<int>(q.valence.size()))
      q.valence.resize(static_cast<std::size_t>(nc) + 1, 0);
    ++q.valence[static_cast<std::size_t>(nc)];
    good += nc >= 5 && nc <= 7;
    q.max_valence = std::max(q.max_valence, nc);
  }
  if (q.vertices > 0) q.frac_valence_5_7 = static_cast<double>(good) / q.vertices;
  for (index_t f = 0; f < m.face_slots(); ++f) {
    if (m.face_deleted(f)) continue;
    for (int k = 0; k < 3; ++k) {
      const Vec3& a = m.position(m.corner(f, k));
      const Vec3 u = m.position(m.corner(f, (k + 1) % 3)) - a;
      const Vec3 w = m.position(m.corner(f, (k + 2) % 3)) - a;
      const double deg = std::atan2(u.cross(w).norm(), u.dot(w)) * 180.0 / M_PI;
      q.min_angle_deg = std::min(q.min_angle_deg, deg);
      q.max_angle_deg = std::max(q.max_angle_deg, deg);
    }
  }
  q.energy = mesh_energy(m, t).energy;
  q.target_nodes = integrate_density(m, rho0);
  return q;
}

MeshQuality measure_quality(const SurfaceMesh& mesh, const LengthScaleOptions& options) {
  const FrozenSurface frozen(mesh);
  const LengthScale ls = compute_length_scale(frozen, options);
  Targets t;
  compute_targets(mesh, ls.rho0, t);
  return measure_quality(mesh, t, ls.rho0);
}

}  // namespace asmesh
