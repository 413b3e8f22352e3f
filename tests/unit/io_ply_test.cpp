// PLY reader/writer (src/io).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <string>

#include "io_test_util.hpp"

using namespace iotest;
namespace io = asmesh::io;

namespace {

MeshData read_ply_bytes(const std::string& bytes,
                        const asmesh::ReadLimits& limits = {}) {
  const std::string path = tmp_path("in.ply");
  write_bytes(path, bytes);
  return io::read_ply(path, limits);
}

std::string expect_ply_error(const std::string& bytes, asm_status status,
                             std::initializer_list<std::string> parts,
                             const asmesh::ReadLimits& limits = {}) {
  const std::string path = tmp_path("bad.ply");
  write_bytes(path, bytes);
  return expect_error([&] { io::read_ply(path, limits); }, status, parts);
}

// Big- and little-endian encoders for hand-made binary files.
template <class T>
std::string bytes_of(T v, bool big) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof v);
  if (big) std::reverse(b, b + sizeof v);
  return std::string(b, sizeof v);
}
template <class T>
std::string be(T v) { return bytes_of(v, true); }
template <class T>
std::string le(T v) { return bytes_of(v, false); }

const FieldData* find_field(const MeshData& m, const std::string& name) {
  for (const FieldData& f : m.fields)
    if (f.name == name) return &f;
  return nullptr;
}

asmesh::ReadLimits unlimited() {
  asmesh::ReadLimits l;
  l.max_vertices = l.max_triangles = ~std::size_t{0};
  return l;
}

const char* kAsciiTetra =
    "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\n"
    "property float y\nproperty float z\nelement face 4\n"
    "property list uchar int vertex_indices\nend_header\n"
    "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";

}  // namespace

TEST(IoPly, BinaryRoundTripKeepsFieldsFlagsAndMetadata) {
  const MeshData m = octahedron();
  io::write_ply(tmp_path("octa.ply"), m, false);
  expect_identical(m, io::read_ply(tmp_path("octa.ply"), {}));
}

TEST(IoPly, AsciiRoundTripIsExact) {
  MeshData m = octahedron();
  m.xyz[2] = 1.7976931348623157e308;
  m.xyz[5] = -4.9406564584124654e-324;
  m.metadata["percent%20"] = "%41 is not A";
  io::write_ply(tmp_path("octa_ascii.ply"), m, true);
  const std::string text = read_bytes(tmp_path("octa_ascii.ply"));
  EXPECT_NE(text.find("format ascii 1.0"), std::string::npos);
  EXPECT_NE(text.find("comment asmesh field c 1 1\n"), std::string::npos);
  EXPECT_NE(text.find("comment asmesh field u 3 0\n"), std::string::npos);
  EXPECT_NE(text.find("comment asmesh meta note two%0Alines,%20100%25%20sure%09\n"),
            std::string::npos);
  EXPECT_NE(text.find("property double u_2\n"), std::string::npos);
  expect_identical(m, io::read_ply(tmp_path("octa_ascii.ply"), {}));
}

