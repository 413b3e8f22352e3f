// cpp.io_hostile_names_test: names and metadata from files that the C API
// could not represent or that would put control characters into messages
// (the class of problem fuzz_read_ply found, see docs/reliability.md):
//  - PLY "comment asmesh meta": zero bytes in keys or values (raw or %00)
//    are format errors naming the line;
//  - Draco geometry metadata of another encoder: keys with zero bytes are
//    dropped (as values with zero bytes were), the rest of the mesh is read;
//  - control characters in PLY element/property names and in Draco
//    attribute names appear in messages as \xNN.
// Through the public C API; foreign Draco files are made with Draco's API.
#include <draco/compression/encode.h>
#include <draco/mesh/mesh.h>
#include <draco/metadata/geometry_metadata.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "asmesh/asmesh.h"

namespace {

const double kTetXyz[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
const int32_t kTetTri[12] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};

std::string tmp_file(const std::string& name, const std::string& bytes) {
  const std::string path = std::string(ASMESH_TEST_TMP) + "/hostile_names_" + name;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  EXPECT_NE(f, nullptr) << path;
  if (f) {
    std::fwrite(bytes.data(), 1, bytes.size(), f);
    std::fclose(f);
  }
  return path;
}

void expect_printable(const std::string& msg) {
  for (const char ch : msg) {
    const unsigned char u = static_cast<unsigned char>(ch);
    EXPECT_TRUE(u >= 0x20 && u != 0x7f) << "control character " << int(u) << " in " << msg;
  }
  EXPECT_LE(msg.size(), 1024u);
}

// An ascii PLY tetrahedron with extra header lines and vertex properties.
std::string tet_ply(const std::string& comments, const std::string& extra_prop = "") {
  std::string s = "ply\nformat ascii 1.0\n" + comments + "element vertex 4\nproperty float x\n" +
                  "property float y\nproperty float z\n" + extra_prop +
                  "element face 4\nproperty list uchar int vertex_indices\nend_header\n";
  const char* v[4] = {"0 0 0", "1 0 0", "0 1 0", "0 0 1"};
  for (const char* line : v) s += std::string(line) + (extra_prop.empty() ? "\n" : " 5\n");
  s += "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  return s;
}

struct Read {
  asm_status status;
  std::string message;
  asm_mesh* mesh;
};

Read read_ply(const std::string& name, const std::string& bytes) {
  const std::string path = tmp_file(name, bytes);
  asm_mesh* m = reinterpret_cast<asm_mesh*>(&m);
  const asm_status st = asm_mesh_read(&m, path.c_str(), ASM_FORMAT_PLY, nullptr);
  return {st, asm_last_error(), m};
}

TEST(IoHostileNames, PlyMetadataCommentsHoldNoZeroBytes) {
  struct Bad {
    std::string comment;
    const char* says;
  } bad[] = {
      {"comment asmesh meta t a%00b\n",
       ":3: asmesh meta comment: the value of 't' contains a zero byte"},
      {std::string("comment asmesh meta t a\0b\n", 26), "the value of 't' contains a zero byte"},
      {"comment asmesh meta k%00%1b v\n",
       ":3: asmesh meta comment: key 'k\\x00\\x1b' contains a zero byte"},
      {std::string("comment asmesh meta k\0 v\n", 25), "key 'k\\x00' contains a zero byte"},
  };
  for (const Bad& b : bad) {
    const Read r = read_ply("meta.ply", tet_ply(b.comment));
    SCOPED_TRACE(b.comment);
    EXPECT_EQ(r.status, ASM_E_FORMAT) << r.message;
    EXPECT_EQ(r.mesh, nullptr);
    EXPECT_NE(r.message.find(b.says), std::string::npos) << r.message;
    expect_printable(r.message);
  }
  // Anything else is kept as it was written (docs/io.md): any other byte in
  // keys and values, long values.
  const Read fine =
      read_ply("meta_ok.ply", tet_ply("comment asmesh meta t " + std::string(70000, 'a') + "\n" +
                                      "comment asmesh meta a%20b%1b w%20v%0A\n"));
  ASSERT_EQ(fine.status, ASM_OK) << fine.message;
  const char* value = nullptr;
  ASSERT_EQ(asm_mesh_get_metadata(&value, fine.mesh, "t"), ASM_OK);
  EXPECT_EQ(std::string(value), std::string(70000, 'a'));
  ASSERT_EQ(asm_mesh_get_metadata(&value, fine.mesh, "a b\x1b"), ASM_OK);
  EXPECT_EQ(std::string(value), "w v\n");
  asm_mesh_destroy(fine.mesh);
}

TEST(IoHostileNames, ControlCharactersInPlyNamesAreEscaped) {
  // An element name and a vertex property name with ESC and BEL.
  std::string header = "ply\nformat ascii 1.0\nelement ve\x1brtex x\nend_header\n";
  Read r = read_ply("element.ply", header);
  EXPECT_EQ(r.status, ASM_E_FORMAT);
  EXPECT_NE(r.message.find("element 've\\x1brtex': count 'x'"), std::string::npos) << r.message;
  expect_printable(r.message);
  // The property becomes a field whose name the core refuses, by name.
  r = read_ply("property.ply", tet_ply("", "property float q\x07q\n"));
  EXPECT_EQ(r.status, ASM_E_INVALID_MESH);
  EXPECT_EQ(r.mesh, nullptr);
  EXPECT_NE(r.message.find("field 'q\\x07q': character 1 (code 7)"), std::string::npos)
      << r.message;
  expect_printable(r.message);
  // A field comment naming a 5000-character property: both names are cut
  // in the message.
  r = read_ply("long_name.ply",
               tet_ply("comment asmesh field " + std::string(5000, 'n') + " 1 0\n"));
  EXPECT_EQ(r.status, ASM_E_FORMAT);
  EXPECT_NE(r.message.find("field '" + std::string(40, 'n') + "...' is declared"),
            std::string::npos)
      << r.message;
  EXPECT_LE(r.message.size(), 400u) << r.message;
}

TEST(IoHostileNames, AFieldNamedAsmVertexIndexIsNotWrittenAsDraco) {
  // A PLY property of the name asmesh's Draco files use for the vertex
  // order, holding a permutation: written as Draco it would come back as a
  // reordered mesh. It is refused instead (other formats keep it).
  std::string ply = tet_ply("", "property int asm_vertex_index\n");
  const Read r = read_ply("vertex_index.ply", ply);
  ASSERT_EQ(r.status, ASM_OK) << r.message;
  const std::string drc = std::string(ASMESH_TEST_TMP) + "/hostile_names_vertex_index.drc";
  std::remove(drc.c_str());
  EXPECT_EQ(asm_mesh_write(r.mesh, drc.c_str(), ASM_FORMAT_DRACO, nullptr), ASM_E_UNSUPPORTED);
  EXPECT_NE(std::string(asm_last_error()).find("field 'asm_vertex_index' has the name"),
            std::string::npos)
      << asm_last_error();
  EXPECT_EQ(std::fopen(drc.c_str(), "rb"), nullptr);  // no file left behind
  void* buf = nullptr;
  size_t size = 0;
  EXPECT_EQ(asm_mesh_encode(&buf, &size, r.mesh, nullptr), ASM_E_UNSUPPORTED);
  EXPECT_EQ(buf, nullptr);
  EXPECT_EQ(asm_mesh_write(r.mesh, (std::string(ASMESH_TEST_TMP) + "/hostile_names_vi.ply").c_str(),
                           ASM_FORMAT_PLY, nullptr),
            ASM_OK);
  asm_mesh_destroy(r.mesh);
}

// The tetrahedron as another Draco encoder would write it, with geometry
// metadata entries and a GENERIC attribute of the given name.
std::vector<unsigned char> foreign_draco(
    const std::vector<std::pair<std::string, std::string>>& entries, const std::string& attr) {
  draco::Mesh dm;
  dm.set_num_points(4);
  for (int t = 0; t < 4; ++t) {
    draco::Mesh::Face f;
    for (int c = 0; c < 3; ++c) f[c] = draco::PointIndex(static_cast<uint32_t>(kTetTri[3 * t + c]));
    dm.AddFace(f);
  }
  draco::GeometryAttribute pos;
  pos.Init(draco::GeometryAttribute::POSITION, nullptr, 3, draco::DT_FLOAT32, false, 12, 0);
  const int pid = dm.AddAttribute(pos, true, 4);
  draco::GeometryAttribute gen;
  gen.Init(draco::GeometryAttribute::GENERIC, nullptr, 1, draco::DT_FLOAT32, false, 4, 0);
  const int gid = dm.AddAttribute(gen, true, 4);
  for (uint32_t v = 0; v < 4; ++v) {
    const float x[3] = {float(kTetXyz[3 * v]), float(kTetXyz[3 * v + 1]),
                        float(kTetXyz[3 * v + 2])};
    dm.attribute(pid)->SetAttributeValue(draco::AttributeValueIndex(v), x);
    const float g = 0.5f * static_cast<float>(v);
    dm.attribute(gid)->SetAttributeValue(draco::AttributeValueIndex(v), &g);
  }
  auto gm = std::make_unique<draco::GeometryMetadata>();
  for (const auto& [k, v] : entries) gm->AddEntryString(k, v);
  dm.AddMetadata(std::move(gm));
  if (!attr.empty()) {
    auto am = std::make_unique<draco::AttributeMetadata>();
    am->AddEntryString("name", attr);
    dm.AddAttributeMetadata(gid, std::move(am));
  }
  draco::Encoder enc;
  enc.SetEncodingMethod(draco::MESH_SEQUENTIAL_ENCODING);
  draco::EncoderBuffer buf;
  const draco::Status s = enc.EncodeMeshToBuffer(dm, &buf);
  EXPECT_TRUE(s.ok()) << s.error_msg_string();
  return std::vector<unsigned char>(buf.data(), buf.data() + buf.size());
}

TEST(IoHostileNames, DracoMetadataKeysWithZeroBytesAreDropped) {
  // Draco stores keys and values as byte strings; entries that are no C
  // strings are dropped (values with zero bytes were already), the rest of
  // the mesh is read.
  const std::vector<unsigned char> buf = foreign_draco(
      {{"good", "1"}, {std::string("a\0b", 3), "2"}, {"other key", std::string(70000, 'b')}},
      "weight");
  asm_mesh* m = nullptr;
  ASSERT_EQ(asm_mesh_decode(&m, buf.data(), buf.size(), nullptr), ASM_OK) << asm_last_error();
  size_t n = 0;
  ASSERT_EQ(asm_mesh_metadata_count(&n, m), ASM_OK);
  EXPECT_EQ(n, 2u);
  const char* value = nullptr;
  ASSERT_EQ(asm_mesh_get_metadata(&value, m, "good"), ASM_OK);
  EXPECT_STREQ(value, "1");
  ASSERT_EQ(asm_mesh_get_metadata(&value, m, "other key"), ASM_OK);
  EXPECT_EQ(std::string(value), std::string(70000, 'b'));
  EXPECT_EQ(asm_mesh_get_metadata(&value, m, "a"), ASM_E_NOT_FOUND);
  int32_t k = 0;
  EXPECT_EQ(asm_mesh_field_components(&k, m, "weight"), ASM_OK);
  asm_mesh_destroy(m);
}

TEST(IoHostileNames, ControlCharactersInDracoAttributeNamesAreEscaped) {
  const std::vector<unsigned char> buf = foreign_draco({}, "w\x1b[2J");
  asm_mesh* m = reinterpret_cast<asm_mesh*>(&m);
  const asm_status st = asm_mesh_decode(&m, buf.data(), buf.size(), nullptr);
  const std::string msg = asm_last_error();
  EXPECT_EQ(st, ASM_E_INVALID_MESH) << msg;
  EXPECT_EQ(m, nullptr);
  EXPECT_NE(msg.find("field 'w\\x1b[2J': character 1 (code 27)"), std::string::npos) << msg;
  expect_printable(msg);
}

}  // namespace
