// Status strings, the thread-local last error, versions, logging, memory.
#include <cstdlib>
#include <string>

#include "capi/guard.hpp"
#include "core/field_rules.hpp"
#include "core/log.hpp"

namespace {
thread_local std::string t_last_error;
}

namespace asmesh::capi {

asm_status set_error(const char* function, asm_status status, const std::string& message) {
  try {
    std::string text = std::string(function) + ": " + message;
    // Log first: a callback that calls into asmesh must not leave its own
    // error in place of this one.
    log_message(ASM_LOG_DEBUG, text);
    t_last_error = std::move(text);
  } catch (...) {
    // Out of memory while recording the message: keep the status.
  }
  return status;
}

void require_name(const char* name, const char* what, bool allow_reserved) {
  require(name, what);
  const std::string why = name_problem(name, allow_reserved);
  if (!why.empty()) fail(ASM_E_INVALID_ARGUMENT, what, " '", name, "' is not valid: ", why);
}

ReadLimits read_limits(const Params& p) {
  ReadLimits l;
  l.max_vertices = static_cast<std::size_t>(p.get_int(ASM_PARAM_MAX_VERTICES));
  l.max_triangles = 2 * l.max_vertices + 16;
  return l;
}

}  // namespace asmesh::capi

extern "C" {

ASM_API const char* asm_status_string(asm_status status) {
  switch (status) {
    case ASM_OK:
      return "ASM_OK";
    case ASM_E_INVALID_ARGUMENT:
      return "ASM_E_INVALID_ARGUMENT";
    case ASM_E_INVALID_MESH:
      return "ASM_E_INVALID_MESH";
    case ASM_E_IO:
      return "ASM_E_IO";
    case ASM_E_FORMAT:
      return "ASM_E_FORMAT";
    case ASM_E_OUT_OF_MEMORY:
      return "ASM_E_OUT_OF_MEMORY";
    case ASM_E_CALLBACK:
      return "ASM_E_CALLBACK";
    case ASM_E_NOT_CONVERGED:
      return "ASM_E_NOT_CONVERGED";
    case ASM_E_UNSUPPORTED:
      return "ASM_E_UNSUPPORTED";
    case ASM_E_INTERNAL:
      return "ASM_E_INTERNAL";
    case ASM_E_LIMIT:
      return "ASM_E_LIMIT";
    case ASM_E_NOT_FOUND:
      return "ASM_E_NOT_FOUND";
    default:
      return "ASM_E_UNKNOWN_STATUS";
  }
}

ASM_API const char* asm_last_error(void) { return t_last_error.c_str(); }

ASM_API uint32_t asm_version(void) { return ASM_VERSION; }

ASM_API const char* asm_version_string(void) { return ASM_VERSION_STRING; }

ASM_API void asm_free(void* ptr) { std::free(ptr); }

ASM_API void asm_set_log_callback(asm_log_fn fn, int32_t max_level, void* user_data) {
  asmesh::set_log_sink(fn, max_level, user_data);
}

}  // extern "C"
