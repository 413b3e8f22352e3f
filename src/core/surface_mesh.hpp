// SurfaceMesh: one or more closed, oriented, manifold triangulated surfaces
// with named per-vertex fields.
//
// Connectivity is an implicit half-edge structure on triangles: half-edge
// h = 3 f + k is the k-th edge of face f, running from corner k to corner
// k+1 (mod 3). Only the corner vertices and the opposite half-edge are
// stored; next/prev/face are arithmetic. Each vertex keeps one outgoing
// half-edge, which gives O(1) steps around its one ring. Local topological
// operations (flip, splits, vertex removal) all go through one primitive,
// replace_faces(), which swaps a small patch of triangles for another with
// the same boundary and re-links the twins. Deleted faces and vertices are
// marked and reused or dropped by compact().
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/mesh_data.hpp"

namespace asmesh {

using Vec3 = Eigen::Vector3d;
using index_t = std::int32_t;
constexpr index_t kInvalid = -1;

class SurfaceMesh {
 public:
  SurfaceMesh() = default;

  /// Validates arrays (see asm_mesh_create in asmesh.h for every rule) and
  /// builds the connectivity. Throws Error(ASM_E_INVALID_MESH, ...) naming
  /// the first offending element, or ASM_E_LIMIT past max_vertices.
  static SurfaceMesh from_data(MeshData data, std::size_t max_vertices);

  /// The same surfaces renumbered: live vertex v becomes vertex_map[v]
  /// (a bijection onto 0 .. vertex_count() - 1), and new face j is old face
  /// faces[j].first with its corners rotated left by faces[j].second (one
  /// entry per live face). The result equals from_data() of the permuted
  /// arrays -- half-edges, outgoing half-edges, surface ids, fields -- without
  /// its validation and sorting (the mesh is valid already).
  SurfaceMesh renumbered(const std::vector<index_t>& vertex_map,
                         const std::vector<std::pair<index_t, int>>& faces) const;

  /// Arrays of the live elements, in compact order (call compact() first to
  /// keep indices identical).
  MeshData to_data() const;

  // ---- sizes (including deleted slots until compact()) --------------------
  index_t vertex_slots() const { return static_cast<index_t>(pos_.size()); }
  index_t face_slots() const { return static_cast<index_t>(corner_.size() / 3); }
  index_t vertex_count() const { return live_vertices_; }
  index_t face_count() const { return live_faces_; }
  index_t surface_count() const { return surface_count_; }
  bool vertex_deleted(index_t v) const { return out_[v] == kInvalid; }
  bool face_deleted(index_t f) const {
    return corner_[3 * static_cast<std::size_t>(f)] == kInvalid;
  }
  bool is_compact() const;

  // ---- half-edge arithmetic -----------------------------------------------
  static index_t face_of(index_t h) { return h / 3; }
  static index_t next(index_t h) { return h - h % 3 + (h % 3 + 1) % 3; }
  static index_t prev(index_t h) { return h - h % 3 + (h % 3 + 2) % 3; }
  static index_t halfedge(index_t f, int k) { return 3 * f + k; }
  index_t from(index_t h) const { return corner_[h]; }
  index_t to(index_t h) const { return corner_[next(h)]; }
  index_t opposite(index_t h) const { return twin_[h]; }
  /// One outgoing half-edge of v.
  index_t outgoing(index_t v) const { return out_[v]; }
  /// The next outgoing half-edge of from(h) around it (counter-clockwise
  /// seen from outside).
  index_t rotate(index_t h) const { return twin_[prev(h)]; }
  index_t corner(index_t f, int k) const { return corner_[3 * f + k]; }

  /// Calls fn(h) for every outgoing half-edge of v (to(h) is a neighbour),
  /// counter-clockwise.
  template <class Fn>
  void for_each_outgoing(index_t v, Fn&& fn) const {
    const index_t start = out_[v];
    index_t h = start;
    do {
      fn(h);
      h = rotate(h);
    } while (h != start);
  }
  /// Number of neighbours (coordination number Nc); kept with the
  /// connectivity (0 for a deleted vertex).
  int valence(index_t v) const { return valence_[v]; }
  /// Neighbours of v in counter-clockwise order.
  void one_ring(index_t v, std::vector<index_t>& out) const;
  /// Half-edge from a to b, or kInvalid if they are not joined.
  index_t find_halfedge(index_t a, index_t b) const;