TEST(IoPly, ReadsBigEndianWithOtherElementsListsAndTypes) {
  std::string h =
      "ply\r\nformat binary_big_endian 1.0\r\ncomment made by hand\r\n"
      "obj_info anything\r\n"
      "element vertex 4\r\nproperty float x\r\nproperty float32 y\r\n"
      "property double z\r\nproperty uchar red\r\nproperty short t_0\r\n"
      "property int16 t_1\r\nproperty list uchar int junk\r\n"
      "element edge 2\r\nproperty int vertex1\r\nproperty list ushort uint stuff\r\n"
      "element face 3\r\nproperty list uint8 uint32 vertex_index\r\n"
      "property list uchar float texcoord\r\nproperty char flag\r\n"
      "end_header\r\n";
  std::string d;
  const float xs[4][2] = {{0, 0}, {1.5f, 0}, {0, 1}, {0.25f, -2}};
  for (int v = 0; v < 4; ++v) {
    d += be(xs[v][0]) + be(xs[v][1]) + be(0.1 * v);
    d += be<uint8_t>(static_cast<uint8_t>(200 + v));
    d += be<int16_t>(static_cast<int16_t>(-v)) + be<int16_t>(static_cast<int16_t>(1000 * v));
    d += be<uint8_t>(static_cast<uint8_t>(v));  // junk list of v ints
    for (int k = 0; k < v; ++k) d += be<int32_t>(k);
  }
  for (int e = 0; e < 2; ++e) {
    d += be<int32_t>(e) + be<uint16_t>(3);
    for (int k = 0; k < 3; ++k) d += be<uint32_t>(77);
  }
  // A triangle, a quad, a triangle, each with a texcoord list and a flag.
  d += be<uint8_t>(3) + be<uint32_t>(0) + be<uint32_t>(1) + be<uint32_t>(2);
  d += be<uint8_t>(2) + be(0.5f) + be(0.5f) + be<int8_t>(-1);
  d += be<uint8_t>(4) + be<uint32_t>(0) + be<uint32_t>(2) + be<uint32_t>(3) + be<uint32_t>(1);
  d += be<uint8_t>(0) + be<int8_t>(1);
  d += be<uint8_t>(3) + be<uint32_t>(3) + be<uint32_t>(2) + be<uint32_t>(1);
  d += be<uint8_t>(1) + be(0.f) + be<int8_t>(0);
  const MeshData m = read_ply_bytes(h + d);
  ASSERT_EQ(m.vertex_count(), 4u);
  EXPECT_EQ(m.xyz[3], 1.5);
  EXPECT_EQ(m.xyz[5], 0.1);
  EXPECT_EQ(m.xyz[10], -2.0);
  const std::vector<int32_t> tri = {0, 1, 2, 0, 2, 3, 0, 3, 1, 3, 2, 1};
  EXPECT_EQ(m.tri, tri);
  ASSERT_EQ(m.fields.size(), 2u);
  EXPECT_EQ(m.fields[0].name, "red");
  EXPECT_EQ(m.fields[0].values, (std::vector<double>{200, 201, 202, 203}));
  EXPECT_EQ(m.fields[1].name, "t");
  EXPECT_EQ(m.fields[1].components, 2);
  EXPECT_EQ(m.fields[1].values, (std::vector<double>{0, 0, -1, 1000, -2, 2000, -3, 3000}));
  EXPECT_TRUE(m.metadata.empty());
}

TEST(IoPly, GroupsComponentPropertiesWithoutComments) {
  std::string h =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\n"
      "property double x\nproperty double y\nproperty double z\n"
      "property double u_0\nproperty double u_1\nproperty double u_2\n"
      "property float nx\nproperty float ny\nproperty float nz\n"
      "property double w_0\n"
      "property double a\nproperty double a_0\nproperty double a_1\n"
      "element material 2\nproperty float shine\nproperty uchar id\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  std::string d;
  for (int v = 0; v < 3; ++v) {
    for (int c = 0; c < 6; ++c) d += le(double(10 * v + c));
    for (int c = 0; c < 3; ++c) d += le(float(c));
    for (int c = 0; c < 4; ++c) d += le(double(-c));
  }
  d += le(1.5f) + le<uint8_t>(1) + le(2.5f) + le<uint8_t>(2);  // skipped whole
  d += le<uint8_t>(3) + le<int32_t>(0) + le<int32_t>(1) + le<int32_t>(2);
  const MeshData m = read_ply_bytes(h + d);
  std::vector<std::string> names;
  for (const FieldData& f : m.fields) names.push_back(f.name + ":" + std::to_string(f.components));
  EXPECT_EQ(names, (std::vector<std::string>{"u:3", "nx:1", "ny:1", "nz:1", "w_0:1",
                                             "a:1", "a_0:1", "a_1:1"}));
  EXPECT_EQ(find_field(m, "u")->values[3], 13.0);
  EXPECT_EQ(find_field(m, "a_1")->values[2], -3.0);
  EXPECT_EQ(m.tri, (std::vector<int32_t>{0, 1, 2}));
}

TEST(IoPly, AsciiWithQuadsAndFaceBeforeVertex) {
  const MeshData m = read_ply_bytes(
      "ply\nformat ascii 1.0\ncomment hi\n"
      "element face 2\nproperty list uchar int vertex_indices\n"
      "element vertex 5\nproperty int x\nproperty int y\nproperty int z\n"
      "end_header\n"
      "4 0 1 2 3\n"
      "3 0 1 4\n"
      "0 0 0\n1 0 0\n1 1 0\n0 1 0\n+5 -6 7\n");
  EXPECT_EQ(m.tri, (std::vector<int32_t>{0, 1, 2, 0, 2, 3, 0, 1, 4}));
  EXPECT_EQ(m.xyz[12], 5.0);
  EXPECT_EQ(m.xyz[13], -6.0);
}

