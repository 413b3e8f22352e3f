// libFuzzer harness: asm_mesh_decode (in-memory Draco) on arbitrary bytes.
#include "fuzz_common.hpp"

namespace {
constexpr int32_t kMaxVertices = 100000;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static asm_params* params = fuzz::reader_params(kMaxVertices);
  if (size == 0) {
    // The empty buffer: a format error, whatever the data pointer.
    asm_mesh* mesh = nullptr;
    static const uint8_t none = 0;
    const asm_status st = asm_mesh_decode(&mesh, &none, 0, params);
    if (st != ASM_E_FORMAT || mesh != nullptr) fuzz::fuzz_fail("empty buffer", st);
    return 0;
  }
  // A private copy exactly as large as the input: ASan sees any read past it.
  std::vector<uint8_t> copy(data, data + size);
  asm_mesh* mesh = reinterpret_cast<asm_mesh*>(&params);  // must be reset
  const asm_status st = asm_mesh_decode(&mesh, copy.data(), copy.size(), params);
  if (std::memcmp(copy.data(), data, size) != 0) fuzz::fuzz_fail("decode wrote to its input");
  fuzz::check_read_result(st, mesh, kMaxVertices);
  return 0;
}
