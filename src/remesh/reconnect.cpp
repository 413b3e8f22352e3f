#include "remesh/reconnect.hpp"

#include <algorithm>
#include <cmath>

#include "remesh/features.hpp"

namespace asmesh {

namespace {

// Centre of the circle through a, b, c.
Vec3 circumcenter(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 u = b - a, w = c - a, n = u.cross(w);
  const double nn = n.squaredNorm();
  return a + (w.squaredNorm() * n.cross(u) + u.squaredNorm() * w.cross(n)) / (2.0 * nn);
}

// In the plane with normal n: do segments p-q and r-s cross (both strictly)?
bool diagonals_cross(const Vec3& n, const Vec3& p, const Vec3& q, const Vec3& r, const Vec3& s) {
  const double s1 = (s - r).cross(p - r).dot(n), s2 = (s - r).cross(q - r).dot(n);
  const double s3 = (q - p).cross(r - p).dot(n), s4 = (q - p).cross(s - p).dot(n);
  return s1 * s2 < 0 && s3 * s4 < 0;
}

// Delaunay margin of (A.1) for replacing edge 3-4 by 1-2: (s1 + s2 - l) / l
// (> 0: criterion (A.1) favours 1-2). -inf for a degenerate configuration.
double delaunay_margin(const Vec3& x1, const Vec3& x2, const Vec3& x3, const Vec3& x4) {
  const Vec3 d = x2 - x1;
  const double l = d.norm();
  const Vec3 n134 = (x3 - x1).cross(x4 - x1), n234 = (x4 - x2).cross(x3 - x2);
  if (!(l > 0) || !(n134.squaredNorm() > 0) || !(n234.squaredNorm() > 0)) return -1e300;
  const Vec3 e = d / l;
  const double s1 = std::abs((circumcenter(x1, x3, x4) - x1).dot(e));
  const double s2 = std::abs((circumcenter(x2, x3, x4) - x2).dot(e));
  return (s1 + s2 - l) / l;
}

}  // namespace

bool kept_edges_allow_flip(const SurfaceMesh& mesh, const NodeState& state, index_t n1, index_t n2,
                           index_t n3, index_t n4) {
  const bool old_kept = state.is_pinned(n3) && state.is_pinned(n4);
  const bool new_kept = state.is_pinned(n1) && state.is_pinned(n2);
  if (!old_kept && !new_kept) return true;
  // A new kept edge only inside a kept quad (so it lies on the polyhedron).
  if (new_kept && !old_kept) return false;
  const Vec3 &x1 = mesh.position(n1), &x2 = mesh.position(n2), &x3 = mesh.position(n3),
             &x4 = mesh.position(n4);
  return coplanar((x3 - x1).cross(x4 - x1), (x4 - x2).cross(x3 - x2));
}

bool should_flip(const SurfaceMesh& mesh, const NodeState& state, index_t h,
                 const ReconnectOptions& opt) {
  const index_t o = mesh.opposite(h);
  const index_t n3 = mesh.from(h), n4 = mesh.to(h);
  const index_t n1 = mesh.to(SurfaceMesh::next(h)), n2 = mesh.to(SurfaceMesh::next(o));
  if (n1 == n2) return false;
  if (!kept_edges_allow_flip(mesh, state, n1, n2, n3, n4)) return false;
  const Vec3 &x1 = mesh.position(n1), &x2 = mesh.position(n2), &x3 = mesh.position(n3),
             &x4 = mesh.position(n4);
  const Vec3 d = x2 - x1;
  const double l = d.norm();
  if (!(l > 0)) return false;
  const Vec3 e = d / l;
  Vec3 n134 = (x3 - x1).cross(x4 - x1), n234 = (x4 - x2).cross(x3 - x2);
  if (!(n134.squaredNorm() > 0) || !(n234.squaredNorm() > 0)) {
    // A degenerate triangle (sliver): flipping is its repair, if the quad
    // projects convexly onto the mean plane.
    n134 = n234 = n134 + n234;
  } else {
    const double s1 = std::abs((circumcenter(x1, x3, x4) - x1).dot(e));
    const double s2 = std::abs((circumcenter(x2, x3, x4) - x2).dot(e));
    const bool any_kept =
        state.is_pinned(n1) || state.is_pinned(n2) || state.is_pinned(n3) || state.is_pinned(n4);
    const bool all_kept =
        state.is_pinned(n1) && state.is_pinned(n2) && state.is_pinned(n3) && state.is_pinned(n4);
    // (Not next to kept nodes: they never move, and the valences of the
    // input's polyhedron are what they are.)
    if (opt.valence_band > 0 && !any_kept) {
      // Criterion (A.1) with the valence band (docs/remesher.md, "Valence
      // band"): where the flip changes sum (Nc - 6)^2 of the four nodes,
      // by -2g, the margin of (A.1) decides with an offset of the band, in
      // its antisymmetric form (the margin of this flip less that of the
      // flip back, halved), so that no flip is undone by the reverse test.
      const int g = mesh.valence(n3) + mesh.valence(n4) - mesh.valence(n1) - mesh.valence(n2) - 2;
      const double margin = (s1 + s2 - l) / l;
      if (g == 0) {
        if (!(margin > 0)) return false;  // criterion (A.1)
      } else {
        const double back = delaunay_margin(x3, x4, x1, x2);
        if (!(back > -1e299)) return false;  // a flat new triangle
        const double sym = 0.5 * (margin - back);
        if (!(g > 0 ? sym > -opt.valence_band : sym > opt.valence_band)) return false;
      }
    } else {
      if (!(l < s1 + s2)) return false;  // criterion (A.1)
      // Kept nodes never move, so four of them on a circle (a grid square
      // of a CAD face) would flip to and fro forever: there a flip must gain.
      if (all_kept && !(l < (s1 + s2) * (1 - 1e-6))) return false;
    }
  }
  const double kappa = std::max(std::max(state.kappa[n1], state.kappa[n2]),
                                std::max(state.kappa[n3], state.kappa[n4]));
  if (!(l * kappa < opt.curvature_bound)) return false;
  if (!diagonals_cross(n134, x1, x2, x3, x4) || !diagonals_cross(n234, x1, x2, x3, x4))
    return false;
  if (mesh.valence(n3) - 1 < opt.min_valence || mesh.valence(n4) - 1 < opt.min_valence)
    return false;
  return mesh.can_flip(h);
}

ReconnectResult reconnect(SurfaceMesh& mesh, const NodeState& state, const ReconnectOptions& opt) {
  ReconnectResult r;
  while (r.sweeps < opt.max_sweeps) {
    ++r.sweeps;
    long flips = 0;
    for (index_t h = 0; h < 3 * mesh.face_slots(); ++h) {
      if (mesh.face_deleted(SurfaceMesh::face_of(h))) continue;
      if (mesh.from(h) > mesh.to(h)) continue;  // each edge once
      if (should_flip(mesh, state, h, opt) && mesh.flip(h)) ++flips;
    }
    r.flips += flips;
    if (flips == 0) break;
  }
  return r;
}

ReconnectResult reconnect_local(SurfaceMesh& mesh, const NodeState& state,
                                const std::vector<index_t>& nodes, const ReconnectOptions& opt) {
  ReconnectResult r;
  std::vector<index_t> hs;
  while (r.sweeps < opt.max_sweeps) {
    ++r.sweeps;
    hs.clear();
    for (index_t v : nodes) {
      if (mesh.vertex_deleted(v)) continue;
      mesh.for_each_outgoing(v, [&](index_t h) { hs.push_back(h); });
    }
    long flips = 0;
    for (index_t h : hs) {
      // A flip earlier in this sweep may have deleted h's face (skip it) or
      // reused its slot for another edge (harmless: just another edge tested).
      if (mesh.face_deleted(SurfaceMesh::face_of(h))) continue;
      if (should_flip(mesh, state, h, opt) && mesh.flip(h)) ++flips;
    }
    r.flips += flips;
    if (flips == 0) break;
  }
  return r;
}

ReconnectResult reconnect_active(SurfaceMesh& mesh, const NodeState& state, Activity& act,
                                 const ReconnectOptions& opt) {
  ReconnectResult r;
  std::vector<index_t> nodes, hs;
  WorkSet& next = act.sweep;
  act.flip.take(mesh, nodes);
  // A halfedge is listed as a spoke of one node and as a link edge of
  // another, and again in later sweeps: its test (should_flip) reads only
  // the positions, valences, rings and samples of its quad's four nodes, and
  // within this call only flips change those. So a test is repeated only
  // where a flip has changed one of the four since it was made.
  FlipClock& clock = act.clock;
  clock.tested.resize(3 * static_cast<std::size_t>(mesh.face_slots()), 0);
  clock.changed.resize(static_cast<std::size_t>(mesh.vertex_slots()), 0);
  if (clock.now > 0xF0000000u) {  // before it wraps: every stamp in the past
    std::fill(clock.tested.begin(), clock.tested.end(), 0);
    std::fill(clock.changed.begin(), clock.changed.end(), 0);
    clock.now = 0;
  }
  const std::uint32_t start = ++clock.now;  // stamps of earlier calls are older
  while (!nodes.empty() && r.sweeps < opt.max_sweeps) {
    ++r.sweeps;
    hs.clear();
    for (const index_t v : nodes)
      mesh.for_each_outgoing(v, [&](index_t h) {
        hs.push_back(h);                     // spoke
        hs.push_back(SurfaceMesh::next(h));  // link edge (v is its opposite node)
      });
    long flips = 0;
    for (const index_t h : hs) {
      // As in reconnect_local: a flip earlier in the sweep may have deleted
      // h's face (skipped) or reused its slot (just another edge tested).
      if (mesh.face_deleted(SurfaceMesh::face_of(h))) continue;
      const index_t q[4] = {mesh.from(h), mesh.to(h), mesh.to(SurfaceMesh::next(h)),
                            mesh.to(SurfaceMesh::next(mesh.opposite(h)))};
      const std::uint32_t last = clock.tested[h];
      if (last >= start && clock.changed[q[0]] <= last && clock.changed[q[1]] <= last &&
          clock.changed[q[2]] <= last && clock.changed[q[3]] <= last)
        continue;  // tested since its quad last changed
      clock.tested[h] = clock.now;
      if (!should_flip(mesh, state, h, opt)) continue;
      if (!mesh.flip(h)) continue;
      ++flips;
      ++clock.now;
      for (const index_t v : q) {
        clock.changed[v] = clock.now;
        next.add(v);
        act.retarget.add(v);
        act.relax.add(v);
        act.scan.add(v);
      }
    }
    r.flips += flips;
    next.take(mesh, nodes);
  }
  for (const index_t v : nodes) act.flip.add(v);  // sweep cap: left for the next call
  return r;
}

long raise_valence(SurfaceMesh& mesh, const NodeState& state, const ReconnectOptions& opt,
                   std::vector<index_t>* stuck) {
  long flips = 0;
  for (int sweep = 0; sweep < 10; ++sweep) {
    long changed = 0;
    if (stuck) stuck->clear();
    for (index_t v = 0; v < mesh.vertex_slots(); ++v) {
      if (mesh.vertex_deleted(v)) continue;
      while (mesh.valence(v) < 5) {
        index_t best = kInvalid;
        double best_margin = -1e300;
        mesh.for_each_outgoing(v, [&](index_t h) {
          const index_t link = SurfaceMesh::next(h);  // edge (a, b) of the one ring
          const index_t o = mesh.opposite(link);
          const index_t a = mesh.from(link), b = mesh.to(link);
          const index_t w = mesh.to(SurfaceMesh::next(o));
          if (w == v || mesh.valence(a) < 6 || mesh.valence(b) < 6) return;
          if (!kept_edges_allow_flip(mesh, state, v, w, a, b)) return;
          const Vec3 &xv = mesh.position(v), &xw = mesh.position(w), &xa = mesh.position(a),
                     &xb = mesh.position(b);
          const Vec3 nva = (xa - xv).cross(xb - xv), nwa = (xb - xw).cross(xa - xw);
          if (!diagonals_cross(nva, xv, xw, xa, xb) || !diagonals_cross(nwa, xv, xw, xa, xb))
            return;
          const double kappa = std::max(std::max(state.kappa[v], state.kappa[w]),
                                        std::max(state.kappa[a], state.kappa[b]));
          if (!((xw - xv).norm() * kappa < opt.curvature_bound)) return;
          if (!mesh.can_flip(link)) return;
          const double m = delaunay_margin(xv, xw, xa, xb);
          if (m > best_margin) {
            best_margin = m;
            best = link;
          }
        });
        if (best == kInvalid || !mesh.flip(best)) break;
        ++flips;
        ++changed;
      }
      if (stuck && mesh.valence(v) < 5) stuck->push_back(v);
    }
    if (changed == 0) break;
  }
  return flips;
}

}  // namespace asmesh
