// cpp.fuzz_regressions_test: the inputs under tests/data/fuzz-regressions/
// that once made a libFuzzer harness (tests/fuzz) fail. Each is read again
// through the public C API and must give the clean error listed here: the
// status, a message naming the problem, no handle, and a message that is
// printable and bounded. Every file of the reader directories must be
// listed (a new finding cannot be dropped in without its expectation).
// tools/run-fuzz.sh also runs every file through its harness, under ASan
// and UBSan, before fuzzing.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "asmesh/asmesh.h"

namespace {

namespace fs = std::filesystem;

const std::string kDir = std::string(ASMESH_TEST_DATA) + "/fuzz-regressions";

struct Case {
  const char* dir;   // harness: fuzz_read_obj, _off, _ply, _draco, fuzz_decode
  const char* file;  // the input, as the harness saved it (renamed)
  asm_status status;
  const char* says;  // part of the message
};

// One row per finding; docs/reliability.md (Fuzzing) tells each story.
const Case kCases[] = {
    // A control character (0x17) inside an element name went raw into the
    // message; names from files are now printed with \xNN escapes.
    {"fuzz_read_ply", "control_char_in_element_name.ply", ASM_E_FORMAT,
     "element 'vertex\\x1742': count '' is not a non-negative integer"},
    // "comment asmesh meta KEY VALUE" took raw zero bytes (and %00) in the
    // value: the mesh then held metadata that no C string can return
    // (asm_mesh_get_metadata would cut it) and exact Draco encoding refused.
    {"fuzz_read_ply", "zero_bytes_in_metadata_value_2.ply", ASM_E_FORMAT,
     ":7: asmesh meta comment: the value of 'tim\\xff\\xff"},
    {"fuzz_read_ply", "zero_byte_in_metadata_value.ply", ASM_E_FORMAT,
     ":4: asmesh meta comment: the value of 'e' contains a zero byte"},
    // Two GENERIC attributes named asm_vertex_index: the last was taken for
    // the vertex order, the other became a field of that name, which exact
    // Draco then wrote as a second vertex order (decoding failed, or with a
    // permutation's values would silently reorder the vertices).
    {"fuzz_read_draco", "two_vertex_index_attributes.drc", ASM_E_FORMAT,
     "attributes 1 and 3 are both named 'asm_vertex_index'"},
    // Draco 1.5.5's edgebreaker decoder sized its tables by the header's
    // face count (~1.2e9 here, in 500 bytes): 4.7 GB asked for. The header
    // is now read first and held to the limits and to the data left.
    {"fuzz_read_draco", "edgebreaker_claims_1e9_faces.drc", ASM_E_FORMAT,
     "the Draco data claims 1179010630 edgebreaker symbols (at least one bit each), but only 194 "
     "bytes follow"},
    // The same through asm_mesh_decode, the field of that name with 3
    // components (the re-encoded mesh failed: "asm_vertex_index has 3
    // components").
    {"fuzz_decode", "vertex_index_name_twice_3_components.drc", ASM_E_FORMAT,
     "attributes 2 and 3 are both named 'asm_vertex_index'"},
};

int32_t format_of(const std::string& dir) {
  if (dir == "fuzz_read_obj") return ASM_FORMAT_OBJ;
  if (dir == "fuzz_read_off") return ASM_FORMAT_OFF;
  if (dir == "fuzz_read_ply") return ASM_FORMAT_PLY;
  if (dir == "fuzz_read_draco") return ASM_FORMAT_DRACO;
  return -1;  // fuzz_decode: asm_mesh_decode
}

std::vector<unsigned char> bytes_of(const std::string& path) {
  std::vector<unsigned char> out;
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return out;
  int c;
  while ((c = std::fgetc(f)) != EOF) out.push_back(static_cast<unsigned char>(c));
  std::fclose(f);
  return out;
}

TEST(FuzzRegressions, EveryReaderInputIsListed) {
  std::set<std::string> listed;
  for (const Case& c : kCases) listed.insert(std::string(c.dir) + "/" + c.file);
  for (const char* dir :
       {"fuzz_read_obj", "fuzz_read_off", "fuzz_read_ply", "fuzz_read_draco", "fuzz_decode"}) {
    const fs::path d = fs::path(kDir) / dir;
    if (!fs::exists(d)) continue;
    for (const auto& entry : fs::directory_iterator(d)) {
      const std::string key = std::string(dir) + "/" + entry.path().filename().string();
      EXPECT_TRUE(listed.count(key)) << key << " has no expectation in kCases";
    }
  }
}

TEST(FuzzRegressions, CleanErrors) {
  for (const Case& c : kCases) {
    SCOPED_TRACE(std::string(c.dir) + "/" + c.file);
    const std::string path = kDir + "/" + c.dir + "/" + c.file;
    const std::vector<unsigned char> before = bytes_of(path);
    ASSERT_FALSE(before.empty()) << "cannot read " << path;
    asm_mesh* mesh = reinterpret_cast<asm_mesh*>(&mesh);  // must be reset
    const int32_t format = format_of(c.dir);
    const asm_status st = format >= 0
                              ? asm_mesh_read(&mesh, path.c_str(), format, nullptr)
                              : asm_mesh_decode(&mesh, before.data(), before.size(), nullptr);
    const std::string msg = asm_last_error();
    EXPECT_EQ(st, c.status) << asm_status_string(st) << ": " << msg;
    EXPECT_EQ(mesh, nullptr);
    EXPECT_NE(msg.find(c.says), std::string::npos) << msg;
    EXPECT_LE(msg.size(), 2048u);
    for (const char ch : msg) {
      const unsigned char u = static_cast<unsigned char>(ch);
      EXPECT_TRUE(u >= 0x20 && u != 0x7f) << "control character " << int(u) << " in " << msg;
    }
    EXPECT_EQ(bytes_of(path), before);  // the file is left as it was
    if (st == ASM_OK) asm_mesh_destroy(mesh);
  }
}

}  // namespace
