// The one place where C++ meets the C ABI: every entry point runs its body
// through guarded(), which turns any exception into a status code and the
// thread-local last-error message. No exception ever leaves the library.
#pragma once

#include <new>
#include <string>
#include <utility>
#include <vector>

#include "core/error.hpp"
#include "core/mesh_data.hpp"
#include "core/params.hpp"
#include "core/surface_mesh.hpp"

/// A registered length-scale callback (asm_mesh_add_length_scale).
struct asm_length_scale_entry {
  asm_length_scale_fn fn = nullptr;
  void* user_data = nullptr;
};

struct asm_mesh {
  explicit asm_mesh(asmesh::SurfaceMesh m) : mesh(std::move(m)) {}
  asmesh::SurfaceMesh mesh;
  std::vector<asm_length_scale_entry> length_scales;  ///< at most ASM_MAX_LENGTH_SCALES
  double time = 0.0;                                   ///< simulation time (asm_step)
  /// The drop solver's last velocities, one xyz per vertex slot of `mesh`
  /// (warm start of the next step); empty when unknown. Reset whenever the
  /// vertex set changes other than through asm_step.
  std::vector<double> warm_velocity;
};

struct asm_params {
  asmesh::Params p;
};

namespace asmesh::capi {

/// Records `message` (prefixed by the function name) as the calling
/// thread's last error and logs it at ASM_LOG_DEBUG; returns status.
asm_status set_error(const char* function, asm_status status, const std::string& message);

template <class Body>
asm_status guarded(const char* function, Body&& body) noexcept {
  try {
    body();
    return ASM_OK;
  } catch (const Error& e) {
    return set_error(function, e.status(), e.what());
  } catch (const std::bad_alloc&) {
    return set_error(function, ASM_E_OUT_OF_MEMORY, "out of memory");
  } catch (const std::exception& e) {
    return set_error(function, ASM_E_INTERNAL, std::string("internal error: ") + e.what());
  } catch (...) {
    return set_error(function, ASM_E_INTERNAL, "internal error: unknown exception");
  }
}

/// Throws ASM_E_INVALID_ARGUMENT "argument 'name' is NULL" if p is null.
template <class T>
void require(const T* p, const char* name) {
  if (p == nullptr) fail(ASM_E_INVALID_ARGUMENT, "argument '", name, "' is NULL");
}

inline const Params& params_or_default(const asm_params* p) { return p ? p->p : default_params(); }

/// Checks `name` against the field/metadata naming rules.
void require_name(const char* name, const char* what, bool allow_reserved);

/// Limits for readers from the params' node cap.
ReadLimits read_limits(const Params& p);

}  // namespace asmesh::capi
