#include "core/surface_mesh.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/error.hpp"
#include "core/field_rules.hpp"

namespace asmesh {

namespace {

std::uint64_t edge_key(index_t a, index_t b) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
         static_cast<std::uint32_t>(b);
}

}  // namespace

// ----------------------------------------------------------- construction ---

SurfaceMesh SurfaceMesh::from_data(MeshData data, std::size_t max_vertices) {
  const std::size_t nv = data.vertex_count();
  const std::size_t nt = data.triangle_count();
  if (data.xyz.size() % 3 != 0 || data.tri.size() % 3 != 0)
    fail(ASM_E_INVALID_MESH, "coordinate or index array length is not a multiple of 3");
  if (nv == 0) fail(ASM_E_INVALID_MESH, "the mesh has no vertices");
  if (nt == 0) fail(ASM_E_INVALID_MESH, "the mesh has no triangles");
  if (nv > max_vertices)
    fail(ASM_E_LIMIT, "the mesh has ", nv, " vertices, more than the cap of ", max_vertices,
         " (parameter max_vertices)");
  if (nv > static_cast<std::size_t>(INT32_MAX / 8) || nt > static_cast<std::size_t>(INT32_MAX / 4))
    fail(ASM_E_LIMIT, "the mesh has ", nv, " vertices and ", nt,
         " triangles: more than 32-bit indices allow");
  if (nv < 4)
    fail(ASM_E_INVALID_MESH, "the mesh has ", nv, " vertices: a closed surface needs at least 4");
  if (nt < 4)
    fail(ASM_E_INVALID_MESH, "the mesh has ", nt, " triangles: a closed surface needs at least 4");

  static const char* axis[3] = {"x", "y", "z"};
  for (std::size_t v = 0; v < nv; ++v)
    for (int c = 0; c < 3; ++c)
      if (!std::isfinite(data.xyz[3 * v + c]))
        fail(ASM_E_INVALID_MESH, "vertex ", v, " has a non-finite coordinate (", axis[c], " = ",
             data.xyz[3 * v + c], ")");

  std::vector<char> used(nv, 0);
  for (std::size_t t = 0; t < nt; ++t) {
    for (int k = 0; k < 3; ++k) {
      const std::int64_t i = data.tri[3 * t + k];
      if (i < 0 || static_cast<std::size_t>(i) >= nv)
        fail(ASM_E_INVALID_MESH, "triangle ", t, " (corner ", k, ") uses vertex ", i,
             ", but vertices are numbered 0..", nv - 1);
      used[i] = 1;
    }
    const index_t a = data.tri[3 * t], b = data.tri[3 * t + 1], c = data.tri[3 * t + 2];
    if (a == b || b == c || a == c)
      fail(ASM_E_INVALID_MESH, "triangle ", t, " is degenerate: it uses vertex ",
           (a == b || a == c) ? a : b, " twice (", a, ", ", b, ", ", c, ")");
  }
  for (std::size_t v = 0; v < nv; ++v)
    if (!used[v]) fail(ASM_E_INVALID_MESH, "vertex ", v, " is not used by any triangle");

  for (const FieldData& f : data.fields) check_field(f, nv);

  SurfaceMesh m;
  m.pos_.resize(nv);
  for (std::size_t v = 0; v < nv; ++v)
    m.pos_[v] = Vec3(data.xyz[3 * v], data.xyz[3 * v + 1], data.xyz[3 * v + 2]);
  m.corner_ = std::move(data.tri);
  for (std::size_t t = 0; t < nt; ++t) {
    if (m.face_degenerate(static_cast<index_t>(t)))
      fail(ASM_E_INVALID_MESH, "triangle ", t, " is degenerate: its area is zero (vertices ",
           m.corner_[3 * t], ", ", m.corner_[3 * t + 1], ", ", m.corner_[3 * t + 2],
           " are collinear or coincide)");
  }
  m.fields_ = std::move(data.fields);
  m.metadata_ = std::move(data.metadata);
  m.build_connectivity();
  return m;
}

