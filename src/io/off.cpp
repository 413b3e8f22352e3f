// OFF: "OFF", "nv nf ne", nv vertex lines, nf face lines "k i j l ...".
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "io/io.hpp"
#include "io/util.hpp"

namespace asmesh::io {
namespace {

using namespace detail;

// Next line with content after '#' comments are cut; false at the end.
bool next_content(LineReader& lines, std::string_view& line) {
  while (lines.next(line)) {
    line = strip_comment(line);
    std::string_view probe = line;
    std::string_view token;
    if (next_token(probe, token)) return true;
  }
  return false;
}

std::uint64_t parse_count(std::string_view& line, const char* what, const std::string& path,
                          std::size_t line_no) {
  std::string_view token;
  if (!next_token(line, token)) fail_at_line(path, line_no, "counts line has no ", what, " count");
  std::uint64_t n = 0;
  if (!parse_int(token, n))
    fail_at_line(path, line_no, what, " count ", quoted(token), " is not a non-negative integer");
  return n;
}

}  // namespace

MeshData read_off(const std::string& path, const ReadLimits& limits) {
  const std::string data = read_file_bytes(path);
  LineReader lines(data.data(), data.data() + data.size());
  std::string_view line;
  std::string_view token;

  if (!next_content(lines, line)) fail(ASM_E_FORMAT, path, ": empty file, expected 'OFF'");
  next_token(line, token);
  if (token != "OFF") fail_at_line(path, lines.line_no(), "expected 'OFF', found ", quoted(token));
  // The counts usually have their own line; some writers put them after OFF.
  std::string_view rest = line;
  if (!next_token(rest, token)) {
    if (!next_content(lines, line)) fail(ASM_E_FORMAT, path, ": file ends before the counts line");
  }
  const std::size_t counts_line = lines.line_no();
  const std::uint64_t nv = parse_count(line, "vertex", path, counts_line);
  const std::uint64_t nf = parse_count(line, "face", path, counts_line);
  // The edge count, if present, is ignored.

  if (nv > limits.max_vertices)
    fail(ASM_E_LIMIT, path, ":", counts_line, ": header claims ", nv,
         " vertices, more than the vertex limit of ", limits.max_vertices);
  if (nf > limits.max_triangles)
    fail(ASM_E_LIMIT, path, ":", counts_line, ": header claims ", nf,
         " faces, more than the triangle limit of ", limits.max_triangles);
  // Before allocating: a vertex line takes at least 6 bytes ("0 0 0\n"), a
  // face line at least 8 ("3 0 1 2\n"), the last one maybe without '\n'.
  const unsigned __int128 need =
      static_cast<unsigned __int128>(nv) * 6 + static_cast<unsigned __int128>(nf) * 8;
  if (need > static_cast<unsigned __int128>(lines.remaining()) + 1)
    fail_at_line(path, counts_line, "header claims ", nv, " vertices and ", nf,
                 " faces, but the file holds only ", lines.remaining(), " bytes after the header");
  if (nv == 0) fail_at_line(path, counts_line, "no vertices");
  if (nf == 0) fail_at_line(path, counts_line, "no faces");

  MeshData mesh;
  mesh.xyz.reserve(static_cast<std::size_t>(nv) * 3);
  mesh.tri.reserve(static_cast<std::size_t>(nf) * 3);
  for (std::uint64_t v = 0; v < nv; ++v) {
    if (!next_content(lines, line))
      fail_at_line(path, lines.line_no(), "file ends after ", v, " of ", nv, " vertices");
    for (int c = 0; c < 3; ++c) {
      if (!next_token(line, token))
        fail_at_line(path, lines.line_no(), "vertex ", v, " has ", c, " coordinates, expected 3");
      double x = 0;
      if (!parse_double(token, x))
        fail_at_line(path, lines.line_no(), "vertex ", v, ": coordinate ", quoted(token),
                     " is not a number");
      mesh.xyz.push_back(x);
    }
  }
  std::vector<std::int32_t> poly;
  for (std::uint64_t f = 0; f < nf; ++f) {
    if (!next_content(lines, line))
      fail_at_line(path, lines.line_no(), "file ends after ", f, " of ", nf, " faces");
    const std::size_t line_no = lines.line_no();
    std::uint64_t k = 0;
    next_token(line, token);
    if (!parse_int(token, k))
      fail_at_line(path, line_no, "face ", f, ": vertex count ", quoted(token),
                   " is not a non-negative integer");
    if (k < 3)
      fail_at_line(path, line_no, "face ", f, " has ", k, " vertices, expected at least 3");
    if (k > line.size())  // each index needs at least 2 bytes of the line
      fail_at_line(path, line_no, "face ", f, " claims ", k, " vertices, more than the line holds");
    poly.clear();
    for (std::uint64_t j = 0; j < k; ++j) {
      if (!next_token(line, token))
        fail_at_line(path, line_no, "face ", f, " has ", j, " vertex indices, expected ", k);
      std::int64_t index = 0;
      if (!parse_int(token, index))
        fail_at_line(path, line_no, "face ", f, ": vertex index ", quoted(token),
                     " is not an integer");
      if (index < 0 || static_cast<std::uint64_t>(index) >= nv)
        fail_at_line(path, line_no, "face ", f, ": vertex index ", index, " is out of range (", nv,
                     " vertices)");
      poly.push_back(static_cast<std::int32_t>(index));
    }
    // Anything after the indices (a face colour) is ignored.
    if (mesh.triangle_count() + (k - 2) > limits.max_triangles)
      fail(ASM_E_LIMIT, path, ":", line_no, ": more than ", limits.max_triangles,
           " triangles (the triangle limit)");
    append_fan(mesh.tri, poly.data(), poly.size());
  }
  return mesh;
}

void write_off(const std::string& path, const MeshData& mesh) {
  check_mesh_data(mesh, cannot_write(path));
  OutputFile out(path);
  std::string& b = out.buffer();
  b += "OFF\n";
  append_int(b, mesh.vertex_count());
  b += ' ';
  append_int(b, mesh.triangle_count());
  b += " 0\n";
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    append_xyz_line(b, &mesh.xyz[3 * v]);
    out.maybe_flush();
  }
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    b += '3';
    for (int c = 0; c < 3; ++c) {
      b += ' ';
      append_int(b, mesh.tri[3 * t + c]);
    }
    b += '\n';
    out.maybe_flush();
  }
  out.close();
}

}  // namespace asmesh::io
