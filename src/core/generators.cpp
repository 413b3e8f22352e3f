#include "core/generators.hpp"

#include <cmath>
#include <unordered_map>

#include "core/error.hpp"

namespace asmesh {

namespace {

void check_level(int level) {
  if (level < 0 || level > kMaxSubdivisions)
    fail(ASM_E_INVALID_ARGUMENT, "subdivision level ", level, " is outside 0..", kMaxSubdivisions);
}

}  // namespace

MeshData icosphere_data(int level) {
  check_level(level);
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Vec3> p = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                         {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  for (Vec3& q : p) q.normalize();
  std::vector<std::array<index_t, 3>> f = {
      {0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
      {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
      {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int l = 0; l < level; ++l) {
    std::unordered_map<std::uint64_t, index_t> mid;
    mid.reserve(f.size() * 2);
    auto midpoint = [&](index_t a, index_t b) {
      const std::uint64_t key =
          (std::uint64_t(std::min(a, b)) << 32) | std::uint32_t(std::max(a, b));
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      const index_t m = static_cast<index_t>(p.size());
      p.push_back((p[a] + p[b]).normalized());
      mid.emplace(key, m);
      return m;
    };
    std::vector<std::array<index_t, 3>> g;
    g.reserve(4 * f.size());
    for (const auto& tri : f) {
      const index_t a = midpoint(tri[0], tri[1]), b = midpoint(tri[1], tri[2]),
                    c = midpoint(tri[2], tri[0]);
      g.push_back({tri[0], a, c});
      g.push_back({tri[1], b, a});
      g.push_back({tri[2], c, b});
      g.push_back({a, b, c});
    }
    f.swap(g);
  }
  MeshData d;
  d.xyz.reserve(3 * p.size());
  for (const Vec3& q : p) d.xyz.insert(d.xyz.end(), {q.x(), q.y(), q.z()});
  d.tri.reserve(3 * f.size());
  for (const auto& tri : f) d.tri.insert(d.tri.end(), tri.begin(), tri.end());
  return d;
}

namespace {

SurfaceMesh finish(MeshData d) {
  return SurfaceMesh::from_data(std::move(d), static_cast<std::size_t>(INT32_MAX));
}

void check_center(const Vec3& c) {
  if (!c.allFinite()) fail(ASM_E_INVALID_ARGUMENT, "center has a non-finite coordinate");
}

}  // namespace

SurfaceMesh make_sphere(int level, double radius, const Vec3& center) {
  return make_ellipsoid(level, Vec3(radius, radius, radius), center);
}

SurfaceMesh make_ellipsoid(int level, const Vec3& semi_axes, const Vec3& center) {
  static const char* names[3] = {"a", "b", "c"};
  for (int k = 0; k < 3; ++k)
    if (!(std::isfinite(semi_axes[k]) && semi_axes[k] > 0.0))
      fail(ASM_E_INVALID_ARGUMENT, "semi-axis ", names[k], " = ", semi_axes[k],
           " must be finite and positive");
  check_center(center);
  MeshData d = icosphere_data(level);
  for (std::size_t i = 0; i < d.xyz.size(); ++i)
    d.xyz[i] = center[i % 3] + semi_axes[i % 3] * d.xyz[i];
  return finish(std::move(d));
}

SurfaceMesh make_star(int level, const Vec3& center,
                      const std::function<void(const double*, std::size_t, double*)>& radii) {
  check_center(center);
  MeshData d = icosphere_data(level);
  const std::size_t n = d.vertex_count();
  std::vector<double> r(n, std::nan(""));
  radii(d.xyz.data(), n, r.data());
  for (std::size_t v = 0; v < n; ++v)
    if (!(std::isfinite(r[v]) && r[v] > 0.0))
      fail(ASM_E_INVALID_ARGUMENT, "the radius function returned ", r[v], " for direction ", v,
           " (", d.xyz[3 * v], ", ", d.xyz[3 * v + 1], ", ", d.xyz[3 * v + 2],
           "): radii must be finite and positive");
  for (std::size_t i = 0; i < d.xyz.size(); ++i) d.xyz[i] = center[i % 3] + r[i / 3] * d.xyz[i];
  return finish(std::move(d));
}

}  // namespace asmesh
