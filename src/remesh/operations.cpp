#include "remesh/operations.hpp"

#include <algorithm>
#include <cmath>

#include "remesh/polygon_triangulations.hpp"

namespace asmesh {

namespace {

// The local region S_loc: seeds and all their first and second neighbours (A.1.2).
void region_of(const SurfaceMesh& mesh, OperationScratch& s) {
  s.region.clear();
  collect_rings(mesh, s.seeds, 2, s.region, s.marks);
}

double star_a0(const SurfaceMesh& mesh, const Targets& t, index_t v) {
  double a = 0;
  mesh.for_each_outgoing(v, [&](index_t h) { a += t.A0[SurfaceMesh::face_of(h)]; });
  return a;
}

double star_area(const SurfaceMesh& mesh, index_t v) {
  double a = 0;
  mesh.for_each_outgoing(v, [&](index_t h) { a += mesh.face_area(SurfaceMesh::face_of(h)); });
  return a;
}

// Relax the region's live nodes after a change at `changed` (targets refreshed first).
void settle(SurfaceMesh& mesh, const FrozenSurface& frozen, NodeState& state, Targets& targets,
            const TopologyOptions& opt, OperationScratch& s) {
  refresh_targets(mesh, state.rho0, s.seeds, targets, s.marks, s.refresh);
  s.region.erase(std::remove_if(s.region.begin(), s.region.end(),
                                [&](index_t v) { return mesh.vertex_deleted(v); }),
                 s.region.end());
  const RelaxResult r = relax_local(mesh, frozen, state, targets, s.region, opt.local, s.relax);
  s.relax_iterations += r.iterations;
}

}  // namespace

void begin_operations(const SurfaceMesh& mesh, OperationScratch& s) {
  s.lock.resize(static_cast<std::size_t>(mesh.vertex_slots()) + 1024, 0);
  if (++s.lock_stamp == 0) {
    std::fill(s.lock.begin(), s.lock.end(), 0);
    s.lock_stamp = 1;
  }
}

void operation_candidates(const SurfaceMesh& mesh, Activity& act, OperationScratch& s,
                          std::vector<index_t>& nodes) {
  act.scan.take(mesh, s.scan);
  nodes.clear();
  if (4 * static_cast<index_t>(s.scan.size()) > mesh.vertex_count()) {
    for (index_t v = 0; v < mesh.vertex_slots(); ++v)
      if (!mesh.vertex_deleted(v)) nodes.push_back(v);
    return;
  }
  // A subtraction region is the polygon about v and two more rings (A.1.2):
  // v's count depends on every node within three rings of it.
  collect_rings(mesh, s.scan, 3, nodes, s.marks);
  std::sort(nodes.begin(), nodes.end());
}

namespace {

bool locked(const OperationScratch& s, index_t v) {
  return static_cast<std::size_t>(v) < s.lock.size() && s.lock[v] == s.lock_stamp;
}

void lock(OperationScratch& s, index_t v) {
  if (static_cast<std::size_t>(v) >= s.lock.size())
    s.lock.resize(static_cast<std::size_t>(v) + 1024, 0);
  s.lock[v] = s.lock_stamp;
}

}  // namespace

long add_nodes(SurfaceMesh& mesh, const FrozenSurface& frozen, NodeState& state, Targets& targets,
               const TopologyOptions& opt, OperationScratch& s, Activity& act,
               const std::vector<index_t>& nodes) {
  sync_targets(mesh, state.rho0, targets, act, s.marks, s.refresh);
  s.candidates.clear();
  s.marks.begin(mesh.vertex_slots(), mesh.face_slots());
  for (const index_t v : nodes)
    mesh.for_each_outgoing(v, [&](index_t h) {
      const index_t f = SurfaceMesh::face_of(h);
      if (s.marks.face(f)) return;
      s.marks.mark_face(f);
      if (!(targets.A0[f] > 0)) return;
      const double ratio = mesh.face_area(f) / targets.A0[f];
      if (ratio > opt.add_prefilter) s.candidates.emplace_back(-ratio, f);
    });
  std::sort(s.candidates.begin(), s.candidates.end());  // most under-resolved first
  long added = 0;
  for (const auto& c : s.candidates) {
    const index_t f = c.second;
    if (mesh.face_deleted(f)) continue;
    if (mesh.vertex_count() + 3 > opt.max_vertices) break;
    s.seeds.assign({mesh.corner(f, 0), mesh.corner(f, 1), mesh.corner(f, 2)});
    if (locked(s, s.seeds[0]) || locked(s, s.seeds[1]) || locked(s, s.seeds[2])) {
      for (const index_t v : s.seeds) act.scan.add(v);  // counted again next pass
      continue;
    }
    const RegionCount rc = count_local_region(mesh, targets, s.seeds, s.region, s.marks);
    if (!(rc.n0 - rc.n > opt.add_threshold)) continue;  // eq. (12), dN = 3
    // New nodes at the surface points closest to the edge midpoints (A.1.2).
    std::array<Vec3, 3> p;
    std::array<SurfacePoint, 3> sp;
    for (int k = 0; k < 3; ++k) {
      const index_t a = mesh.corner(f, k), b = mesh.corner(f, (k + 1) % 3);
      const Vec3 m = 0.5 * (mesh.position(a) + mesh.position(b));
      sp[k] = state.project(frozen, a, m);
      // Between two kept nodes the edge is one of the input's (kept edges
      // are never flipped, nor made by flips): its midpoint is on the
      // polyhedron, which is the surface there (remesh/features.hpp).
      p[k] = state.is_pinned(a) && state.is_pinned(b) ? m : sp[k].point;
    }
    std::array<index_t, 3> w;
    for (int k = 0; k < 3; ++k)
      w[k] = mesh.to(SurfaceMesh::next(mesh.opposite(SurfaceMesh::halfedge(f, k))));
    const std::array<index_t, 3> mid = mesh.split_face_4(f, p);
    if (mid[0] == kInvalid) {
      ++s.blocked_additions;
      continue;
    }
    state.resize(mesh.vertex_slots());
    for (int k = 0; k < 3; ++k) {
      state.sample(mid[k], sp[k]);
      // On an edge between two kept nodes (a sharp edge): kept too.
      state.pinned[mid[k]] = state.is_pinned(s.seeds[k]) && state.is_pinned(s.seeds[(k + 1) % 3]);
    }
    added += 3;
    s.seeds.insert(s.seeds.end(), {w[0], w[1], w[2], mid[0], mid[1], mid[2]});
    for (const index_t v : s.seeds) {
      lock(s, v);
      act.touch(v);
    }
    // Reconnect the neighbourhood (A.1), so that the relaxation does not work
    // against the non-Delaunay triangles Fig. 10 can leave; then the targets
    // there, for the counts of the next candidates.
    reconnect_active(mesh, state, act, opt.reconnect);
    sync_targets(mesh, state.rho0, targets, act, s.marks, s.refresh);
  }
  return added;
}

double ccw_min_angle(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                     const Eigen::Vector2d& c) {
  const Eigen::Vector2d u = b - a, w = c - a;
  if (!(u.x() * w.y() - u.y() * w.x() > 0)) return -1.0;
  const Eigen::Vector2d p[3] = {a, b, c};
  double m = 1e300;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector2d e1 = p[(k + 1) % 3] - p[k], e2 = p[(k + 2) % 3] - p[k];
    m = std::min(m, std::atan2(std::abs(e1.x() * e2.y() - e1.y() * e2.x()), e1.dot(e2)));
  }
  return m;
}

