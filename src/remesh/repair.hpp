// Input repair before freezing: the local fits need Nc >= 5 at every node
// (A.1.2), so nodes of valence 3 are removed and nodes of valence 4 get an
// edge by flipping an edge of their link (or are removed where no flip
// helps). Local folds (a node pushed through its ring) are removed first:
// the frozen surface would carry them as creases on which relaxed nodes
// stall (docs/remesher.md, "Nodes pushed through their ring"). Slivers
// (angles down to 1e-8 rad and zero-area triangles) and high-valence fans
// are left to the passes: reconnection (A.1) flips slivers away,
// subtraction and reconnection break fans up (docs/remesher.md, "Inputs
// from other tools").
#pragma once

#include "core/surface_mesh.hpp"

namespace asmesh {

/// Removes the nodes pushed through their ring (remove_pushed_through(),
/// unless that leaves a mesh it cannot raise: then without), then raises
/// every node to Nc >= 5 (flips and removals only: no node moves).
/// Returns the number of operations; throws Error(ASM_E_INVALID_MESH) saying
/// why if it cannot (e.g. a surface with fewer than 12 nodes). The mesh is
/// compacted on success. With `keep_shape` (ASM_PARAM_FEATURES, where the
/// input's polyhedron is the surface at its sharp edges) flips between
/// coplanar triangles and removals of nodes whose triangles are coplanar
/// come first, so that a flat piece of the polyhedron stays as it is;
/// where those do not suffice (a cone point: nothing is flat) flips and
/// removals follow that cross no sharp edge (triangles turning by more than
/// 60 degrees), and in the last sweeps any flip or removal (a kept node of
/// Nc 4 on a later round's bumpy sphere had no other: refusing was worse
/// than changing the polyhedron at one node).
long repair_valence(SurfaceMesh& mesh, bool keep_shape = false);

/// The first step of repair_valence(): removes every node pushed through
/// its ring (a triangle of its star facing against the sum of the star's
/// area vectors: a local fold, which would put a crease into the frozen
/// surface where relaxed nodes stall), filling the ring in the plane of its
/// vector area: as a subtraction does (best_fill) for Nc <= 7, by the
/// triangulation of largest least angle for Nc 8-16. With keep_shape only
/// where the star is flat. Returns the nodes removed; may leave Nc < 5.
long remove_pushed_through(SurfaceMesh& mesh, bool keep_shape = false);

}  // namespace asmesh
