// Local topological operations of SurfaceMesh. All of them are built on
// replace_faces(), which checks the new patch against the old one's boundary
// before touching anything, so a refused operation leaves the mesh as it was.
#include <algorithm>
#include <sstream>

#include "core/surface_mesh.hpp"

namespace asmesh {

namespace {

// A field's values moved to the new vertex indices of `vmap` (kInvalid:
// dropped), n vertices in all.
std::vector<double> permuted_values(const FieldData& f, const std::vector<index_t>& vmap,
                                    std::size_t n) {
  std::vector<double> vals(n * static_cast<std::size_t>(f.components));
  for (std::size_t v = 0; v < vmap.size(); ++v)
    if (vmap[v] != kInvalid)
      std::copy_n(f.values.begin() + static_cast<std::ptrdiff_t>(v * f.components), f.components,
                  vals.begin() + static_cast<std::ptrdiff_t>(vmap[v]) * f.components);
  return vals;
}

}  // namespace

index_t SurfaceMesh::add_vertex(const Vec3& p, index_t surface) {
  const index_t v = vertex_slots();
  pos_.push_back(p);
  out_.push_back(kPending);
  surface_.push_back(surface);
  valence_.push_back(0);
  for (FieldData& f : fields_) f.values.resize(f.values.size() + f.components, 0.0);
  return v;
}

bool SurfaceMesh::replace_faces(const std::vector<index_t>& old_faces,
                                const std::vector<std::array<index_t, 3>>& new_tris,
                                std::vector<index_t>* created) {
  auto in_old = [&](index_t f) {
    return std::find(old_faces.begin(), old_faces.end(), f) != old_faces.end();
  };
  for (index_t f : old_faces)
    if (f < 0 || f >= face_slots() || face_deleted(f)) return false;

  // Boundary of the old patch: (from, to) -> external twin.
  struct Bnd {
    index_t a, b, ext;
    bool used;
  };
  std::vector<Bnd> bnd;
  std::vector<index_t> old_vertices;
  for (index_t f : old_faces)
    for (int k = 0; k < 3; ++k) {
      const index_t h = 3 * f + k;
      old_vertices.push_back(from(h));
      if (!in_old(face_of(twin_[h]))) bnd.push_back({from(h), to(h), twin_[h], false});
    }

  // Check the new patch: vertices allowed, edges matched.
  const std::size_t m = new_tris.size();
  for (const auto& t : new_tris) {
    for (int k = 0; k < 3; ++k) {
      const index_t v = t[k];
      if (v < 0 || v >= vertex_slots()) return false;
      const bool old = std::find(old_vertices.begin(), old_vertices.end(), v) != old_vertices.end();
      if (!old && out_[v] != kPending) return false;
    }
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) return false;
  }
  std::vector<index_t> partner(3 * m, kInvalid);  // interior partner index or -1
  std::vector<int> bnd_of(3 * m, -1);
  for (std::size_t i = 0; i < 3 * m; ++i) {
    const index_t a = new_tris[i / 3][i % 3], b = new_tris[i / 3][(i % 3 + 1) % 3];
    for (std::size_t j = 0; j < 3 * m; ++j) {
      if (j == i) continue;
      const index_t c = new_tris[j / 3][j % 3], d = new_tris[j / 3][(j % 3 + 1) % 3];
      if (c == a && d == b) return false;  // same directed edge twice
      if (c == b && d == a) {
        if (partner[i] != kInvalid) return false;
        partner[i] = static_cast<index_t>(j);
      }
    }
    if (partner[i] == kInvalid) {
      for (std::size_t k = 0; k < bnd.size(); ++k)
        if (!bnd[k].used && bnd[k].a == a && bnd[k].b == b) {
          bnd[k].used = true;
          bnd_of[i] = static_cast<int>(k);
          break;
        }
      if (bnd_of[i] < 0) return false;
    } else if (i < static_cast<std::size_t>(partner[i])) {
      // A new interior edge must not exist outside the patch already.
      const index_t h = out_[a] >= 0 ? find_halfedge(a, b) : kInvalid;
      if (h != kInvalid && !in_old(face_of(h))) return false;
    }
  }
  for (const Bnd& b : bnd)
    if (!b.used) return false;

