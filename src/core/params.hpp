// Parameters shared by the modules (remesher, solver, I/O). The C API's
// asm_params is a thin handle around Params; keys and bounds live here in
// one table so that every binding sees the same names, defaults and limits.
#pragma once

#include <array>
#include <cstdint>

#include "asmesh/asmesh.h"

namespace asmesh {

struct ParamSpec {
  std::int32_t key;
  const char* name;
  std::int32_t type;  // ASM_PARAM_TYPE_*
  double def, min, max;
  const char* doc;
};

/// The spec of a key, or nullptr if the key is unknown.
const ParamSpec* param_spec(std::int32_t key);

class Params {
 public:
  Params();
  double get(std::int32_t key) const { return v_[static_cast<std::size_t>(key)]; }
  std::int64_t get_int(std::int32_t key) const { return static_cast<std::int64_t>(get(key)); }
  /// Throws Error(ASM_E_INVALID_ARGUMENT) naming the parameter and its bounds.
  void set(std::int32_t key, double value, std::int32_t type_used);

 private:
  std::array<double, ASM_PARAM_COUNT_> v_{};
};

/// The defaults (for a NULL asm_params).
const Params& default_params();

}  // namespace asmesh
