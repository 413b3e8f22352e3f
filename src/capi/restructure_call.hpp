// The C layer's restructuring: the mesh's length-scale callbacks (called
// here, on the calling thread) feeding asmesh::restructure(). Shared by
// asm_restructure and asm_step.
#pragma once

#include "capi/guard.hpp"
#include "remesh/restructure.hpp"

namespace asmesh::capi {

/// Per-vertex-slot user length scale: min over the mesh's callbacks (+inf
/// where none bounds it), or empty when the mesh has no callback. Throws
/// Error(ASM_E_CALLBACK) naming the callback and vertex for a non-zero
/// return, a length <= 0 or NaN.
std::vector<double> user_length_scales(const asm_mesh& mesh);

/// Restructures mesh.mesh with the callbacks' length scales (strong
/// guarantee as restructure(); on ASM_E_NOT_CONVERGED the restructured mesh
/// is swapped in and *report_on_failure filled). Keeps mesh.warm_velocity
/// consistent: carried to the new nodes when it was set.
RestructureReport restructure_mesh(asm_mesh& mesh, const Params& params,
                                   RestructureReport* report_on_failure);

/// Copies a report into the C struct, at most out->struct_size bytes.
void fill_restructure_report(asm_restructure_report* out, const RestructureReport& r);

}  // namespace asmesh::capi
