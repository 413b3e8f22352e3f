// The C layer's restructuring: the mesh's length-scale callbacks (called
// here, on the calling thread) feeding asmesh::restructure(). Shared by
// asm_restructure and asm_step.
#pragma once

#include "capi/guard.hpp"
#include "remesh/restructure.hpp"

namespace asmesh::capi {

/// What the length-scale callbacks (and asm_mesh_geometry's NORMALS,
/// CURVATURES, MEAN_CURVATURE) see, per vertex slot: positions (3 n), unit
/// outward normals (3 n) and kmin, kmax (2 n) from compute_vertex_geometry,
/// where the fit is usable (converged, or finite but not converged: the
/// fits FrozenSurface accepts); where it failed, the normalised
/// area-weighted normal and curvatures 0.
struct HostGeometry {
  std::vector<double> xyz, normals, curvatures;
};
HostGeometry host_geometry(const SurfaceMesh& mesh);

/// Per-vertex-slot user length scale: min over the mesh's callbacks (+inf
/// where none bounds it), or empty when the mesh has no callback. Each
/// callback is called once with host_geometry() (where a vertex's fit
/// failed the restructuring itself then refuses the mesh with
/// ASM_E_INVALID_MESH unless the input repair fixes that vertex). Throws
/// Error(ASM_E_CALLBACK) naming the callback and vertex for a non-zero
/// return, a length <= 0 or NaN.
std::vector<double> user_length_scales(const asm_mesh& mesh);

/// Throws Error(ASM_E_INVALID_ARGUMENT) naming `what` if a report's
/// struct_size is below sizeof(size_t) or above kMaxReportSize (not a
/// struct_size at all: uninitialised memory). Call before changing anything.
constexpr std::size_t kMaxReportSize = 65536;
void check_struct_size(std::size_t struct_size, const char* what);

/// Restructures mesh.mesh with the callbacks' length scales (strong
/// guarantee as restructure(); on ASM_E_NOT_CONVERGED the restructured mesh
/// is swapped in and *report_on_failure filled). Keeps mesh.warm_velocity
/// consistent: carried to the new nodes when it was set. With max_rounds > 1
/// the call is repeated on its own output while a round changes more than
/// 1 % of the nodes or reaches its pass cap (remesh/restructure_rounds.hpp;
/// asm_restructure); the callbacks are called once, on the host's mesh, and
/// later rounds get their lengths interpolated; asm_step does one round.
RestructureReport restructure_mesh(asm_mesh& mesh, const Params& params,
                                   RestructureReport* report_on_failure, int max_rounds = 1);

/// Copies a report into the C struct, at most out->struct_size bytes
/// (check_struct_size first; out->struct_size is left as it was).
void fill_restructure_report(asm_restructure_report* out, const RestructureReport& r);

}  // namespace asmesh::capi
