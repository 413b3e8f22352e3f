// OBJ reader/writer, format detection and dispatch (src/io).
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <string>

#include "io_test_util.hpp"

using namespace iotest;
namespace io = asmesh::io;

namespace {

MeshData read_obj_text(const std::string& name, const std::string& text,
                       const asmesh::ReadLimits& limits = {}) {
  const std::string path = tmp_path(name);
  write_bytes(path, text);
  return io::read_obj(path, limits);
}

void expect_obj_error(const std::string& text, asm_status status,
                      std::initializer_list<std::string> parts) {
  const std::string path = tmp_path("bad.obj");
  write_bytes(path, text);
  expect_error([&] { io::read_obj(path, {}); }, status, parts);
}

}  // namespace

TEST(IoObj, RoundTripIsExact) {
  const MeshData m = octahedron();
  const std::string path = tmp_path("octa.obj");
  io::write_obj(path, m);
  const MeshData r = io::read_obj(path, {});
  expect_identical(m, r, /*fields=*/false, /*meta=*/false);
  EXPECT_TRUE(r.fields.empty());  // OBJ holds geometry only
  EXPECT_TRUE(r.metadata.empty());
}

TEST(IoObj, ExtremeDoublesRoundTrip) {
  MeshData m = tetrahedron();
  m.xyz = {5e-324, -0.0, 1.7976931348623157e308, 2.2250738585072014e-308,
           -1e-310, 0.1, 1.0 / 3.0, 123456789.123456789, -4.9e-324,
           1e22, 3.0000000000000004, -2.718281828459045};
  io::write_obj(tmp_path("extreme.obj"), m);
  expect_identical(m, io::read_obj(tmp_path("extreme.obj"), {}), false, false);
}

TEST(IoObj, ReadsFaceVariantsRelativeIndicesAndPolygons) {
  const MeshData m = read_obj_text("variants.obj",
                                   "# a comment\r\n"
                                   "mtllib x.mtl\n"
                                   "o thing\n"
                                   "v 0 0 0\n"
                                   "v 1 0 0 1.0\n"  // w is ignored
                                   "v 1 1 0\n"
                                   "v 0 1 0 0.5 0.5 0.5\n"  // colour ignored
                                   "vt 0 0\nvn 0 0 1\n"
                                   "g group\ns 1\nusemtl m\n"
                                   "f 1/1 2/1 3/1\n"
                                   "f 1//1 3//1 4//1  # trailing comment\n"
                                   "f -4/1/1 -3/1/1 -2/1/1 -1/1/1\n"  // quad
                                   "l 1 2\n"
                                   "unknown record here\n");
  EXPECT_EQ(m.vertex_count(), 4u);
  EXPECT_EQ(m.xyz[3], 1.0);
  // Quad fan-triangulated as (v0 v1 v2), (v0 v2 v3).
  const std::vector<int32_t> want = {0, 1, 2, 0, 2, 3, 0, 1, 2, 0, 2, 3};
  EXPECT_EQ(m.tri, want);
}

TEST(IoObj, RelativeIndicesCountFromVerticesReadSoFar) {
  const MeshData m = read_obj_text("relative.obj",
                                   "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
                                   "f -3 -2 -1\n"
                                   "v 0 0 1\n"
                                   "f -1 -3 -4\n");
  const std::vector<int32_t> want = {0, 1, 2, 3, 1, 0};
  EXPECT_EQ(m.tri, want);
}

TEST(IoObj, IndexZeroIsAnError) {
  expect_obj_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", ASM_E_FORMAT,
                   {"bad.obj:4:", "face index 0"});
}

TEST(IoObj, IndexBeyondVerticesSoFarIsAnError) {
  // Vertex 4 is defined, but only after the face.
  expect_obj_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\nv 0 0 1\n",
                   ASM_E_FORMAT, {"bad.obj:4:", "face index 4", "3 vertices"});
}

