// Mesh quality against the optimal edge lengths of a resolution alpha:
// the measures the remesher's tests, asm_mesh_quality and `asmesh info
// --alpha` report. The targets are those of the mesh's own surface, as a
// restructuring of it would compute them: local fits at its nodes
// (FrozenSurface), L and rho0 (eq. 5-8, 14), l0' and l0 (A.2-A.5).
#pragma once

#include <vector>

#include "core/surface_mesh.hpp"
#include "remesh/length_scale.hpp"
#include "remesh/targets.hpp"

namespace asmesh {

struct MeshQuality {
  index_t vertices = 0, triangles = 0;
  long edges = 0;
  /// l / l0 over the edges, l0 of eq. (A.4); std is the population standard
  /// deviation (divided by the number of edges).
  double edge_ratio_mean = 0, edge_ratio_std = 0, edge_ratio_min = 0, edge_ratio_max = 0;
  double min_angle_deg = 180, max_angle_deg = 0;  ///< over all triangle corners
  double energy = 0;                              ///< eq. (1): 1/2 sum over edges of (l - l0)^2
  double target_nodes = 0;  ///< integral of rho0 over the mesh (node areas), Sec. 2.1
  /// valence[k] = number of nodes with Nc = k (size max_valence + 1).
  std::vector<long> valence;
  double frac_valence_5_7 = 0;  ///< fraction of nodes with 5 <= Nc <= 7
  int max_valence = 0;
};

/// Statistics of `mesh` (compact) against given targets.
MeshQuality measure_quality(const SurfaceMesh& mesh, const Targets& targets,
                            const std::vector<double>& rho0);

/// The whole chain: fits on `mesh` itself, L and rho0 with `options`, the
/// targets, then the statistics. Throws Error(ASM_E_INVALID_MESH) where a
/// fit fails (as FrozenSurface).
MeshQuality measure_quality(const SurfaceMesh& mesh, const LengthScaleOptions& options);

}  // namespace asmesh