TEST(IoPly, WrongMagicAndHeaderErrors) {
  expect_ply_error("", ASM_E_FORMAT, {"bad.ply", "empty file"});
  expect_ply_error("PLY\nformat ascii 1.0\n", ASM_E_FORMAT,
                   {"bad.ply:1:", "expected 'ply'"});
  expect_ply_error(std::string("\x89PNG\r\n\x1a\n", 8), ASM_E_FORMAT,
                   {"bad.ply:1:", "expected 'ply'", "\\x89"});
  expect_ply_error("ply\nformat binary_middle_endian 1.0\nend_header\n",
                   ASM_E_FORMAT, {"bad.ply:2:", "unknown format"});
  expect_ply_error("ply\nformat ascii 1.0\nelement vertex 3\nproperty int64 x\n",
                   ASM_E_FORMAT, {"bad.ply:4:", "unknown property type 'int64'"});
  expect_ply_error("ply\nformat ascii 1.0\nelement vertex 3\nproperty list float int x\n",
                   ASM_E_FORMAT, {"bad.ply:4:", "not an integer type"});
  expect_ply_error("ply\nformat ascii 1.0\nproperty float x\n", ASM_E_FORMAT,
                   {"bad.ply:3:", "property before any element"});
  expect_ply_error("ply\nformat ascii 1.0\nelement vertex -3\n", ASM_E_FORMAT,
                   {"bad.ply:3:", "'-3'"});
  expect_ply_error("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n",
                   ASM_E_FORMAT, {"bad.ply", "no 'end_header'"});
  expect_ply_error("ply\nelement vertex 0\nend_header\n", ASM_E_FORMAT,
                   {"bad.ply:3:", "no 'format' line"});
  expect_ply_error("ply\nformat ascii 1.0\nbogus line\nend_header\n", ASM_E_FORMAT,
                   {"bad.ply:3:", "unknown header keyword 'bogus'"});
  expect_ply_error("ply\nformat ascii 1.0\nelement face 1\n"
                   "property list uchar int vertex_indices\nend_header\n3 0 1 2\n",
                   ASM_E_FORMAT, {"bad.ply", "no 'vertex' element"});
  expect_ply_error("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                   "property float y\nproperty float z\nend_header\n0 0 0\n1 0 0\n0 1 0\n",
                   ASM_E_FORMAT, {"bad.ply", "no 'face' element"});
  expect_ply_error("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                   "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                   "end_header\n",
                   ASM_E_FORMAT, {"bad.ply:3:", "no scalar property 'y'"});
  expect_ply_error("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                   "property float y\nproperty float z\nelement face 1\n"
                   "property list uchar float vertex_indices\nend_header\n",
                   ASM_E_FORMAT, {"bad.ply:8:", "does not hold integers"});
  expect_ply_error("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                   "property float y\nproperty float z\nelement face 1\n"
                   "property int vertex_indices\nend_header\n",
                   ASM_E_FORMAT, {"bad.ply:8:", "is not a list"});
  expect_ply_error("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                   "property float y\nproperty float z\nelement face 1\n"
                   "property list uchar int corners\nend_header\n",
                   ASM_E_FORMAT, {"bad.ply:7:", "no 'vertex_indices'"});
}

TEST(IoPly, AsmeshCommentErrors) {
  const std::string body =
      "element vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 4\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  expect_ply_error("ply\nformat ascii 1.0\ncomment asmesh field c x 0\n" + body,
                   ASM_E_FORMAT, {"bad.ply:3:", "components"});
  expect_ply_error("ply\nformat ascii 1.0\ncomment asmesh field c 1 0\n" + body,
                   ASM_E_FORMAT, {"bad.ply:3:", "field 'c' is declared", "'c'"});
  expect_ply_error("ply\nformat ascii 1.0\ncomment asmesh meta k %zz\n" + body,
                   ASM_E_FORMAT, {"bad.ply:3:", "%-escape"});
  // Other comments, and asmesh comments of unknown kinds, are ignored.
  const MeshData m = read_ply_bytes("ply\nformat ascii 1.0\ncomment asmesh future x\n"
                                    "comment asmesh meta only_key\n" + body);
  EXPECT_EQ(m.metadata.at("only_key"), "");
}