  std::vector<index_t> pending;
  for (const auto& t : new_tris)
    for (index_t v : t)
      if (out_[v] == kPending && std::find(pending.begin(), pending.end(), v) == pending.end())
        pending.push_back(v);

  // Commit: reuse old slots, then free ones, then append.
  for (index_t f : old_faces)
    for (int k = 0; k < 3; ++k) --valence_[corner_[3 * f + k]];
  for (const auto& t : new_tris)
    for (index_t v : t) ++valence_[v];
  std::vector<index_t> slots;
  slots.reserve(m);
  for (std::size_t i = 0; i < m; ++i) {
    if (i < old_faces.size()) {
      slots.push_back(old_faces[i]);
    } else if (!free_faces_.empty()) {
      slots.push_back(free_faces_.back());
      free_faces_.pop_back();
    } else {
      slots.push_back(face_slots());
      corner_.insert(corner_.end(), 3, kInvalid);
      twin_.insert(twin_.end(), 3, kInvalid);
    }
  }
  for (std::size_t i = m; i < old_faces.size(); ++i) {
    const index_t f = old_faces[i];
    for (int k = 0; k < 3; ++k) {
      corner_[3 * f + k] = kInvalid;
      twin_[3 * f + k] = kInvalid;
    }
    free_faces_.push_back(f);
  }
  for (index_t v : old_vertices) out_[v] = kInvalid;  // re-set below if still used
  for (std::size_t i = 0; i < m; ++i)
    for (int k = 0; k < 3; ++k) corner_[3 * slots[i] + k] = new_tris[i][k];
  for (std::size_t i = 0; i < 3 * m; ++i) {
    const index_t h = 3 * slots[i / 3] + static_cast<index_t>(i % 3);
    if (partner[i] != kInvalid) {
      twin_[h] = 3 * slots[partner[i] / 3] + partner[i] % 3;
    } else {
      const index_t ext = bnd[bnd_of[i]].ext;
      twin_[h] = ext;
      twin_[ext] = h;
    }
    out_[corner_[h]] = h;
  }
  // Vertices of the old patch no longer used are deleted.
  std::sort(old_vertices.begin(), old_vertices.end());
  old_vertices.erase(std::unique(old_vertices.begin(), old_vertices.end()), old_vertices.end());
  for (index_t v : old_vertices)
    if (out_[v] == kInvalid) --live_vertices_;
  live_vertices_ += static_cast<index_t>(pending.size());
  live_faces_ += static_cast<index_t>(m) - static_cast<index_t>(old_faces.size());
  if (created) created->insert(created->end(), slots.begin(), slots.end());
  return true;
}

bool SurfaceMesh::can_flip(index_t h) const {
  const index_t o = twin_[h];
  const index_t a = from(h), b = to(h), c = to(next(h)), d = to(next(o));
  if (c == d) return false;
  if (find_halfedge(c, d) != kInvalid) return false;
  return valence(a) > 3 && valence(b) > 3;
}

bool SurfaceMesh::flip(index_t h) {
  if (!can_flip(h)) return false;
  const index_t o = twin_[h];
  const index_t a = from(h), b = to(h), c = to(next(h)), d = to(next(o));
  return replace_faces({face_of(h), face_of(o)}, {{{a, d, c}}, {{b, c, d}}});
}

index_t SurfaceMesh::split_edge(index_t h, const Vec3& p) {
  const index_t o = twin_[h];
  const index_t a = from(h), b = to(h), c = to(next(h)), d = to(next(o));
  const index_t mv = add_vertex(p, surface_[a]);
  if (!replace_faces({face_of(h), face_of(o)},
                     {{{a, mv, c}}, {{mv, b, c}}, {{b, mv, d}}, {{mv, a, d}}})) {
    drop_pending_vertices(mv);
    return kInvalid;
  }
  return mv;
}

