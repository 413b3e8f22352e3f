// Wavefront OBJ: "v x y z" and "f a b c ..." records (geometry only).
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "io/io.hpp"
#include "io/util.hpp"

namespace asmesh::io {
namespace {

using namespace detail;

// One face-vertex token ("7", "7/2", "7//3", "-1/2/3") to a 0-based vertex
// index. Negative indices count back from the last vertex read so far.
std::int32_t face_vertex(std::string_view token, std::size_t n_vertices, const std::string& path,
                         std::size_t line) {
  const std::string_view head = token.substr(0, token.find('/'));
  std::int64_t index = 0;
  if (!parse_int(head, index))
    fail_at_line(path, line, "face index ", quoted(head), " is not an integer");
  if (index == 0) fail_at_line(path, line, "face index 0 is invalid (OBJ indices start at 1)");
  const std::int64_t n = static_cast<std::int64_t>(n_vertices);
  const std::int64_t resolved = index > 0 ? index - 1 : n + index;
  if (resolved < 0 || resolved >= n)
    fail_at_line(path, line, "face index ", index, " is out of range: ", n,
                 " vertices are defined so far");
  return static_cast<std::int32_t>(resolved);
}

}  // namespace

MeshData read_obj(const std::string& path, const ReadLimits& limits) {
  const std::string data = read_file_bytes(path);
  MeshData mesh;
  LineReader lines(data.data(), data.data() + data.size());
  std::string_view line;
  std::string_view token;
  std::vector<std::int32_t> poly;
  while (lines.next(line)) {
    line = strip_comment(line);
    if (!next_token(line, token)) continue;
    if (token == "v") {
      if (mesh.vertex_count() >= limits.max_vertices)
        fail(ASM_E_LIMIT, path, ":", lines.line_no(), ": more than ", limits.max_vertices,
             " vertices (the vertex limit)");
      for (int c = 0; c < 3; ++c) {
        if (!next_token(line, token))
          fail_at_line(path, lines.line_no(), "vertex record has ", c, " coordinates, expected 3");
        double x = 0;
        if (!parse_double(token, x))
          fail_at_line(path, lines.line_no(), "vertex coordinate ", quoted(token),
                       " is not a number");
        mesh.xyz.push_back(x);
      }
      // A fourth value (w) or vertex colours are ignored.
    } else if (token == "f") {
      poly.clear();
      while (next_token(line, token))
        poly.push_back(face_vertex(token, mesh.vertex_count(), path, lines.line_no()));
      if (poly.size() < 3)
        fail_at_line(path, lines.line_no(), "face has ", poly.size(),
                     " vertices, expected at least 3");
      if (mesh.triangle_count() + (poly.size() - 2) > limits.max_triangles)
        fail(ASM_E_LIMIT, path, ":", lines.line_no(), ": more than ", limits.max_triangles,
             " triangles (the triangle limit)");
      append_fan(mesh.tri, poly.data(), poly.size());
    }
    // vt, vn, g, o, s, usemtl, mtllib, l, p and unknown records: ignored.
  }
  if (mesh.xyz.empty()) fail(ASM_E_FORMAT, path, ": no vertices (no 'v' records)");
  if (mesh.tri.empty()) fail(ASM_E_FORMAT, path, ": no faces (no 'f' records)");
  return mesh;
}

void write_obj(const std::string& path, const MeshData& mesh) {
  check_mesh_data(mesh, cannot_write(path));
  OutputFile out(path);
  std::string& b = out.buffer();
  b += "# asmesh: ";
  append_int(b, mesh.vertex_count());
  b += " vertices, ";
  append_int(b, mesh.triangle_count());
  b += " triangles\n";
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    b += "v ";
    append_xyz_line(b, &mesh.xyz[3 * v]);
    out.maybe_flush();
  }
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    b += 'f';
    for (int c = 0; c < 3; ++c) {
      b += ' ';
      append_int(b, static_cast<std::int64_t>(mesh.tri[3 * t + c]) + 1);
    }
    b += '\n';
    out.maybe_flush();
  }
  out.close();
}

}  // namespace asmesh::io