void SurfaceMesh::build_connectivity() {
  const index_t nv = vertex_slots();
  const index_t nt = face_slots();
  const index_t nh = 3 * nt;

  // Duplicate triangles (same three vertices in any order).
  {
    std::vector<std::pair<std::array<index_t, 3>, index_t>> tris(nt);
    for (index_t t = 0; t < nt; ++t) {
      std::array<index_t, 3> s = {corner_[3 * t], corner_[3 * t + 1], corner_[3 * t + 2]};
      std::sort(s.begin(), s.end());
      tris[t] = {s, t};
    }
    std::sort(tris.begin(), tris.end());
    for (index_t i = 1; i < nt; ++i)
      if (tris[i].first == tris[i - 1].first)
        fail(ASM_E_INVALID_MESH, "triangles ", tris[i - 1].second, " and ", tris[i].second,
             " are duplicates (vertices ", tris[i].first[0], ", ", tris[i].first[1], ", ",
             tris[i].first[2], ")");
  }

  // Undirected edges: each must be used by exactly two triangles, in
  // opposite directions.
  std::vector<std::pair<std::uint64_t, index_t>> und(nh);
  for (index_t h = 0; h < nh; ++h) {
    const index_t a = from(h), b = to(h);
    und[h] = {edge_key(std::min(a, b), std::max(a, b)), h};
  }
  std::sort(und.begin(), und.end());
  twin_.assign(nh, kInvalid);
  for (index_t i = 0; i < nh;) {
    index_t j = i;
    while (j < nh && und[j].first == und[i].first) ++j;
    const index_t h0 = und[i].second;
    const index_t a = std::min(from(h0), to(h0)), b = std::max(from(h0), to(h0));
    if (j - i == 1)
      fail(ASM_E_INVALID_MESH, "edge (", a, ", ", b, ") belongs to triangle ", face_of(h0),
           " only: the surface is not closed (open boundary)");
    if (j - i > 2)
      fail(ASM_E_INVALID_MESH, "edge (", a, ", ", b, ") is non-manifold: it is shared by ", j - i,
           " triangles (", face_of(und[i].second), ", ", face_of(und[i + 1].second), ", ",
           face_of(und[i + 2].second), j - i > 3 ? ", ..." : "", ")");
    const index_t h1 = und[i + 1].second;
    if (from(h0) == from(h1))
      fail(ASM_E_INVALID_MESH, "triangles ", face_of(h0), " and ", face_of(h1),
           " are inconsistently oriented: both run along edge ", from(h0), " -> ", to(h0),
           " in the same direction");
    twin_[h0] = h1;
    twin_[h1] = h0;
    i = j;
  }

  out_.assign(nv, kInvalid);
  valence_.assign(nv, 0);
  for (index_t h = 0; h < nh; ++h) {
    out_[from(h)] = h;
    ++valence_[from(h)];
  }
  // Every vertex star must be a single fan.
  for (index_t v = 0; v < nv; ++v) {
    if (out_[v] == kInvalid) continue;
    int n = 0;
    for_each_outgoing(v, [&](index_t) { ++n; });
    if (n != valence_[v])
      fail(ASM_E_INVALID_MESH, "vertex ", v,
           " is non-manifold: its triangles form more than one fan (", n, " of its ", valence_[v],
           " triangles are connected around it)");
  }
  live_vertices_ = nv;
  live_faces_ = nt;
  free_faces_.clear();
  recompute_surfaces();

  const std::vector<double> vols = volumes();
  for (index_t s = 0; s < surface_count_; ++s) {
    const double vol = vols[static_cast<std::size_t>(s)];
    const index_t first =
        static_cast<index_t>(std::find(surface_.begin(), surface_.end(), s) - surface_.begin());
    if (!(vol > 0.0))
      fail(ASM_E_INVALID_MESH, "surface ", s, " (the one containing vertex ", first,
           ") encloses a ", vol < 0 ? "negative" : "zero", " volume (", vol,
           vol < 0 ? "): its triangles are oriented inward; reverse their vertex order"
                   : "): it is flat or degenerate");
  }
}

