#include "remesh/repair.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <vector>

#include "core/error.hpp"
#include "remesh/features.hpp"
#include "remesh/operations.hpp"

namespace asmesh {

namespace {

// Flipping the link edge h = (a, b) of node v (face v, a, b) joins v to the
// node d across it. Geometrically sane if both new triangles face the same
// way as the old pair.
bool sane_flip(const SurfaceMesh& mesh, index_t h) {
  const index_t o = mesh.opposite(h);
  const index_t a = mesh.from(h), b = mesh.to(h), c = mesh.to(SurfaceMesh::next(h)),
                d = mesh.to(SurfaceMesh::next(o));
  const Vec3 old = mesh.face_area_vector(SurfaceMesh::face_of(h)) +
                   mesh.face_area_vector(SurfaceMesh::face_of(o));
  auto area = [&](index_t p, index_t q, index_t r) {
    return Vec3((mesh.position(q) - mesh.position(p)).cross(mesh.position(r) - mesh.position(p)));
  };
  return area(a, d, c).dot(old) > 0 && area(b, c, d).dot(old) > 0;
}

// The triangles of the edge of h lie in one plane (to round-off).
bool flat_pair(const SurfaceMesh& mesh, index_t h) {
  return coplanar(mesh.face_area_vector(SurfaceMesh::face_of(h)),
                  mesh.face_area_vector(SurfaceMesh::face_of(mesh.opposite(h))));
}

// The triangles of the edge of h meet at no sharp edge (features.hpp).
bool smooth_pair(const SurfaceMesh& mesh, index_t h) {
  const Vec3 a = mesh.face_area_vector(SurfaceMesh::face_of(h));
  const Vec3 b = mesh.face_area_vector(SurfaceMesh::face_of(mesh.opposite(h)));
  return a.norm() * b.norm() > 0 && !sharp_between(a, b);
}

// Every triangle around v lies in one plane (to round-off); with `smooth`,
// no edge around v is sharp.
bool flat_star(const SurfaceMesh& mesh, index_t v, bool smooth = false) {
  bool ok = true;
  mesh.for_each_outgoing(v, [&](index_t h) {
    ok = ok && (smooth ? smooth_pair(mesh, h) && smooth_pair(mesh, SurfaceMesh::next(h))
                       : flat_pair(mesh, h));
  });
  return ok;
}

// Twice the vector area of v's link polygon (its ring, counter-clockwise):
// the star's orientation, whatever v's own position.
Vec3 ring_area(const SurfaceMesh& mesh, const std::vector<index_t>& ring) {
  Vec3 a = Vec3::Zero();
  const Vec3& o = mesh.position(ring[0]);
  for (std::size_t i = 1; i + 1 < ring.size(); ++i)
    a += (mesh.position(ring[i]) - o).cross(mesh.position(ring[i + 1]) - o);
  return a;
}

// v has been pushed through its ring: a triangle of its star faces against
// the star's orientation (the sum of its triangles' area vectors).
bool pushed_through(const SurfaceMesh& mesh, index_t v) {
  Vec3 sum = Vec3::Zero();
  mesh.for_each_outgoing(v,
                         [&](index_t h) { sum += mesh.face_area_vector(SurfaceMesh::face_of(h)); });
  bool folded = false;
  mesh.for_each_outgoing(v, [&](index_t h) {
    folded = folded || !(mesh.face_area_vector(SurfaceMesh::face_of(h)).dot(sum) > 0);
  });
  return folded;
}

// pushed_through() anywhere, with one area vector per face (this scan runs
// on every call, a time step's restructuring included).
bool any_pushed_through(const SurfaceMesh& mesh) {
  std::vector<Vec3> area(static_cast<std::size_t>(mesh.face_slots()));
  std::vector<Vec3> star(static_cast<std::size_t>(mesh.vertex_slots()), Vec3::Zero());
  for (index_t f = 0; f < mesh.face_slots(); ++f) {
    if (mesh.face_deleted(f)) continue;
    area[f] = mesh.face_area_vector(f);
    for (int k = 0; k < 3; ++k) star[mesh.corner(f, k)] += area[f];
  }
  for (index_t f = 0; f < mesh.face_slots(); ++f) {
    if (mesh.face_deleted(f)) continue;
    for (int k = 0; k < 3; ++k)
      if (!(area[f].dot(star[mesh.corner(f, k)]) > 0)) return true;
  }
  return false;
}

// The triangulation of the ring polygon (counter-clockwise about `normal`)
// that maximises the least angle in the plane normal to `normal`, every
// triangle counter-clockwise and no diagonal an edge of the mesh already:
// dynamic programming over the sub-polygons i .. j (for rings longer than
// best_fill()'s 7). False if none qualifies.
bool fill_ring(const SurfaceMesh& mesh, const Vec3& normal, const std::vector<index_t>& ring,
               std::vector<std::array<index_t, 3>>& fill) {
  const int n = static_cast<int>(ring.size());
  const Vec3 t1 = normal.unitOrthogonal(), t2 = normal.cross(t1);
  std::vector<Eigen::Vector2d> q(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const Vec3 d = mesh.position(ring[i]) - mesh.position(ring[0]);
    q[i] = Eigen::Vector2d(d.dot(t1), d.dot(t2));
  }
  auto usable = [&](int a, int b) {  // a side, or a diagonal not in the mesh
    return b - a == 1 || (a == 0 && b == n - 1) || mesh.find_halfedge(ring[a], ring[b]) == kInvalid;
  };
  std::vector<double> best(static_cast<std::size_t>(n * n), -1.0);
  std::vector<int> split(static_cast<std::size_t>(n * n), -1);
  for (int i = 0; i + 1 < n; ++i) best[i * n + i + 1] = 1e300;
  for (int len = 2; len < n; ++len)
    for (int i = 0; i + len < n; ++i) {
      const int j = i + len;
      if (!usable(i, j)) continue;
      for (int k = i + 1; k < j; ++k) {
        const double v = std::min({best[i * n + k], best[k * n + j], ccw_min_angle(q[i], q[k], q[j])});
        if (v > best[i * n + j]) {
          best[i * n + j] = v;
          split[i * n + j] = k;
        }
      }
    }
  if (!(best[n - 1] > 0)) return false;
  fill.clear();
  std::vector<int> triangles(static_cast<std::size_t>(n), 0);  // of the fill, at each ring node
  std::vector<std::pair<int, int>> todo = {{0, n - 1}};
  while (!todo.empty()) {
    const auto [i, j] = todo.back();
    todo.pop_back();
    if (j - i < 2) continue;
    const int k = split[i * n + j];
    fill.push_back({{ring[i], ring[k], ring[j]}});
    ++triangles[i];
    ++triangles[k];
    ++triangles[j];
    todo.push_back({i, k});
    todo.push_back({k, j});
  }
  // Ring node i loses its edge to the removed node and gains triangles - 1
  // diagonals: it must keep Nc >= 3 (as best_fill's bound below).
  for (int i = 0; i < n; ++i)
    if (mesh.valence(ring[i]) + triangles[i] - 2 < 3) return false;
  return true;
}

}  // namespace

long remove_pushed_through(SurfaceMesh& mesh, bool keep_shape) {
  long removed = 0;
  std::vector<index_t> ring;
  std::vector<std::array<index_t, 3>> fill;
  for (int sweep = 0; sweep < 3; ++sweep) {
    long changed = 0;
    for (index_t v = 0; v < mesh.vertex_slots(); ++v) {
      if (mesh.vertex_deleted(v)) continue;
      if (!pushed_through(mesh, v)) continue;
      if (keep_shape && !flat_star(mesh, v)) continue;
      mesh.one_ring(v, ring);
      const Vec3 n = ring_area(mesh, ring);
      // The ring is filled as a subtraction fills it (min angle in the
      // ring's plane, no edge twice); valences are raised afterwards.
      if (!(n.squaredNorm() > 0)) continue;
      const bool filled = ring.size() <= 7
                              ? best_fill(mesh, v, n.normalized(), ring, fill, 3)
                              : ring.size() <= 16 && fill_ring(mesh, n.normalized(), ring, fill);
      if (filled && mesh.remove_vertex(v, fill)) ++changed;
    }
    removed += changed;
    if (changed == 0) break;
  }
  return removed;
}

namespace {

// 12 nodes (the icosahedron) is the least a closed surface with Nc >= 5 can have.
void check_node_counts(const SurfaceMesh& mesh) {
  std::vector<index_t> count(static_cast<std::size_t>(mesh.surface_count()), 0);
  for (index_t v = 0; v < mesh.vertex_slots(); ++v)
    if (!mesh.vertex_deleted(v)) ++count[mesh.surface_of(v)];
  for (index_t s = 0; s < mesh.surface_count(); ++s)
    if (count[s] < 12)
      fail(ASM_E_INVALID_MESH, "surface ", s, " has ", count[s],
           " nodes: at least 12 are needed for every node to have 5 or more neighbours, which "
           "the local surface fits require (refine the input)");
}

// Flips and removals until every node has Nc >= 5 (repair_valence()).
long raise_to_five(SurfaceMesh& mesh, bool keep_shape) {
  long ops = 0;
  std::vector<index_t> ring;
  for (int sweep = 0; sweep < 20; ++sweep) {
    long changed = 0;
    for (index_t v = 0; v < mesh.vertex_slots(); ++v) {
      if (mesh.vertex_deleted(v)) continue;
      const int nc = mesh.valence(v);
      if (nc >= 5) continue;
      if (nc == 3) {
        if (keep_shape && !flat_star(mesh, v, sweep >= 5) && sweep < 18) continue;
        mesh.one_ring(v, ring);
        if (mesh.remove_vertex(v, {{{ring[0], ring[1], ring[2]}}})) ++changed;
        continue;
      }
      // Nc = 4: flip the link edge whose ends have the most neighbours to spare.
      index_t best = kInvalid;
      int best_val = 5;  // the ends must keep Nc >= 5 after losing one
      mesh.for_each_outgoing(v, [&](index_t h) {
        const index_t link = SurfaceMesh::next(h);
        const int m = std::min(mesh.valence(mesh.from(link)), mesh.valence(mesh.to(link)));
        if (m > best_val && mesh.can_flip(link) && sane_flip(mesh, link) &&
            (!keep_shape || flat_pair(mesh, link) || (sweep >= 5 && smooth_pair(mesh, link)) ||
             sweep >= 15)) {
          best_val = m;
          best = link;
        }
      });
      if (best != kInvalid && mesh.flip(best)) {
        ++changed;
      } else if (sweep >= 10 && (!keep_shape || flat_star(mesh, v, sweep >= 15) || sweep >= 18)) {
        // No flip helps: remove the node (its ring nodes lose one neighbour
        // and are treated in the next sweep).
        mesh.one_ring(v, ring);
        if (mesh.remove_vertex(v, {{{ring[0], ring[1], ring[2]}}, {{ring[0], ring[2], ring[3]}}}))
          ++changed;
      }
    }
    ops += changed;
    bool all_ok = true;
    for (index_t v = 0; v < mesh.vertex_slots() && all_ok; ++v)
      if (!mesh.vertex_deleted(v) && mesh.valence(v) < 5) all_ok = false;
    if (all_ok) {
      mesh.compact();
      return ops;
    }
    if (changed == 0 && sweep >= (keep_shape ? 18 : 10)) break;  // (keep_shape: its last resorts)
  }
  for (index_t v = 0; v < mesh.vertex_slots(); ++v)
    if (!mesh.vertex_deleted(v) && mesh.valence(v) < 5)
      fail(ASM_E_INVALID_MESH, "vertex ", v, " has only ", mesh.valence(v),
           " neighbours and no edge flip or removal could raise it to 5, which the local "
           "surface fits require");
  mesh.compact();
  return ops;
}

}  // namespace

long repair_valence(SurfaceMesh& mesh, bool keep_shape) {
  check_node_counts(mesh);
  if (any_pushed_through(mesh)) {
    // Where the removals leave a mesh no flip or removal can raise to Nc
    // >= 5 (a coarse input: they cascade), the input is repaired without
    // them, as it was before they were made.
    SurfaceMesh unremoved = mesh;
    try {
      const long removed = remove_pushed_through(mesh, keep_shape);
      check_node_counts(mesh);
      return removed + raise_to_five(mesh, keep_shape);
    } catch (const Error&) {
      mesh = std::move(unremoved);
    }
  }
  return raise_to_five(mesh, keep_shape);
}

}  // namespace asmesh
