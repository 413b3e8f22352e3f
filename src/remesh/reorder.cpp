#include "remesh/reorder.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <numeric>

namespace asmesh {

namespace {

// The 21 low bits of x spread to every third bit.
std::uint64_t spread(std::uint64_t x) {
  x &= 0x1fffff;
  x = (x | x << 32) & 0x1f00000000ffffULL;
  x = (x | x << 16) & 0x1f0000ff0000ffULL;
  x = (x | x << 8) & 0x100f00f00f00f00fULL;
  x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
  x = (x | x << 2) & 0x1249249249249249ULL;
  return x;
}

// What SurfaceMesh::from_data() would refuse in a mesh whose connectivity
// is valid (the renumbering was built from such arrays before, and skipped
// where they were refused): a non-finite position, a triangle of zero area
// by its test, a surface of no positive volume.
bool acceptable(const SurfaceMesh& m) {
  for (index_t v = 0; v < m.vertex_slots(); ++v)
    if (!m.position(v).allFinite()) return false;
  for (index_t f = 0; f < m.face_slots(); ++f)
    if (m.face_degenerate(f)) return false;
  for (const double vol : m.volumes())
    if (!(vol > 0.0)) return false;
  return true;
}

}  // namespace

std::vector<index_t> reorder_spatially(SurfaceMesh& mesh) {
  const index_t slots = mesh.vertex_slots();
  std::vector<index_t> live;
  live.reserve(static_cast<std::size_t>(mesh.vertex_count()));
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (index_t v = 0; v < slots; ++v)
    if (!mesh.vertex_deleted(v)) {
      live.push_back(v);
      lo = lo.cwiseMin(mesh.position(v));
      hi = hi.cwiseMax(mesh.position(v));
    }
  const double ext = std::max((hi - lo).maxCoeff(), 1e-300);
  // Surface by surface (then along the curve): SurfaceMesh numbers its
  // surfaces by their lowest vertex index, so keeping each surface's nodes
  // in one block, in the order of the surface ids, keeps every surface's id.
  const std::vector<index_t>& surface = mesh.surface_ids();
  std::vector<std::pair<std::pair<index_t, std::uint64_t>, index_t>> key(live.size());
  for (std::size_t i = 0; i < live.size(); ++i) {
    const Vec3 q = (mesh.position(live[i]) - lo) / ext * 2097151.0;
    key[i] = {{surface[static_cast<std::size_t>(live[i])],
               spread(static_cast<std::uint64_t>(q.x())) |
                   spread(static_cast<std::uint64_t>(q.y())) << 1 |
                   spread(static_cast<std::uint64_t>(q.z())) << 2},
              live[i]};
  }
  std::sort(key.begin(), key.end());
  std::vector<index_t> map(static_cast<std::size_t>(slots), kInvalid);
  bool identity = mesh.is_compact();
  for (std::size_t i = 0; i < key.size(); ++i) {
    map[key[i].second] = static_cast<index_t>(i);
    identity = identity && key[i].second == static_cast<index_t>(i);
  }
  if (identity) return map;  // already in order: nothing to rebuild

  // Faces by their smallest new corner (then the others), each rotated to
  // start there: the faces of a node lie near it in memory too. (No two
  // faces have the same corners: the order is total.)
  struct Face {
    std::array<index_t, 3> t;
    index_t f;
    int rotation;
  };
  std::vector<Face> tris;
  tris.reserve(static_cast<std::size_t>(mesh.face_count()));
  for (index_t f = 0; f < mesh.face_slots(); ++f) {
    if (mesh.face_deleted(f)) continue;
    std::array<index_t, 3> t = {map[mesh.corner(f, 0)], map[mesh.corner(f, 1)],
                                map[mesh.corner(f, 2)]};
    const int k = static_cast<int>(std::min_element(t.begin(), t.end()) - t.begin());
    std::rotate(t.begin(), t.begin() + k, t.end());
    tris.push_back({t, f, k});
  }
  std::sort(tris.begin(), tris.end(), [](const Face& a, const Face& b) { return a.t < b.t; });
  std::vector<std::pair<index_t, int>> faces(tris.size());
  for (std::size_t j = 0; j < tris.size(); ++j) faces[j] = {tris[j].f, tris[j].rotation};
  SurfaceMesh renumbered = mesh.renumbered(map, faces);
  if (!acceptable(renumbered)) return {};  // (transiently degenerate: left as it is)
  mesh = std::move(renumbered);
  return map;
}

}  // namespace asmesh
