// Spatial renumbering of the working mesh (docs/remesher.md, "O(N): memory
// locality"). Three-node additions append their nodes at the end of the
// vertex arrays, so after bulk refinement a node's neighbours lie far apart
// in memory and every relaxation step, projection and count misses the
// caches on large meshes. Renumbering the vertices along a Morton (Z-order)
// curve of their positions, and the faces by their corners, restores
// locality. Each surface keeps its id (its nodes stay one block, in the
// order of the ids). Deterministic (no threads).
#pragma once

#include <vector>

#include "core/surface_mesh.hpp"

namespace asmesh {

/// Renumbers `mesh` (compacting it) in Morton order of the vertex positions;
/// fields follow. Returns old slot -> new index (kInvalid for deleted
/// slots; the identity, with the mesh untouched, if it is compact and
/// already in that order), or an empty vector (mesh unchanged) if the mesh
/// could not be rebuilt (a transiently degenerate triangle).
std::vector<index_t> reorder_spatially(SurfaceMesh& mesh);

}  // namespace asmesh