bool best_fill(const SurfaceMesh& mesh, index_t v, const Vec3& normal,
               const std::vector<index_t>& ring, std::vector<std::array<index_t, 3>>& fill,
               int min_valence) {
  const int nc = static_cast<int>(ring.size());
  if (nc < 3 || nc > 7) return false;
  // Tangent-plane coordinates of the ring about v.
  const Vec3 t1 = normal.unitOrthogonal(), t2 = normal.cross(t1);
  std::array<Eigen::Vector2d, 7> q;
  std::array<int, 7> val{};
  for (int i = 0; i < nc; ++i) {
    const Vec3 d = mesh.position(ring[i]) - mesh.position(v);
    q[i] = Eigen::Vector2d(d.dot(t1), d.dot(t2));
    val[i] = mesh.valence(ring[i]);
  }
  double best = -1;
  const PolygonTriangulation* chosen = nullptr;
  for (const PolygonTriangulation& tri : polygon_triangulations(nc)) {
    std::array<int, 7> count{};
    double min_angle = 1e300;
    bool ok = true;
    for (const auto& t : tri) {
      for (int k = 0; k < 3 && ok; ++k) {
        const int a = t[k], b = t[(k + 1) % 3];
        ++count[a];
        // A diagonal must not be an edge of the mesh already (no duplication).
        if ((b - a + nc) % nc != 1 && (a - b + nc) % nc != 1 &&
            mesh.find_halfedge(ring[a], ring[b]) != kInvalid)
          ok = false;
      }
      if (!ok) break;
      const double ang = ccw_min_angle(q[t[0]], q[t[1]], q[t[2]]);
      if (!(ang >= 0)) {  // inverted in the tangent plane
        ok = false;
        break;
      }
      min_angle = std::min(min_angle, ang);
    }
    if (!ok) continue;
    // Ring node i loses its edge to v and gains (triangles at i) - 1 diagonals.
    for (int i = 0; i < nc; ++i)
      if (val[i] + count[i] - 2 < min_valence) ok = false;
    if (ok && min_angle > best) {
      best = min_angle;
      chosen = &tri;
    }
  }
  if (!chosen) return false;
  fill.clear();
  for (const auto& t : *chosen) fill.push_back({{ring[t[0]], ring[t[1]], ring[t[2]]}});
  return true;
}

