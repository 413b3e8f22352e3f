// abi.header_cxx17: the public header compiled as strict C++17. Checks that
// the declarations have C linkage-compatible types and the right sizes.
#include "asmesh/asmesh.h"

#include <cstddef>
#include <cstdint>
#include <type_traits>

static_assert(std::is_same<asm_status, std::int32_t>::value, "asm_status is int32_t");
static_assert(ASM_OK == 0, "ASM_OK is 0");
static_assert(std::is_same<decltype(&asm_mesh_create),
                           asm_status (*)(asm_mesh**, const double*, std::size_t,
                                          const std::int32_t*, std::size_t)>::value,
              "asm_mesh_create signature");
static_assert(std::is_same<decltype(&asm_free), void (*)(void*)>::value, "asm_free");
static_assert(std::is_same<asm_log_fn, void (*)(std::int32_t, const char*, void*)>::value,
              "asm_log_fn");
static_assert(std::is_same<asm_radius_fn,
                           int (*)(double*, const double*, std::size_t, void*)>::value,
              "asm_radius_fn");

int abi_header_cxx17_use();
int abi_header_cxx17_use() {
  asm_mesh* m = nullptr;
  asm_status st = asm_mesh_create_sphere(&m, 1, 1.0, nullptr);
  std::size_t n = 0;
  st |= asm_mesh_vertex_count(&n, m);
  asm_mesh_destroy(m);
  asm_params* p = nullptr;
  st |= asm_params_create(&p);
  asm_params_destroy(p);
  return st == ASM_OK && asm_version() == ASM_VERSION ? 0 : 1;
}