TEST(IoObj, RelativeIndexTooFarBackIsAnError) {
  expect_obj_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n", ASM_E_FORMAT,
                   {"bad.obj:4:", "face index -4", "out of range"});
}

TEST(IoObj, NonIntegerIndexNamesLineAndToken) {
  expect_obj_error("v 0 0 0\nv 1 0 0\nv 0 1 0\n\nf 1 2 x7\n", ASM_E_FORMAT,
                   {"bad.obj:5:", "face index 'x7' is not an integer"});
  expect_obj_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3.5\n", ASM_E_FORMAT,
                   {"bad.obj:4:", "'3.5'"});
}

TEST(IoObj, BadCoordinates) {
  expect_obj_error("v 0 0 0\nv 1 abc 0\n", ASM_E_FORMAT,
                   {"bad.obj:2:", "'abc' is not a number"});
  expect_obj_error("v 0 0\n", ASM_E_FORMAT, {"bad.obj:1:", "2 coordinates"});
  expect_obj_error("v 1e400 0 0\n", ASM_E_FORMAT, {"bad.obj:1:", "'1e400'"});
  expect_obj_error("v 0x10 0 0\n", ASM_E_FORMAT, {"bad.obj:1:", "'0x10'"});
  // Underflow reads as zero, a leading '+' is fine.
  const MeshData m = read_obj_text("under.obj", "v 1e-400 +2 -3\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  EXPECT_EQ(m.xyz[0], 0.0);
  EXPECT_EQ(m.xyz[1], 2.0);
}

TEST(IoObj, FaceWithTwoVertices) {
  expect_obj_error("v 0 0 0\nv 1 0 0\nf 1 2\n", ASM_E_FORMAT,
                   {"bad.obj:3:", "face has 2 vertices"});
}

TEST(IoObj, EmptyFileAndNoFaces) {
  expect_obj_error("", ASM_E_FORMAT, {"bad.obj", "no vertices"});
  expect_obj_error("# only a comment\n", ASM_E_FORMAT, {"no vertices"});
  expect_obj_error("v 0 0 0\n", ASM_E_FORMAT, {"bad.obj", "no faces"});
}

TEST(IoObj, Limits) {
  asmesh::ReadLimits limits;
  limits.max_vertices = 2;
  write_bytes(tmp_path("limit.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  expect_error([&] { io::read_obj(tmp_path("limit.obj"), limits); },
               ASM_E_LIMIT, {"limit.obj:3:", "more than 2 vertices"});
  limits = {};
  limits.max_triangles = 1;
  write_bytes(tmp_path("limit.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3 4\n");
  expect_error([&] { io::read_obj(tmp_path("limit.obj"), limits); },
               ASM_E_LIMIT, {"limit.obj:5:", "more than 1 triangles"});
}

TEST(IoObj, MissingFileAndUnwritablePath) {
  expect_error([] { io::read_obj(tmp_path("no/such/file.obj"), {}); }, ASM_E_IO,
               {"cannot open", "file.obj", "No such file or directory"});
  expect_error([] { io::read_obj(ASMESH_TEST_TMP, {}); }, ASM_E_IO,
               {"Is a directory"});
  expect_error([] { io::read_obj("/dev/zero", {}); }, ASM_E_IO,
               {"/dev/zero", "not a regular file"});
  expect_error([] { io::write_obj(tmp_path("no/such/dir/x.obj"), tetrahedron()); },
               ASM_E_IO, {"cannot open", "for writing", "No such file"});
}

TEST(IoObj, WritesReplaceWholeFilesAndLeaveNoTemporaries) {
  const std::string dir = tmp_path("replace");
  std::filesystem::remove_all(dir);
  std::filesystem::create_directory(dir);
  const std::string path = dir + "/m.obj";
  io::write_obj(path, octahedron());
  io::write_obj(path, tetrahedron());  // replaces it
  EXPECT_EQ(io::read_obj(path, {}).vertex_count(), 4u);
  MeshData bad = tetrahedron();
  bad.tri[0] = -1;
  expect_error([&] { io::write_obj(path, bad); }, ASM_E_INVALID_ARGUMENT, {"m.obj"});
  EXPECT_EQ(io::read_obj(path, {}).vertex_count(), 4u);  // the old file stays
  std::size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    EXPECT_EQ(e.path().filename(), "m.obj");
    ++files;
  }
  EXPECT_EQ(files, 1u);
  io::write_obj("/dev/null", tetrahedron());  // not replaced by a regular file
  EXPECT_FALSE(std::filesystem::is_regular_file("/dev/null"));
}

TEST(IoObj, WriterChecksItsInput) {
  MeshData m = tetrahedron();
  m.tri[5] = 9;
  expect_error([&] { io::write_obj(tmp_path("bad_in.obj"), m); },
               ASM_E_INVALID_ARGUMENT, {"triangle 1", "vertex 9"});
}

TEST(IoFormat, FromPath) {
  EXPECT_EQ(io::format_from_path("a.obj"), ASM_FORMAT_OBJ);
  EXPECT_EQ(io::format_from_path("dir.x/A.OBJ"), ASM_FORMAT_OBJ);
  EXPECT_EQ(io::format_from_path("a.Off"), ASM_FORMAT_OFF);
  EXPECT_EQ(io::format_from_path("a.PLY"), ASM_FORMAT_PLY);
  EXPECT_EQ(io::format_from_path("a.vtp"), ASM_FORMAT_VTP);
  EXPECT_EQ(io::format_from_path("a.drc"), ASM_FORMAT_DRACO);
  expect_error([] { io::format_from_path("mesh.stl"); }, ASM_E_UNSUPPORTED,
               {"mesh.stl", ".stl"});
  expect_error([] { io::format_from_path("dir.obj/mesh"); }, ASM_E_UNSUPPORTED,
               {"no file extension"});
}

TEST(IoFormat, DispatchEveryFormat) {
  const MeshData m = octahedron();
  for (const char* name : {"d.obj", "d.off", "d.ply", "d.drc"}) {
    const std::string path = tmp_path(name);
    io::write_file(path, m, ASM_FORMAT_AUTO, {}, false, nullptr);
    const MeshData r = io::read_file(path, ASM_FORMAT_AUTO, {});
    EXPECT_TRUE(same_bits(m.xyz, r.xyz)) << name;
    EXPECT_EQ(m.tri, r.tri) << name;
  }
  // Explicit format beats the extension.
  io::write_file(tmp_path("d.txt"), m, ASM_FORMAT_OFF, {}, false, nullptr);
  EXPECT_EQ(io::read_file(tmp_path("d.txt"), ASM_FORMAT_OFF, {}).tri, m.tri);
  io::write_file(tmp_path("d.vtp"), m, ASM_FORMAT_AUTO, {}, false, nullptr);
  expect_error([] { io::read_file(tmp_path("d.vtp"), ASM_FORMAT_AUTO, {}); },
               ASM_E_UNSUPPORTED, {"write-only"});
  expect_error([] { io::read_file(tmp_path("d.obj"), 42, {}); },
               ASM_E_INVALID_ARGUMENT, {"format code 42"});
  expect_error([&] { io::write_file(tmp_path("d.obj"), m, -3, {}, false, nullptr); },
               ASM_E_INVALID_ARGUMENT, {"format code -3"});
}

TEST(IoObj, ReadsTwoHundredThousandVerticesQuickly) {
  const MeshData m = uv_sphere(300, 600);  // 179,402 vertices
  const std::string path = tmp_path("big.obj");
  io::write_obj(path, m);
  const auto t0 = std::chrono::steady_clock::now();
  const MeshData r = io::read_obj(path, {});
  const double s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_TRUE(same_bits(m.xyz, r.xyz));
  EXPECT_EQ(m.tri, r.tri);
  RecordProperty("read_seconds", std::to_string(s));
  EXPECT_LT(s, 2.0);  // generous: sanitizer builds are slow
}