TEST(IoPly, AbsurdCountsFailFast) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::string tail =
      "property float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0\n";
  for (const char* format : {"ascii", "binary_little_endian", "binary_big_endian"}) {
    const std::string file = std::string("ply\nformat ") + format +
                             " 1.0\nelement vertex 1000000000000\n" + tail;
    ASSERT_LT(file.size(), 300u);
    expect_ply_error(file, ASM_E_LIMIT,
                     {"bad.ply:3:", "header claims 1000000000000 vertices",
                      "vertex limit of 20000000"});
    expect_ply_error(file, ASM_E_FORMAT,
                     {"bad.ply:3:", "header claims 1000000000000 vertices",
                      "bytes after the header"},
                     unlimited());
  }
  // The same for an element that is only skipped, and for the face count.
  expect_ply_error("ply\nformat binary_little_endian 1.0\nelement vertex 1\n" + tail.substr(0, 51) +
                       "element edge 1000000000000\nproperty int a\n" + tail.substr(51),
                   ASM_E_FORMAT, {"bad.ply:", "1000000000000 'edge' elements"});
  expect_ply_error("ply\nformat ascii 1.0\nelement vertex 3\n" + tail.substr(0, 51) +
                       "element face 99999999999\nproperty list uchar int vertex_indices\n"
                       "end_header\n",
                   ASM_E_LIMIT, {"bad.ply:7:", "99999999999 faces"});
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
            0.5);
}

TEST(IoPly, TruncatedBinaryNamesTheByteOffset) {
  const MeshData m = tetrahedron();
  io::write_ply(tmp_path("tetra.ply"), m, false);
  const std::string full = read_bytes(tmp_path("tetra.ply"));
  const std::size_t header = full.find("end_header\n") + 11;
  ASSERT_EQ(full.size(), header + 4 * 24 + 4 * 13);
  // Inside face 1's index list: its count byte is at header + 96 + 13.
  const std::size_t face1 = header + 96 + 13;
  expect_ply_error(full.substr(0, face1 + 5), ASM_E_FORMAT,
                   {"truncated binary data at byte offset " + std::to_string(face1 + 1),
                    "face 1", "'vertex_indices'"});
  // Inside the vertices (fixed-size records): the first incomplete vertex.
  // A file shorter than the header's minimum is refused up front instead.
  expect_ply_error(full.substr(0, header + 50), ASM_E_FORMAT,
                   {"bad.ply:4:", "header claims 4 vertices"});
  // Every cut of the data (and every fifth of the header) fails with a
  // format error and never reads past the end.
  for (std::size_t n = 0; n < full.size(); n += (n < header ? 5 : 1)) {
    const std::string path = tmp_path("cut.ply");
    write_bytes(path, full.substr(0, n));
    try {
      io::read_ply(path, {});
      ADD_FAILURE() << "cut at " << n << " was accepted";
    } catch (const asmesh::Error& e) {
      EXPECT_EQ(e.status(), ASM_E_FORMAT) << e.what();
    }
  }
}

TEST(IoPly, BadListCounts) {
  const std::string h =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\n"
      "property double x\nproperty double y\nproperty double z\n"
      "element face 1\nproperty list char int vertex_indices\n"
      "element pad 1\nproperty list uint int filler\nend_header\n";
  std::string v;
  for (int i = 0; i < 9; ++i) v += le(double(i));
  const std::size_t at = h.size() + v.size();
  expect_ply_error(h + v + le<int8_t>(-1) + le<uint32_t>(0) + std::string(40, '\0'),
                   ASM_E_FORMAT,
                   {"byte offset " + std::to_string(at), "negative list count -1"});
  expect_ply_error(h + v + le<int8_t>(2) + le<int32_t>(0) + le<int32_t>(1) +
                       le<uint32_t>(0) + std::string(40, '\0'),
                   ASM_E_FORMAT, {"face 0 has 2 vertices"});
  expect_ply_error(h + v + le<int8_t>(3) + le<int32_t>(0) + le<int32_t>(1) +
                       le<int32_t>(2) + le<uint32_t>(0xFFFFFFFFu) + std::string(40, '\0'),
                   ASM_E_FORMAT, {"pad 0", "list count 4294967295 exceeds"});
  expect_ply_error(h + v + le<int8_t>(3) + le<int32_t>(0) + le<int32_t>(1) +
                       le<int32_t>(7) + le<uint32_t>(0) + std::string(40, '\0'),
                   ASM_E_FORMAT,
                   {"byte offset " + std::to_string(at + 9), "vertex index 7",
                    "out of range"});
}

