// asm_restructure and the mesh's length-scale callbacks
// (asm_mesh_add_length_scale, asm_mesh_clear_length_scales).
#include "capi/restructure_call.hpp"
#include "remesh/restructure_rounds.hpp"

using asmesh::fail;
using asmesh::capi::guarded;
using asmesh::capi::require;

extern "C" {

ASM_API asm_status asm_mesh_add_length_scale(asm_mesh* mesh, asm_length_scale_fn fn,
                                             void* user_data) {
  return guarded("asm_mesh_add_length_scale", [&] {
    require(mesh, "mesh");
    if (!fn) fail(ASM_E_INVALID_ARGUMENT, "argument 'fn' is NULL");
    if (mesh->length_scales.size() >= ASM_MAX_LENGTH_SCALES)
      fail(ASM_E_LIMIT, "the mesh holds ", mesh->length_scales.size(),
           " length-scale callbacks already, the most it may (ASM_MAX_LENGTH_SCALES = ",
           ASM_MAX_LENGTH_SCALES, ")");
    mesh->length_scales.push_back(asm_length_scale_entry{fn, user_data});
  });
}

ASM_API asm_status asm_mesh_clear_length_scales(asm_mesh* mesh) {
  return guarded("asm_mesh_clear_length_scales", [&] {
    require(mesh, "mesh");
    mesh->length_scales.clear();
  });
}

ASM_API asm_status asm_restructure(asm_mesh* mesh, const asm_params* params,
                                   asm_restructure_report* report) {
  return guarded("asm_restructure", [&] {
    require(mesh, "mesh");
    // The report is checked before anything changes.
    if (report) asmesh::capi::check_struct_size(report->struct_size, "report");
    asmesh::RestructureReport on_failure;
    try {
      const asmesh::RestructureReport r =
          asmesh::capi::restructure_mesh(*mesh, asmesh::capi::params_or_default(params),
                                         &on_failure, asmesh::kMaxRestructureRounds);
      if (report) asmesh::capi::fill_restructure_report(report, r);
    } catch (const asmesh::Error& e) {
      // Not converged: the restructured mesh is in place; say how far it got.
      if (e.status() == ASM_E_NOT_CONVERGED && report)
        asmesh::capi::fill_restructure_report(report, on_failure);
      throw;
    }
  });
}

}  // extern "C"
