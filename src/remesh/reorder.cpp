#include "remesh/reorder.hpp"

#include <algorithm>
#include <cstdint>
#include <numeric>

#include "core/error.hpp"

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

  MeshData d;
  d.xyz.resize(3 * key.size());
  for (std::size_t i = 0; i < key.size(); ++i)
    for (int c = 0; c < 3; ++c) d.xyz[3 * i + c] = mesh.position(key[i].second)[c];
  // Faces by their smallest new corner (then the others), each rotated to
  // start there: the faces of a node lie near it in memory too.
  std::vector<std::array<index_t, 3>> tris;
  tris.reserve(static_cast<std::size_t>(mesh.face_count()));
  for (index_t f = 0; f < mesh.face_slots(); ++f) {
    if (mesh.face_deleted(f)) continue;
    std::array<index_t, 3> t = {map[mesh.corner(f, 0)], map[mesh.corner(f, 1)],
                                map[mesh.corner(f, 2)]};
    const int k = static_cast<int>(std::min_element(t.begin(), t.end()) - t.begin());
    std::rotate(t.begin(), t.begin() + k, t.end());
    tris.push_back(t);
  }
  std::sort(tris.begin(), tris.end());
  d.tri.reserve(3 * tris.size());
  for (const auto& t : tris) d.tri.insert(d.tri.end(), t.begin(), t.end());
  for (const FieldData& f : mesh.fields()) {
    FieldData g{f.name, f.components, f.flags, {}};
    g.values.resize(key.size() * static_cast<std::size_t>(f.components));
    for (std::size_t i = 0; i < key.size(); ++i)
      std::copy_n(f.values.begin() + static_cast<std::ptrdiff_t>(key[i].second) * f.components,
                  f.components, g.values.begin() + static_cast<std::ptrdiff_t>(i) * f.components);
    d.fields.push_back(std::move(g));
  }
  d.metadata = mesh.metadata();
  try {
    mesh = SurfaceMesh::from_data(std::move(d), key.size() + 1);
  } catch (const Error&) {
    return {};
  }
  return map;
}

}  // namespace asmesh
