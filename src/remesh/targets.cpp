#include "remesh/targets.hpp"

#include <cmath>

#include "core/parallel.hpp"
#include "remesh/length_scale.hpp"
#include "remesh/node_state.hpp"

namespace asmesh {

void Marks::begin(index_t nv, index_t nf) {
  if (vmark_.size() < static_cast<std::size_t>(nv))
    vmark_.resize(static_cast<std::size_t>(nv) + 1024, 0);
  if (fmark_.size() < static_cast<std::size_t>(nf))
    fmark_.resize(static_cast<std::size_t>(nf) + 2048, 0);
  if (++stamp_ == 0) {  // wrapped: clear
    std::fill(vmark_.begin(), vmark_.end(), 0);
    std::fill(fmark_.begin(), fmark_.end(), 0);
    stamp_ = 1;
  }
}

void collect_rings(const SurfaceMesh& mesh, const std::vector<index_t>& seeds, int rings,
                   std::vector<index_t>& out, Marks& marks, std::size_t* layer_end) {
  marks.begin(mesh.vertex_slots(), mesh.face_slots());
  std::size_t first = out.size();
  for (index_t v : seeds)
    if (!marks.vertex(v)) {
      marks.mark_vertex(v);
      out.push_back(v);
    }
  if (layer_end) layer_end[0] = out.size();
  for (int r = 0; r < rings; ++r) {
    const std::size_t last = out.size();
    for (std::size_t i = first; i < last; ++i)
      mesh.for_each_outgoing(out[i], [&](index_t h) {
        const index_t w = mesh.to(h);
        if (!marks.vertex(w)) {
          marks.mark_vertex(w);
          out.push_back(w);
        }
      });
    first = last;
    if (layer_end) layer_end[r + 1] = out.size();
  }
}

namespace {

// eq. (A.3)
double rho_bar_at(const SurfaceMesh& mesh, const std::vector<double>& rho0, index_t v) {
  double s = 0;
  int nc = 0;
  mesh.for_each_outgoing(v, [&](index_t h) {
    s += rho0[mesh.to(h)];
    ++nc;
  });
  return 0.5 * (rho0[v] + s / nc);
}

// eq. (A.2)
double a0_at(const SurfaceMesh& mesh, const std::vector<double>& rho_bar, index_t f) {
  return 1.5 /
         (rho_bar[mesh.corner(f, 0)] + rho_bar[mesh.corner(f, 1)] + rho_bar[mesh.corner(f, 2)]);
}

// eq. (A.5): the Nc triangles around v (weight 5 / 6Nc each) and the Nc
// triangles across the outer edges of its star (1 / 6Nc each).
double l0p_at(const SurfaceMesh& mesh, const std::vector<double>& rootA0, index_t v) {
  double inner = 0, outer = 0;
  int nc = 0;
  mesh.for_each_outgoing(v, [&](index_t h) {
    inner += rootA0[SurfaceMesh::face_of(h)];
    outer += rootA0[SurfaceMesh::face_of(mesh.opposite(SurfaceMesh::next(h)))];
    ++nc;
  });
  const double w = (5.0 * inner + outer) / (6.0 * nc);
  return std::sqrt(2.0 * kC0) * w;
}

}  // namespace

void compute_targets(const SurfaceMesh& mesh, const std::vector<double>& rho0, Targets& t) {
  const index_t nv = mesh.vertex_slots(), nf = mesh.face_slots();
  t.rho_bar.assign(nv, 0.0);
  t.A0.assign(nf, 0.0);
  t.rootA0.assign(nf, 0.0);
  t.l0p.assign(nv, 0.0);
  ParallelErrors errors;  // no exception may leave the region (core/parallel.hpp)
#pragma omp parallel if (nv > kParallelMin)
  {
#pragma omp for schedule(static)
    for (index_t v = 0; v < nv; ++v)
      errors.run([&] { if (!mesh.vertex_deleted(v)) t.rho_bar[v] = rho_bar_at(mesh, rho0, v); });
#pragma omp for schedule(static)
    for (index_t f = 0; f < nf; ++f)
      errors.run([&] {
        if (mesh.face_deleted(f)) return;
        t.A0[f] = a0_at(mesh, t.rho_bar, f);
        t.rootA0[f] = std::sqrt(t.A0[f]);
      });
#pragma omp for schedule(static)
    for (index_t v = 0; v < nv; ++v)
      errors.run([&] { if (!mesh.vertex_deleted(v)) t.l0p[v] = l0p_at(mesh, t.rootA0, v); });
  }
  errors.rethrow();
}

void refresh_targets(const SurfaceMesh& mesh, const std::vector<double>& rho0,
                     const std::vector<index_t>& changed, Targets& t, Marks& marks,
                     std::vector<index_t>& verts) {
  t.rho_bar.resize(static_cast<std::size_t>(mesh.vertex_slots()), 0.0);
  t.l0p.resize(static_cast<std::size_t>(mesh.vertex_slots()), 0.0);
  t.A0.resize(static_cast<std::size_t>(mesh.face_slots()), 0.0);
  t.rootA0.resize(static_cast<std::size_t>(mesh.face_slots()), 0.0);
  // Rings 0-1: rho_bar; faces touching them: A0; rings 0-3: l0' (an A0
  // within two rings of a node enters its l0').
  verts.clear();
  std::size_t layer[4];
  collect_rings(mesh, changed, 3, verts, marks, layer);
  for (std::size_t i = 0; i < layer[1]; ++i) t.rho_bar[verts[i]] = rho_bar_at(mesh, rho0, verts[i]);
  for (std::size_t i = 0; i < layer[1]; ++i)
    mesh.for_each_outgoing(verts[i], [&](index_t h) {
      const index_t f = SurfaceMesh::face_of(h);
      t.A0[f] = a0_at(mesh, t.rho_bar, f);
      t.rootA0[f] = std::sqrt(t.A0[f]);
    });
  const std::size_t n2 = layer[3];
  for (std::size_t i = 0; i < n2; ++i) t.l0p[verts[i]] = l0p_at(mesh, t.rootA0, verts[i]);
}

std::size_t sync_targets(const SurfaceMesh& mesh, const std::vector<double>& rho0, Targets& t,
                         Activity& act, Marks& marks, std::vector<index_t>& scratch) {
  std::vector<index_t> changed;
  act.retarget.take(mesh, changed);
  if (changed.empty()) return 0;
  const index_t n = mesh.vertex_count();
  if (4 * static_cast<index_t>(changed.size()) > n || t.l0p.empty()) {
    compute_targets(mesh, rho0, t);
    act.relax.add_all(mesh);
    return static_cast<std::size_t>(n);
  }
  refresh_targets(mesh, rho0, changed, t, marks, scratch);
  // scratch holds rings 0-3 of the changed nodes (their l0' was recomputed);
  // the velocities of those and of their neighbours change.
  const std::size_t refreshed = scratch.size();
  for (std::size_t i = 0; i < refreshed; ++i) {
    const index_t v = scratch[i];
    act.relax.add(v);
    mesh.for_each_outgoing(v, [&](index_t h) { act.relax.add(mesh.to(h)); });
  }
  return refreshed;
}

namespace {

// Node v of a region (marked in `marks`) into its count: the fraction of
// its triangles inside (those whose other two corners are marked), and
// those triangles' areas, each once (face marks).
void count_node(const SurfaceMesh& mesh, const Targets& t, index_t v, Marks& marks,
                RegionCount& r) {
  int inside = 0, nc = 0;
  mesh.for_each_outgoing(v, [&](index_t h) {
    ++nc;
    const index_t f = SurfaceMesh::face_of(h);
    // (v itself is in the region: the other two corners decide.)
    if (marks.vertex(mesh.to(h)) && marks.vertex(mesh.to(SurfaceMesh::next(h)))) {
      ++inside;
      if (!marks.face(f)) {  // each region triangle once
        marks.mark_face(f);
        r.area += mesh.face_area(f);
        r.S0 += t.A0[f];  // eq. (A.7)
      }
    }
  });
  r.n += static_cast<double>(inside) / nc;
}

}  // namespace

RegionCount count_local_region(const SurfaceMesh& mesh, const Targets& t,
                               const std::vector<index_t>& seeds, std::vector<index_t>& region,
                               Marks& marks) {
  marks.begin(mesh.vertex_slots(), mesh.face_slots());
  region.clear();
  for (index_t v : seeds)
    if (!marks.vertex(v)) {
      marks.mark_vertex(v);
      region.push_back(v);
    }
  RegionCount r;
  // Rings 0 and 1: collected, and every triangle of theirs counted (each
  // such node counts as inside / nc = 1 exactly).
  std::size_t first = 0;
  for (int ring = 0; ring < 2; ++ring) {
    const std::size_t last = region.size();
    for (std::size_t i = first; i < last; ++i) {
      mesh.for_each_outgoing(region[i], [&](index_t h) {
        const index_t w = mesh.to(h);
        if (!marks.vertex(w)) {
          marks.mark_vertex(w);
          region.push_back(w);
        }
        const index_t f = SurfaceMesh::face_of(h);
        if (!marks.face(f)) {
          marks.mark_face(f);
          r.area += mesh.face_area(f);
          r.S0 += t.A0[f];
        }
      });
      r.n += 1.0;
    }
    first = last;
  }
  // Ring 2, the border: its triangles tested.
  for (std::size_t i = first; i < region.size(); ++i) count_node(mesh, t, region[i], marks, r);
  r.n0 = r.S0 > 0 ? r.n * r.area / r.S0 : 0.0;  // eq. (A.6)
  return r;
}

}  // namespace asmesh
