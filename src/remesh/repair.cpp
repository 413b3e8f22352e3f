#include "remesh/repair.hpp"

#include <Eigen/Geometry>
#include <vector>

#include "core/error.hpp"
#include "remesh/features.hpp"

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

}  // namespace

long repair_valence(SurfaceMesh& mesh, bool keep_shape) {
  // 12 nodes (the icosahedron) is the least a closed surface with Nc >= 5 can have.
  std::vector<index_t> count(static_cast<std::size_t>(mesh.surface_count()), 0);
  for (index_t v = 0; v < mesh.vertex_slots(); ++v)
    if (!mesh.vertex_deleted(v)) ++count[mesh.surface_of(v)];
  for (index_t s = 0; s < mesh.surface_count(); ++s)
    if (count[s] < 12)
      fail(ASM_E_INVALID_MESH, "surface ", s, " has ", count[s],
           " nodes: at least 12 are needed for every node to have 5 or more neighbours, which "
           "the local surface fits require (refine the input)");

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

}  // namespace asmesh