TEST(IoPly, AsciiDataErrorsNameTheLine) {
  std::string bad = kAsciiTetra;
  bad.replace(bad.find("1 0 0\n0 1 0"), 5, "1 q 0");
  expect_ply_error(bad, ASM_E_FORMAT,
                   {"bad.ply:11:", "vertex 1 property 'y'", "'q' is not a number"});
  bad = kAsciiTetra;
  bad.replace(bad.find("3 0 1 3"), 7, "3 0 1 4");
  expect_ply_error(bad, ASM_E_FORMAT, {"bad.ply:15:", "face 1", "vertex index 4"});
  bad = kAsciiTetra;
  bad.replace(bad.find("3 0 1 3"), 7, "3 0 1 x");
  expect_ply_error(bad, ASM_E_FORMAT, {"bad.ply:15:", "'x' is not an integer"});
  bad = kAsciiTetra;
  bad.replace(bad.find("3 0 1 3\n3 0 3 2\n3 1 2 3\n"), 24, "3 0 1 3\n3 0\n");
  bad += std::string(30, ' ');  // pass the size check, run out later
  expect_ply_error(bad, ASM_E_FORMAT, {"bad.ply:17:", "file ends in face 2"});
  EXPECT_EQ(read_ply_bytes(kAsciiTetra).tri, tetrahedron().tri);
}

TEST(IoPly, LimitsAndMissingFiles) {
  asmesh::ReadLimits l;
  l.max_vertices = 3;
  expect_ply_error(kAsciiTetra, ASM_E_LIMIT, {"bad.ply:3:", "4 vertices"}, l);
  l = {};
  l.max_triangles = 3;
  expect_ply_error(kAsciiTetra, ASM_E_LIMIT, {"bad.ply:7:", "4 faces"}, l);
  expect_error([] { io::read_ply(tmp_path("missing.ply"), {}); }, ASM_E_IO,
               {"cannot open", "missing.ply", "No such file or directory"});
  expect_error([] { io::write_ply(tmp_path("no/dir/x.ply"), tetrahedron(), false); },
               ASM_E_IO, {"cannot open", "for writing"});
}

TEST(IoPly, WriterRefusesClashingPropertyNames) {
  MeshData m = tetrahedron();
  m.fields.push_back({"x", 1, 0, std::vector<double>(4, 0.0)});
  expect_error([&] { io::write_ply(tmp_path("clash.ply"), m, false); },
               ASM_E_UNSUPPORTED, {"field 'x'", "already used"});
  m.fields = {{"u", 2, 0, std::vector<double>(8, 0.0)},
              {"u_1", 1, 0, std::vector<double>(4, 0.0)}};
  expect_error([&] { io::write_ply(tmp_path("clash.ply"), m, true); },
               ASM_E_UNSUPPORTED, {"field 'u_1'", "'u_1'"});
  // Nothing half-written is left behind.
  EXPECT_TRUE(read_bytes(tmp_path("clash.ply")).empty());
  // One-component fields whose names look like components stay separate.
  m.fields = {{"v_0", 1, 0, {1, 2, 3, 4}}, {"v_1", 1, 2, {5, 6, 7, 8}}};
  io::write_ply(tmp_path("v01.ply"), m, false);
  expect_identical(m, io::read_ply(tmp_path("v01.ply"), {}));
}

TEST(IoPly, BinaryReadOfManyVerticesIsFast) {
  MeshData m = uv_sphere(300, 600);
  FieldData f{"s", 1, 0, std::vector<double>(m.vertex_count(), 0.25)};
  m.fields.push_back(f);
  io::write_ply(tmp_path("big.ply"), m, false);
  const auto t0 = std::chrono::steady_clock::now();
  const MeshData r = io::read_ply(tmp_path("big.ply"), {});
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  expect_identical(m, r);
  EXPECT_LT(s, 1.0);
}