std::array<index_t, 3> SurfaceMesh::split_face_4(index_t f, const std::array<Vec3, 3>& p) {
  std::array<index_t, 3> v{}, w{}, g{}, mid{};
  for (int k = 0; k < 3; ++k) {
    const index_t h = 3 * f + k;
    v[k] = from(h);
    g[k] = face_of(twin_[h]);
    w[k] = to(next(twin_[h]));
  }
  const std::array<index_t, 3> fail_result = {kInvalid, kInvalid, kInvalid};
  if (g[0] == g[1] || g[1] == g[2] || g[0] == g[2] || g[0] == f || g[1] == f || g[2] == f)
    return fail_result;
  const index_t first = vertex_slots();
  for (int k = 0; k < 3; ++k) mid[k] = add_vertex(p[k], surface_[v[0]]);
  std::vector<std::array<index_t, 3>> tris = {{{mid[0], mid[1], mid[2]}},
                                              {{v[0], mid[0], mid[2]}},
                                              {{mid[0], v[1], mid[1]}},
                                              {{mid[2], mid[1], v[2]}}};
  for (int k = 0; k < 3; ++k) {
    const index_t a = v[(k + 1) % 3], b = v[k];
    tris.push_back({{a, mid[k], w[k]}});
    tris.push_back({{mid[k], b, w[k]}});
  }
  if (!replace_faces({f, g[0], g[1], g[2]}, tris)) {
    drop_pending_vertices(first);
    return fail_result;
  }
  return mid;
}

bool SurfaceMesh::remove_vertex(index_t v, const std::vector<std::array<index_t, 3>>& fill) {
  std::vector<index_t> star;
  for_each_outgoing(v, [&](index_t h) { star.push_back(face_of(h)); });
  for (const auto& t : fill)
    if (t[0] == v || t[1] == v || t[2] == v) return false;
  if (fill.size() + 2 != star.size()) return false;
  return replace_faces(star, fill);
}

void SurfaceMesh::drop_pending_vertices(index_t first) {
  pos_.resize(first);
  out_.resize(first);
  surface_.resize(first);
  valence_.resize(first);
  for (FieldData& f : fields_) f.values.resize(static_cast<std::size_t>(first) * f.components);
}

std::vector<index_t> SurfaceMesh::compact() {
  const index_t nv = vertex_slots(), nf = face_slots();
  std::vector<index_t> vmap(nv, kInvalid), fmap(nf, kInvalid);
  index_t n = 0;
  for (index_t v = 0; v < nv; ++v)
    if (out_[v] >= 0) vmap[v] = n++;
  index_t m = 0;
  for (index_t f = 0; f < nf; ++f)
    if (!face_deleted(f)) fmap[f] = m++;
  std::vector<Vec3> pos(n);
  std::vector<index_t> out(n), surf(n), val(n), corner(3 * static_cast<std::size_t>(m)),
      twin(3 * static_cast<std::size_t>(m));
  for (index_t v = 0; v < nv; ++v)
    if (vmap[v] != kInvalid) {
      pos[vmap[v]] = pos_[v];
      surf[vmap[v]] = surface_[v];
      val[vmap[v]] = valence_[v];
      out[vmap[v]] = 3 * fmap[face_of(out_[v])] + out_[v] % 3;
    }
  for (index_t f = 0; f < nf; ++f)
    if (fmap[f] != kInvalid)
      for (int k = 0; k < 3; ++k) {
        const index_t t = twin_[3 * f + k];
        corner[3 * fmap[f] + k] = vmap[corner_[3 * f + k]];
        twin[3 * fmap[f] + k] = 3 * fmap[face_of(t)] + t % 3;
      }
  for (FieldData& fd : fields_) fd.values = permuted_values(fd, vmap, static_cast<std::size_t>(n));
  pos_.swap(pos);
  out_.swap(out);
  surface_.swap(surf);
  valence_.swap(val);
  corner_.swap(corner);
  twin_.swap(twin);
  free_faces_.clear();
  live_vertices_ = n;
  live_faces_ = m;
  return vmap;
}