MeshData SurfaceMesh::to_data() const {
  MeshData d;
  std::vector<index_t> map(pos_.size(), kInvalid);
  index_t n = 0;
  for (index_t v = 0; v < vertex_slots(); ++v)
    if (!vertex_deleted(v)) map[v] = n++;
  d.xyz.reserve(3 * static_cast<std::size_t>(n));
  for (index_t v = 0; v < vertex_slots(); ++v)
    if (map[v] != kInvalid) d.xyz.insert(d.xyz.end(), {pos_[v].x(), pos_[v].y(), pos_[v].z()});
  d.tri.reserve(3 * static_cast<std::size_t>(live_faces_));
  for (index_t f = 0; f < face_slots(); ++f)
    if (!face_deleted(f))
      for (int k = 0; k < 3; ++k) d.tri.push_back(map[corner_[3 * f + k]]);
  for (const FieldData& f : fields_) {
    FieldData g{f.name, f.components, f.flags, {}};
    g.values.reserve(static_cast<std::size_t>(n) * f.components);
    for (index_t v = 0; v < vertex_slots(); ++v)
      if (map[v] != kInvalid)
        g.values.insert(g.values.end(), f.values.begin() + std::size_t(v) * f.components,
                        f.values.begin() + std::size_t(v + 1) * f.components);
    d.fields.push_back(std::move(g));
  }
  d.metadata = metadata_;
  return d;
}

bool SurfaceMesh::face_degenerate(index_t f) const {
  const Vec3& p0 = pos_[corner_[3 * f]];
  const Vec3& p1 = pos_[corner_[3 * f + 1]];
  const Vec3& p2 = pos_[corner_[3 * f + 2]];
  const double lmax2 =
      std::max({(p1 - p0).squaredNorm(), (p2 - p1).squaredNorm(), (p0 - p2).squaredNorm()});
  return !(face_area_vector(f).norm() > 1e-14 * lmax2);
}

void SurfaceMesh::set_positions_checked(const double* xyz) {
  static const char* axis[3] = {"x", "y", "z"};
  std::vector<Vec3> p(pos_.size());
  for (std::size_t v = 0; v < pos_.size(); ++v) {
    for (int c = 0; c < 3; ++c)
      if (!std::isfinite(xyz[3 * v + c]))
        fail(ASM_E_INVALID_ARGUMENT, "vertex ", v, " has a non-finite coordinate (", axis[c], " = ",
             xyz[3 * v + c], ")");
    p[v] = Vec3(xyz[3 * v], xyz[3 * v + 1], xyz[3 * v + 2]);
  }
  p.swap(pos_);
  try {
    for (index_t f = 0; f < face_slots(); ++f) {
      if (face_deleted(f)) continue;
      if (face_degenerate(f))
        fail(ASM_E_INVALID_MESH, "the new positions make triangle ", f,
             " degenerate (zero area; vertices ", corner_[3 * f], ", ", corner_[3 * f + 1], ", ",
             corner_[3 * f + 2], ")");
    }
    const std::vector<double> vols = volumes();
    for (index_t s = 0; s < surface_count_; ++s) {
      const double vol = vols[static_cast<std::size_t>(s)];
      if (!(vol > 0.0))
        fail(ASM_E_INVALID_MESH, "the new positions turn surface ", s, " inside out (volume ", vol,
             ")");
    }
  } catch (...) {
    p.swap(pos_);
    throw;
  }
}

bool SurfaceMesh::is_compact() const {
  return live_vertices_ == vertex_slots() && live_faces_ == face_slots();
}

// ---------------------------------------------------------------- queries ---

void SurfaceMesh::one_ring(index_t v, std::vector<index_t>& out) const {
  out.clear();
  for_each_outgoing(v, [&](index_t h) { out.push_back(to(h)); });
}

index_t SurfaceMesh::find_halfedge(index_t a, index_t b) const {
  if (out_[a] < 0) return kInvalid;
  index_t found = kInvalid;
  for_each_outgoing(a, [&](index_t h) {
    if (to(h) == b) found = h;
  });
  return found;
}

Vec3 SurfaceMesh::face_area_vector(index_t f) const {
  const Vec3& p0 = pos_[corner_[3 * f]];
  return (pos_[corner_[3 * f + 1]] - p0).cross(pos_[corner_[3 * f + 2]] - p0);
}