long subtract_nodes(SurfaceMesh& mesh, const FrozenSurface& /*frozen*/, NodeState& state,
                    Targets& targets, const TopologyOptions& opt, OperationScratch& s,
                    Activity& act, const std::vector<index_t>& nodes) {
  sync_targets(mesh, state.rho0, targets, act, s.marks, s.refresh);
  s.candidates.clear();
  for (const index_t v : nodes) {
    if (mesh.vertex_deleted(v)) continue;
    const int nc = mesh.valence(v);
    if (nc < opt.reconnect.min_valence || nc > 7 || state.is_pinned(v)) continue;
    const double a0 = star_a0(mesh, targets, v);
    if (!(a0 > 0)) continue;
    const double ratio = star_area(mesh, v) / a0;
    if (ratio < opt.sub_prefilter) s.candidates.emplace_back(ratio, v);
  }
  std::sort(s.candidates.begin(), s.candidates.end());  // most over-resolved first
  long removed = 0;
  std::vector<std::array<index_t, 3>> fill;
  for (const auto& c : s.candidates) {
    const index_t v = c.second;
    if (mesh.vertex_deleted(v)) continue;
    const int nc = mesh.valence(v);
    if (nc < opt.reconnect.min_valence || nc > 7) continue;
    if (locked(s, v)) {
      act.scan.add(v);  // counted again next pass
      continue;
    }
    mesh.one_ring(v, s.ring);
    s.seeds = s.ring;
    // The polygon and its first and second neighbours (A.1.2).
    const RegionCount rc = count_local_region(mesh, targets, s.seeds, s.region, s.marks);
    if (!(rc.n - rc.n0 > opt.sub_threshold)) continue;  // eq. (12), dN = 1
    if (!best_fill(mesh, v, state.normal[v], s.ring, fill, opt.reconnect.min_valence) ||
        !mesh.remove_vertex(v, fill)) {
      ++s.blocked_subtractions;
      continue;
    }
    ++removed;
    for (const index_t u : s.ring) {
      act.touch(u);
      mesh.for_each_outgoing(u, [&](index_t h) { lock(s, mesh.to(h)); });
    }
    sync_targets(mesh, state.rho0, targets, act, s.marks, s.refresh);
  }
  return removed;
}

long subtract_low_valence(SurfaceMesh& mesh, const FrozenSurface& frozen, NodeState& state,
                          Targets& targets, const TopologyOptions& opt, OperationScratch& s,
                          const std::vector<index_t>& low) {
  long removed = 0;
  std::vector<std::array<index_t, 3>> fill;
  for (const index_t v : low) {
    if (mesh.vertex_deleted(v) || mesh.valence(v) >= 5 || state.is_pinned(v)) continue;
    mesh.one_ring(v, s.ring);
    if (!best_fill(mesh, v, state.normal[v], s.ring, fill, 5) || !mesh.remove_vertex(v, fill))
      continue;
    ++removed;
    s.seeds = s.ring;
    region_of(mesh, s);
    reconnect_local(mesh, state, s.region, opt.reconnect);
    settle(mesh, frozen, state, targets, opt, s);
  }
  return removed;
}

}  // namespace asmesh