SurfaceMesh SurfaceMesh::renumbered(const std::vector<index_t>& vertex_map,
                                    const std::vector<std::pair<index_t, int>>& faces) const {
  const std::size_t nv = static_cast<std::size_t>(vertex_count());
  const std::size_t nf = faces.size();
  SurfaceMesh m;
  m.pos_.resize(nv);
  for (index_t v = 0; v < vertex_slots(); ++v)
    if (!vertex_deleted(v)) m.pos_[vertex_map[v]] = pos_[v];
  // Old half-edge -> new one; then the corners and twins.
  std::vector<index_t> new_h(corner_.size(), kInvalid);
  m.corner_.resize(3 * nf);
  for (std::size_t j = 0; j < nf; ++j)
    for (int i = 0; i < 3; ++i) {
      const index_t h = 3 * faces[j].first + (i + faces[j].second) % 3;
      new_h[h] = static_cast<index_t>(3 * j + i);
      m.corner_[3 * j + i] = vertex_map[corner_[h]];
    }
  m.twin_.resize(3 * nf);
  for (std::size_t j = 0; j < nf; ++j)
    for (int i = 0; i < 3; ++i) {
      const index_t h = 3 * faces[j].first + (i + faces[j].second) % 3;
      m.twin_[3 * j + i] = new_h[twin_[h]];
    }
  // As build_connectivity(): each vertex's last half-edge in order.
  m.out_.assign(nv, kInvalid);
  m.valence_.assign(nv, 0);
  for (index_t h = 0; h < static_cast<index_t>(3 * nf); ++h) {
    m.out_[m.corner_[h]] = h;
    ++m.valence_[m.corner_[h]];
  }
  for (const FieldData& f : fields_)
    m.fields_.push_back({f.name, f.components, f.flags, permuted_values(f, vertex_map, nv)});
  m.metadata_ = metadata_;
  m.live_vertices_ = static_cast<index_t>(nv);
  m.live_faces_ = static_cast<index_t>(nf);
  m.recompute_surfaces();
  return m;
}

std::string SurfaceMesh::check_consistency() const {
  std::ostringstream os;
  index_t nlive = 0, flive = 0;
  for (index_t f = 0; f < face_slots(); ++f) {
    if (face_deleted(f)) continue;
    ++flive;
    for (int k = 0; k < 3; ++k) {
      const index_t h = 3 * f + k;
      const index_t t = twin_[h];
      if (t < 0 || t >= 3 * face_slots() || face_deleted(face_of(t))) {
        os << "half-edge " << h << " has no live twin";
        return os.str();
      }
      if (twin_[t] != h || from(t) != to(h) || to(t) != from(h)) {
        os << "half-edge " << h << " and its twin " << t << " do not match";
        return os.str();
      }
      if (out_[from(h)] < 0) {
        os << "face " << f << " uses deleted vertex " << from(h);
        return os.str();
      }
    }
  }
  std::vector<int> incident(pos_.size(), 0);
  for (index_t h = 0; h < 3 * face_slots(); ++h)
    if (!face_deleted(face_of(h))) ++incident[from(h)];
  for (index_t v = 0; v < vertex_slots(); ++v) {
    if (out_[v] == kPending) {
      os << "vertex " << v << " was added but never connected";
      return os.str();
    }
    if (out_[v] < 0) continue;
    ++nlive;
    if (face_deleted(face_of(out_[v])) || from(out_[v]) != v) {
      os << "vertex " << v << " has a stale outgoing half-edge";
      return os.str();
    }
    int n = 0;
    std::vector<index_t> nb;
    for_each_outgoing(v, [&](index_t h) {
      ++n;
      nb.push_back(to(h));
    });
    if (n != incident[v]) {
      os << "vertex " << v << " is not a single fan";
      return os.str();
    }
    if (valence_[v] != n) {
      os << "vertex " << v << " has a stale valence (" << valence_[v] << " recorded, " << n
         << " found)";
      return os.str();
    }
    std::sort(nb.begin(), nb.end());
    if (std::adjacent_find(nb.begin(), nb.end()) != nb.end()) {
      os << "vertex " << v << " is joined twice to the same neighbour";
      return os.str();
    }
  }
  if (nlive != live_vertices_ || flive != live_faces_) {
    os << "live counts are stale (" << live_vertices_ << " vertices recorded, " << nlive
       << " found; " << live_faces_ << " faces recorded, " << flive << " found)";
    return os.str();
  }
  return "";
}

}  // namespace asmesh
