#include "remesh/features.hpp"

#include <algorithm>
#include <cmath>

namespace asmesh {

namespace {

// A fitted normal more than 60 degrees off its star's area-weighted normal.
constexpr double kTurnedCos = 0.5;

}  // namespace

Unresolved unresolved_nodes(const FrozenSurface& frozen) {
  const SurfaceMesh& m = frozen.mesh();
  const VertexGeometry& g = frozen.geometry();
  const index_t n = m.vertex_slots();
  Unresolved u;
  u.flag.assign(static_cast<std::size_t>(n), 0);
  u.mean_edge.assign(static_cast<std::size_t>(n), 0.0);
  for (index_t v = 0; v < n; ++v) {
    if (m.vertex_deleted(v)) continue;
    double sum = 0;
    int k = 0;
    Vec3 area = Vec3::Zero();
    m.for_each_outgoing(v, [&](index_t h) {
      sum += (m.position(m.to(h)) - m.position(v)).norm();
      area += m.face_area_vector(SurfaceMesh::face_of(h));
      ++k;
    });
    if (k == 0) continue;
    const double h = sum / k;
    u.mean_edge[v] = h;
    const double kh = std::max(std::fabs(g.kmin[v]), std::fabs(g.kmax[v])) * h;
    const double a = area.norm();
    const bool turned = a > 0 && !(g.normal[v].dot(area) > kTurnedCos * a);
    if (kh > u.worst_kh) {
      u.worst_kh = kh;
      u.worst_node = v;
    }
    if (kh > 1 || turned || !std::isfinite(kh)) {
      u.flag[v] = 1;
      ++u.count;
    }
  }
  return u;
}

std::vector<std::uint8_t> kept_band(const SurfaceMesh& mesh,
                                    const std::vector<std::uint8_t>& flag) {
  std::vector<std::uint8_t> band = flag;
  for (index_t v = 0; v < mesh.vertex_slots(); ++v)
    if (!mesh.vertex_deleted(v) && flag[v])
      mesh.for_each_outgoing(v, [&](index_t h) { band[mesh.to(h)] = 1; });
  return band;
}

}  // namespace asmesh
