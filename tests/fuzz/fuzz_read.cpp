// libFuzzer harness: asm_mesh_read on arbitrary file contents, for the
// format given by FUZZ_FORMAT (ASM_FORMAT_OBJ, _OFF, _PLY or _DRACO; one
// executable per reader, see CMakeLists.txt). The input is the whole file,
// passed as a memfd path so that the reader's real file path runs.
#include "fuzz_common.hpp"

#ifndef FUZZ_FORMAT
#error "FUZZ_FORMAT must be one of the ASM_FORMAT_* readers"
#endif

namespace {
constexpr int32_t kMaxVertices = 100000;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static asm_params* params = fuzz::reader_params(kMaxVertices);
  const fuzz::MemFile file(data, size);
  asm_mesh* mesh = reinterpret_cast<asm_mesh*>(&params);  // must be reset
  const asm_status st = asm_mesh_read(&mesh, file.path(), FUZZ_FORMAT, params);
  fuzz::check_read_result(st, mesh, kMaxVertices);
  return 0;
}