double SurfaceMesh::area(index_t surface) const {
  double a = 0.0;
  for (index_t f = 0; f < face_slots(); ++f)
    if (!face_deleted(f) && (surface < 0 || surface_[corner_[3 * f]] == surface)) a += face_area(f);
  return a;
}

double SurfaceMesh::volume(index_t surface) const {
  double v = 0.0;
  for (index_t f = 0; f < face_slots(); ++f)
    if (!face_deleted(f) && (surface < 0 || surface_[corner_[3 * f]] == surface)) {
      const Vec3& p0 = pos_[corner_[3 * f]];
      v += p0.dot(pos_[corner_[3 * f + 1]].cross(pos_[corner_[3 * f + 2]]));
    }
  return v / 6.0;
}

std::vector<double> SurfaceMesh::volumes() const {
  std::vector<double> v(static_cast<std::size_t>(surface_count_), 0.0);
  for (index_t f = 0; f < face_slots(); ++f)
    if (!face_deleted(f)) {
      const Vec3& p0 = pos_[corner_[3 * f]];
      v[static_cast<std::size_t>(surface_[corner_[3 * f]])] +=
          p0.dot(pos_[corner_[3 * f + 1]].cross(pos_[corner_[3 * f + 2]]));
    }
  for (double& x : v) x /= 6.0;
  return v;
}

Vec3 SurfaceMesh::centroid(index_t surface) const {
  // Volume centroid as a sum over tetrahedra (origin, triangle); the
  // reference point is shifted to a vertex of the surface for accuracy.
  Vec3 ref = Vec3::Zero();
  for (index_t v = 0; v < vertex_slots(); ++v)
    if (!vertex_deleted(v) && (surface < 0 || surface_[v] == surface)) {
      ref = pos_[v];
      break;
    }
  double vol = 0.0;
  Vec3 c = Vec3::Zero();
  for (index_t f = 0; f < face_slots(); ++f)
    if (!face_deleted(f) && (surface < 0 || surface_[corner_[3 * f]] == surface)) {
      const Vec3 a = pos_[corner_[3 * f]] - ref, b = pos_[corner_[3 * f + 1]] - ref,
                 d = pos_[corner_[3 * f + 2]] - ref;
      const double w = a.dot(b.cross(d));
      vol += w;
      c += w * (a + b + d);
    }
  return vol != 0.0 ? Vec3(ref + c / (4.0 * vol)) : ref;
}

void SurfaceMesh::recompute_surfaces() {
  const index_t nf = face_slots();
  std::vector<index_t> face_label(nf, kInvalid);
  std::vector<index_t> stack;
  std::vector<index_t> min_vertex;
  index_t n = 0;
  for (index_t f0 = 0; f0 < nf; ++f0) {
    if (face_deleted(f0) || face_label[f0] != kInvalid) continue;
    index_t vmin = corner_[3 * f0];
    face_label[f0] = n;
    stack.assign(1, f0);
    while (!stack.empty()) {
      const index_t f = stack.back();
      stack.pop_back();
      for (int k = 0; k < 3; ++k) {
        vmin = std::min(vmin, corner_[3 * f + k]);
        const index_t g = face_of(twin_[3 * f + k]);
        if (face_label[g] == kInvalid) {
          face_label[g] = n;
          stack.push_back(g);
        }
      }
    }
    min_vertex.push_back(vmin);
    ++n;
  }
  // Number the components by their lowest vertex index.
  std::vector<index_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](index_t a, index_t b) { return min_vertex[a] < min_vertex[b]; });
  std::vector<index_t> rank(n);
  for (index_t i = 0; i < n; ++i) rank[order[i]] = i;
  surface_.assign(pos_.size(), kInvalid);
  for (index_t f = 0; f < nf; ++f)
    if (!face_deleted(f))
      for (int k = 0; k < 3; ++k) surface_[corner_[3 * f + k]] = rank[face_label[f]];
  surface_count_ = n;
}

FieldData* SurfaceMesh::find_field(const std::string& name) {
  for (FieldData& f : fields_)
    if (f.name == name) return &f;
  return nullptr;
}

const FieldData* SurfaceMesh::find_field(const std::string& name) const {
  for (const FieldData& f : fields_)
    if (f.name == name) return &f;
  return nullptr;
}

}  // namespace asmesh
