// OFF reader/writer (src/io).
#include <gtest/gtest.h>

#include <chrono>
#include <string>

#include "io_test_util.hpp"

using namespace iotest;
namespace io = asmesh::io;

namespace {

MeshData read_off_text(const std::string& text,
                       const asmesh::ReadLimits& limits = {}) {
  const std::string path = tmp_path("in.off");
  write_bytes(path, text);
  return io::read_off(path, limits);
}

void expect_off_error(const std::string& text, asm_status status,
                      std::initializer_list<std::string> parts,
                      const asmesh::ReadLimits& limits = {}) {
  const std::string path = tmp_path("bad.off");
  write_bytes(path, text);
  expect_error([&] { io::read_off(path, limits); }, status, parts);
}

const char* kSquarePyramid =
    "OFF\n"
    "# a pyramid with a quad base\n"
    "5 5 8\n"
    "0 0 0\n1 0 0\n1 1 0\n0 1 0   # comment after a vertex\n"
    "\n"
    "0.5 0.5 1 0.1 0.2 0.3 1\n"  // trailing values (a colour) ignored
    "4 3 2 1 0\n"
    "3 0 1 4 255 0 0\n"  // face colour ignored
    "3 1 2 4\n3 2 3 4\n3 3 0 4\n";

}  // namespace

TEST(IoOff, RoundTripIsExact) {
  const MeshData m = octahedron();
  io::write_off(tmp_path("octa.off"), m);
  const MeshData r = io::read_off(tmp_path("octa.off"), {});
  expect_identical(m, r, false, false);
  EXPECT_TRUE(r.fields.empty());
}

TEST(IoOff, ReadsCommentsPolygonsAndColours) {
  const MeshData m = read_off_text(kSquarePyramid);
  EXPECT_EQ(m.vertex_count(), 5u);
  EXPECT_EQ(m.xyz[14], 1.0);
  const std::vector<int32_t> want = {3, 2, 1, 3, 1, 0, 0, 1, 4, 1, 2, 4,
                                     2, 3, 4, 3, 0, 4};
  EXPECT_EQ(m.tri, want);
}

TEST(IoOff, CountsOnTheMagicLineAndCrlf) {
  const MeshData m =
      read_off_text("OFF 4 4 6\r\n0 0 0\r\n1 0 0\r\n0 1 0\r\n0 0 1\r\n"
                    "3 0 2 1\r\n3 0 1 3\r\n3 0 3 2\r\n3 1 2 3\r\n");
  EXPECT_EQ(m.tri, tetrahedron().tri);
  EXPECT_TRUE(same_bits(m.xyz, tetrahedron().xyz));
}

TEST(IoOff, WrongMagic) {
  expect_off_error("COFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", ASM_E_FORMAT,
                   {"bad.off:1:", "expected 'OFF'", "'COFF'"});
  expect_off_error("\n# comment\nply\n", ASM_E_FORMAT,
                   {"bad.off:3:", "expected 'OFF'"});
}

TEST(IoOff, EmptyFile) {
  expect_off_error("", ASM_E_FORMAT, {"bad.off", "empty file"});
  expect_off_error("OFF\n", ASM_E_FORMAT, {"bad.off", "counts line"});
}

TEST(IoOff, TruncatedFile) {
  // Long enough to pass the size check, so that the data runs out later.
  expect_off_error("OFF\n4 4 0\n0.0 0.0 0.0\n1.0 0.0 0.0\n0.0 1.0 0.0\n"
                   "0.0 0.0 1.0\n3 0 2 1\n3 0 1 3\n",
                   ASM_E_FORMAT, {"bad.off:8:", "file ends after 2 of 4 faces"});
  expect_off_error("OFF\n3 1 0\n0.000 0.000 0.000\n1.000 0.000 0.000\n",
                   ASM_E_FORMAT, {"bad.off:4:", "file ends after 2 of 3 vertices"});
  // Too short for what the header claims: refused before reading on.
  expect_off_error("OFF\n3 1 0\n0 0 0\n1 0 0\n", ASM_E_FORMAT,
                   {"bad.off:2:", "header claims 3 vertices and 1 faces",
                    "only 12 bytes"});
}

TEST(IoOff, AbsurdCountsFailFastBeforeAllocating) {
  const auto t0 = std::chrono::steady_clock::now();
  asmesh::ReadLimits huge;
  huge.max_vertices = huge.max_triangles = ~std::size_t{0};
  expect_off_error("OFF\n1000000000000 1 0\n0 0 0\n", ASM_E_FORMAT,
                   {"bad.off:2:", "header claims 1000000000000 vertices",
                    "bytes after the header"},
                   huge);
  expect_off_error("OFF\n1000000000000 1 0\n0 0 0\n", ASM_E_LIMIT,
                   {"bad.off:2:", "1000000000000 vertices", "limit"});
  expect_off_error("OFF\n3 99999999999 0\n0 0 0\n", ASM_E_LIMIT,
                   {"99999999999 faces", "limit"});
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
                .count(),
            0.5);
}

TEST(IoOff, BadNumbersAndIndices) {
  expect_off_error("OFF\nx 1 0\n", ASM_E_FORMAT,
                   {"bad.off:2:", "vertex count 'x'"});
  expect_off_error("OFF\n-3 1 0\n", ASM_E_FORMAT, {"bad.off:2:", "'-3'"});
  expect_off_error("OFF\n3 1 0\n0 0 0\n1 zero 0\n0 1 0\n3 0 1 2\n",
                   ASM_E_FORMAT, {"bad.off:4:", "vertex 1", "'zero'"});
  expect_off_error("OFF\n3 1 0\n0.0 0.0 0.0\n1.0 0.0\n0.0 1.0 0.0\n3 0 1 2\n", ASM_E_FORMAT,
                   {"bad.off:4:", "vertex 1 has 2 coordinates"});
  expect_off_error("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", ASM_E_FORMAT,
                   {"bad.off:6:", "face 0", "vertex index 3", "out of range"});
  expect_off_error("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n", ASM_E_FORMAT,
                   {"bad.off:6:", "vertex index -1"});
  expect_off_error("OFF\n3 1 0\n0.0 0.0 0.0\n1 0 0\n0 1 0\n2 0 1\n", ASM_E_FORMAT,
                   {"bad.off:6:", "face 0 has 2 vertices"});
  expect_off_error("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4 0 1 2\n", ASM_E_FORMAT,
                   {"bad.off:6:", "face 0 has 3 vertex indices, expected 4"});
  expect_off_error("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 a\n", ASM_E_FORMAT,
                   {"bad.off:6:", "'a' is not an integer"});
  expect_off_error("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n99999999999 0 1 2\n",
                   ASM_E_FORMAT, {"bad.off:6:", "more than the line holds"});
  expect_off_error("OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n", ASM_E_FORMAT,
                   {"bad.off:2:", "no faces"});
}

TEST(IoOff, TriangleLimitCountsFanTriangles) {
  asmesh::ReadLimits limits;
  limits.max_triangles = 5;
  expect_off_error(kSquarePyramid, ASM_E_LIMIT,
                   {"bad.off:", "more than 5 triangles"}, limits);
}

TEST(IoOff, MissingFileAndUnwritablePath) {
  expect_error([] { io::read_off(tmp_path("missing.off"), {}); }, ASM_E_IO,
               {"cannot open", "missing.off", "No such file or directory"});
  expect_error([] { io::write_off(tmp_path("nope/x.off"), tetrahedron()); },
               ASM_E_IO, {"cannot open", "x.off", "for writing"});
}
