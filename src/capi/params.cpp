// asm_params_*: typed setters keyed by an enum, with bounds (C-API.md rule 5).
#include "capi/guard.hpp"

using asmesh::capi::guarded;
using asmesh::capi::require;

namespace {

const asmesh::ParamSpec& spec_or_fail(int32_t key) {
  const asmesh::ParamSpec* s = asmesh::param_spec(key);
  if (!s) asmesh::fail(ASM_E_INVALID_ARGUMENT, "unknown parameter key ", key);
  return *s;
}

}  // namespace

extern "C" {

ASM_API asm_status asm_params_create(asm_params** out) {
  return guarded("asm_params_create", [&] {
    require(out, "out");
    *out = nullptr;
    *out = new asm_params();
  });
}

ASM_API asm_status asm_params_clone(asm_params** out, const asm_params* params) {
  return guarded("asm_params_clone", [&] {
    require(out, "out");
    *out = nullptr;
    require(params, "params");
    *out = new asm_params(*params);
  });
}

ASM_API void asm_params_destroy(asm_params* params) { delete params; }

ASM_API asm_status asm_params_set_double(asm_params* params, int32_t key, double value) {
  return guarded("asm_params_set_double", [&] {
    require(params, "params");
    params->p.set(key, value, ASM_PARAM_TYPE_DOUBLE);
  });
}

ASM_API asm_status asm_params_set_int(asm_params* params, int32_t key, int64_t value) {
  return guarded("asm_params_set_int", [&] {
    require(params, "params");
    const asmesh::ParamSpec& s = spec_or_fail(key);
    if (s.type == ASM_PARAM_TYPE_INT && (value < s.min || value > s.max))
      asmesh::fail(ASM_E_INVALID_ARGUMENT, "parameter '", s.name, "' = ", value,
                   " is outside its bounds [", static_cast<int64_t>(s.min), ", ",
                   static_cast<int64_t>(s.max), "]");
    params->p.set(key, static_cast<double>(value), ASM_PARAM_TYPE_INT);
  });
}

ASM_API asm_status asm_params_get_double(double* out, const asm_params* params, int32_t key) {
  return guarded("asm_params_get_double", [&] {
    require(out, "out");
    const asmesh::ParamSpec& s = spec_or_fail(key);
    if (s.type != ASM_PARAM_TYPE_DOUBLE)
      asmesh::fail(ASM_E_INVALID_ARGUMENT, "parameter '", s.name,
                   "' holds an integer: use asm_params_get_int");
    *out = asmesh::capi::params_or_default(params).get(key);
  });
}

ASM_API asm_status asm_params_get_int(int64_t* out, const asm_params* params, int32_t key) {
  return guarded("asm_params_get_int", [&] {
    require(out, "out");
    const asmesh::ParamSpec& s = spec_or_fail(key);
    if (s.type != ASM_PARAM_TYPE_INT)
      asmesh::fail(ASM_E_INVALID_ARGUMENT, "parameter '", s.name,
                   "' holds a double: use asm_params_get_double");
    *out = asmesh::capi::params_or_default(params).get_int(key);
  });
}

ASM_API asm_status asm_params_bounds(double* out_min, double* out_max, int32_t key) {
  return guarded("asm_params_bounds", [&] {
    require(out_min, "out_min");
    require(out_max, "out_max");
    const asmesh::ParamSpec& s = spec_or_fail(key);
    *out_min = s.min;
    *out_max = s.max;
  });
}

ASM_API asm_status asm_param_type(int32_t* out, int32_t key) {
  return guarded("asm_param_type", [&] {
    require(out, "out");
    *out = spec_or_fail(key).type;
  });
}

ASM_API const char* asm_param_name(int32_t key) {
  const asmesh::ParamSpec* s = asmesh::param_spec(key);
  return s ? s->name : nullptr;
}

}  // extern "C"