  // ---- geometry -----------------------------------------------------------
  const Vec3& position(index_t v) const { return pos_[v]; }
  void set_position(index_t v, const Vec3& p) { pos_[v] = p; }
  const std::vector<Vec3>& positions() const { return pos_; }
  /// Replaces every position (xyz interleaved, vertex_slots() of them) after
  /// checking finiteness, triangle areas and surface volumes; throws
  /// Error(ASM_E_INVALID_MESH or ASM_E_INVALID_ARGUMENT) and leaves the mesh
  /// unchanged on failure.
  void set_positions_checked(const double* xyz);
  std::vector<Vec3>& positions() { return pos_; }
  /// (x1 - x0) x (x2 - x0): twice the area along the outward normal.
  Vec3 face_area_vector(index_t f) const;
  double face_area(index_t f) const { return 0.5 * face_area_vector(f).norm(); }
  /// asm_mesh_create's rule: the area vector no longer than 1e-14 times the
  /// longest edge squared (or not finite).
  bool face_degenerate(index_t f) const;
  /// Area, volume, centroid of one surface (or all, surface < 0).
  double area(index_t surface) const;
  double volume(index_t surface) const;
  /// volume(s) of every surface s, indexed by surface id, in one sweep
  /// (each the same sum as volume(s)).
  std::vector<double> volumes() const;
  Vec3 centroid(index_t surface) const;

  // ---- surfaces -----------------------------------------------------------
  index_t surface_of(index_t v) const { return surface_[v]; }
  const std::vector<index_t>& surface_ids() const { return surface_; }
  /// Recomputes connected components (after splicing or joining); surfaces
  /// are numbered by their lowest vertex index.
  void recompute_surfaces();

  // ---- fields -------------------------------------------------------------
  std::vector<FieldData>& fields() { return fields_; }
  const std::vector<FieldData>& fields() const { return fields_; }
  FieldData* find_field(const std::string& name);
  const FieldData* find_field(const std::string& name) const;
  std::map<std::string, std::string>& metadata() { return metadata_; }
  const std::map<std::string, std::string>& metadata() const { return metadata_; }

  // ---- local topological operations (the remesher's toolbox) ---------------
  /// Adds an isolated vertex (fields zero-filled); connect it with
  /// replace_faces(). Returns its index.
  index_t add_vertex(const Vec3& p, index_t surface);
  /// Replaces the faces `old_faces` (a patch whose boundary is a set of
  /// half-edges) by the triangles `new_tris` (vertex triples). Every edge of
  /// the new triangles must either be interior to the new patch (used twice,
  /// in opposite directions) or be a boundary edge of the old patch, in the
  /// same direction; otherwise nothing changes and false is returned.
  /// Vertices of the old patch that the new one no longer uses are deleted.
  /// Returns true and appends the indices of the new faces to `created` (if
  /// non-null) on success.
  bool replace_faces(const std::vector<index_t>& old_faces,
                     const std::vector<std::array<index_t, 3>>& new_tris,
                     std::vector<index_t>* created = nullptr);
  /// True if flipping the edge of h keeps the mesh manifold (the new edge
  /// does not exist yet and both end vertices keep valence >= 3).
  bool can_flip(index_t h) const;
  /// Replaces edge (a,b) of faces (a,b,c),(b,a,d) by edge (c,d).
  bool flip(index_t h);
  /// Inserts a vertex at p on the edge of h, splitting both faces in two.
  /// Returns the new vertex.
  index_t split_edge(index_t h, const Vec3& p);
  /// Splits face f into four with new vertices at p[k] on edge k (corner k to
  /// k+1); each neighbour across those edges is split in two (the paper's
  /// three-node addition, Fig. 10). Returns the three new vertices.
  std::array<index_t, 3> split_face_4(index_t f, const std::array<Vec3, 3>& p);
  /// Removes vertex v and fills its star polygon with the triangles `fill`
  /// (vertex triples over the one ring; Nc - 2 of them). Fails (false,
  /// unchanged) if `fill` does not exactly cover the polygon.
  bool remove_vertex(index_t v, const std::vector<std::array<index_t, 3>>& fill);
  /// Drops deleted vertices and faces; returns old-to-new vertex indices
  /// (kInvalid for deleted ones). Fields and surfaces follow.
  std::vector<index_t> compact();

  /// Full consistency check of the connectivity (for tests and debug
  /// builds): twins, outgoing half-edges, fans, surfaces. Returns "" if all
  /// is well, else a description of the first problem.
  std::string check_consistency() const;

 private:
  void build_connectivity();  // throws Error naming the offending element
  void drop_pending_vertices(index_t first);
  static constexpr index_t kPending = -2;  // out_ of an added, unconnected vertex

  std::vector<Vec3> pos_;
  std::vector<index_t> corner_;   // 3 per face; kInvalid in slot 0 if deleted
  std::vector<index_t> twin_;     // per half-edge
  std::vector<index_t> out_;      // per vertex; kInvalid if deleted
  std::vector<index_t> surface_;  // per vertex
  std::vector<index_t> valence_;  // per vertex: its corners (= neighbours: one fan, closed)
  std::vector<index_t> free_faces_;
  index_t live_vertices_ = 0;
  index_t live_faces_ = 0;
  index_t surface_count_ = 0;
  std::vector<FieldData> fields_;
  std::map<std::string, std::string> metadata_;
};

}  // namespace asmesh
