#include "remesh/features.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <utility>

#include "core/error.hpp"
#include "remesh/length_scale.hpp"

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
  // Sharp edges: both ends (whatever their fits say; the fits of a node on
  // a crease may look resolved where its ring is mostly on one side).
  for (index_t h = 0; h < 3 * m.face_slots(); ++h) {
    if (m.face_deleted(SurfaceMesh::face_of(h))) continue;
    const index_t a = m.from(h), b = m.to(h);
    if (a > b) continue;  // each edge once
    if (!sharp_between(m.face_area_vector(SurfaceMesh::face_of(h)),
                       m.face_area_vector(SurfaceMesh::face_of(m.opposite(h)))))
      continue;
    for (const index_t v : {a, b})
      if (!u.flag[v]) {
        u.flag[v] = 1;
        ++u.count;
      }
  }
  return u;
}

void refuse_unresolved_surfaces(const SurfaceMesh& mesh, const Unresolved& u,
                                const std::vector<index_t>& input_id) {
  const index_t ns = mesh.surface_count();
  std::vector<long> total(static_cast<std::size_t>(ns), 0), bad(static_cast<std::size_t>(ns), 0);
  std::vector<index_t> example(static_cast<std::size_t>(ns), kInvalid);
  for (index_t v = 0; v < mesh.vertex_slots(); ++v) {
    if (mesh.vertex_deleted(v)) continue;
    const std::size_t s = static_cast<std::size_t>(mesh.surface_of(v));
    ++total[s];
    if (u.flag[v]) {
      ++bad[s];
      if (example[s] == kInvalid) example[s] = v;
    }
  }
  for (std::size_t s = 0; s < total.size(); ++s)
    if (static_cast<double>(bad[s]) > kMaxUnresolved * static_cast<double>(total[s]))
      fail(ASM_E_INVALID_MESH, "restructuring this mesh failed: surface ", s, ": ", bad[s],
           " of its ", total[s], " nodes (input node ",
           input_id[static_cast<std::size_t>(example[s])],
           " among them) have edges longer than their fitted radius of curvature, fits turned "
           "against their triangles or sharp edges: that is not a smooth surface with sharp "
           "features but one too coarse for its own curvature; refine it; the mesh is "
           "unchanged");
}

std::vector<std::uint8_t> kept_band(const SurfaceMesh& mesh,
                                    const std::vector<std::uint8_t>& flag) {
  std::vector<std::uint8_t> band = flag;
  for (index_t v = 0; v < mesh.vertex_slots(); ++v)
    if (!mesh.vertex_deleted(v) && flag[v])
      mesh.for_each_outgoing(v, [&](index_t h) { band[mesh.to(h)] = 1; });
  return band;
}

void grade_from_kept(const SurfaceMesh& mesh, const std::vector<std::uint8_t>& band, double alpha,
                     std::vector<double>& L, std::vector<double>& rho0) {
  const index_t n = mesh.vertex_slots();
  const double slope = kKeptGrading / alpha;
  std::vector<double> bound(static_cast<std::size_t>(n), std::numeric_limits<double>::infinity());
  using Item = std::pair<double, index_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;  // Dijkstra
  for (index_t v = 0; v < n; ++v)
    if (!mesh.vertex_deleted(v) && band[v]) {
      bound[v] = L[v];
      queue.emplace(L[v], v);
    }
  while (!queue.empty()) {
    const double b = queue.top().first;
    const index_t v = queue.top().second;
    queue.pop();
    if (b > bound[v]) continue;
    mesh.for_each_outgoing(v, [&](index_t h) {
      const index_t w = mesh.to(h);
      const double c = b + slope * (mesh.position(w) - mesh.position(v)).norm();
      if (c < bound[w]) {
        bound[w] = c;
        queue.emplace(c, w);
      }
    });
  }
  for (index_t v = 0; v < n; ++v)
    if (!mesh.vertex_deleted(v) && bound[v] < L[v]) {
      L[v] = bound[v];
      rho0[v] = optimal_density(alpha, L[v]);  // eq. (14)
    }
}

}  // namespace asmesh
