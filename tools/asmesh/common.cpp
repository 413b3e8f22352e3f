#include "common.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sys/stat.h>

namespace asmcli {

void check(asm_status status, int exit_code) {
  if (status == ASM_OK) return;
  std::string message = asm_last_error();
  if (message.empty()) message = asm_status_string(status);
  throw CommandError(one_line(message), exit_code);
}

void check_argument(asm_status status) {
  const bool usage = status == ASM_E_INVALID_ARGUMENT || status == ASM_E_LIMIT;
  check(status, usage ? kExitUsage : kExitFailure);
}

// ------------------------------------------------------------------ Params ---

Params::Params() { check(asm_params_create(&p_)); }

void Params::set_int(int32_t key, int64_t value) {
  check(asm_params_set_int(p_, key, value), kExitUsage);
}

void Params::set_double(int32_t key, double value) {
  check(asm_params_set_double(p_, key, value), kExitUsage);
}

// -------------------------------------------------------------------- Mesh ---

Mesh& Mesh::operator=(Mesh&& o) noexcept {
  if (this != &o) {
    asm_mesh_destroy(m_);
    m_ = o.m_;
    o.m_ = nullptr;
  }
  return *this;
}

asm_mesh** Mesh::out() {
  asm_mesh_destroy(m_);
  m_ = nullptr;
  return &m_;
}

Mesh Mesh::read(const std::string& path) {
  Mesh m;
  check(asm_mesh_read(m.out(), path.c_str(), ASM_FORMAT_AUTO, nullptr));
  return m;
}

void Mesh::write(const std::string& path, const Params& params) const {
  check(asm_mesh_write(m_, path.c_str(), ASM_FORMAT_AUTO, params.get()));
}

size_t Mesh::vertex_count() const {
  size_t n = 0;
  check(asm_mesh_vertex_count(&n, m_));
  return n;
}

size_t Mesh::triangle_count() const {
  size_t n = 0;
  check(asm_mesh_triangle_count(&n, m_));
  return n;
}

size_t Mesh::surface_count() const {
  size_t n = 0;
  check(asm_mesh_surface_count(&n, m_));
  return n;
}

double Mesh::area(int32_t surface) const {
  double a = 0.0;
  check(asm_mesh_area(&a, m_, surface));
  return a;
}

double Mesh::volume(int32_t surface) const {
  double v = 0.0;
  check(asm_mesh_volume(&v, m_, surface));
  return v;
}

std::array<double, 3> Mesh::centroid(int32_t surface) const {
  std::array<double, 3> c{};
  check(asm_mesh_centroid(c.data(), m_, surface));
  return c;
}

std::vector<double> Mesh::vertices() const {
  const size_t n = vertex_count();
  std::vector<double> xyz(3 * n);
  check(asm_mesh_get_vertices(xyz.data(), n, m_));
  return xyz;
}

std::vector<int32_t> Mesh::triangles() const {
  const size_t n = triangle_count();
  std::vector<int32_t> t(3 * n);
  check(asm_mesh_get_triangles(t.data(), n, m_));
  return t;
}

std::vector<int32_t> Mesh::surface_ids() const {
  const size_t n = vertex_count();
  std::vector<int32_t> s(n);
  check(asm_mesh_get_surface_ids(s.data(), n, m_));
  return s;
}

// ------------------------------------------------------------------ Output ---

void add_output_options(CLI::App* sub, OutputOptions& o) {
  sub->add_option("OUT", o.path,
                  "Output file; the format follows the extension: .ply, .off, .obj, .vtp, .drc")
      ->required();
  sub->add_option("--quantization", o.quantization,
                  "Draco (.drc) only: quantize positions and fields to BITS bits (8..30); "
                  "0 writes exactly, bit for bit")
      ->type_name("BITS");
  sub->add_flag("--ascii", o.ascii, "PLY (.ply) only: write ASCII instead of binary");
}

void write_output(const Mesh& mesh, const OutputOptions& o) {
  const std::string ext = extension_of(o.path);
  if (o.quantization != 0 && ext != "drc" && ext != "draco")
    throw CommandError("--quantization applies to Draco (.drc) output only, not to '" +
                           o.path + "'",
                       kExitUsage);
  if (o.ascii && ext != "ply")
    throw CommandError("--ascii applies to PLY (.ply) output only, not to '" + o.path + "'",
                       kExitUsage);
  Params params;
  params.set_int(ASM_PARAM_DRACO_BITS, o.quantization);
  params.set_int(ASM_PARAM_PLY_ASCII, o.ascii ? 1 : 0);
  mesh.write(o.path, params);
}

void report_written(const Mesh& mesh, const std::string& path) {
  std::printf("wrote %s: %zu vertices, %zu triangles, %lld bytes\n", path.c_str(),
              mesh.vertex_count(), mesh.triangle_count(), file_size(path));
}

// ----------------------------------------------------------------- Helpers ---

namespace {

bool split_triple(const std::string& text, std::array<double, 3>& out) {
  size_t pos = 0;
  for (int i = 0; i < 3; ++i) {
    const size_t end = text.find(',', pos);
    if ((i < 2) != (end != std::string::npos)) return false;
    const std::string part = text.substr(pos, end == std::string::npos ? end : end - pos);
    if (part.empty()) return false;
    char* stop = nullptr;
    out[static_cast<size_t>(i)] = std::strtod(part.c_str(), &stop);
    if (stop == part.c_str() || *stop != '\0' || !std::isfinite(out[static_cast<size_t>(i)]))
      return false;
    pos = end + 1;
  }
  return true;
}

}  // namespace

CLI::Validator triple_validator(bool positive) {
  return CLI::Validator(
      [positive](std::string& text) -> std::string {
        std::array<double, 3> v{};
        if (!split_triple(text, v)) return "'" + text + "' is not three numbers X,Y,Z";
        if (positive && !(v[0] > 0 && v[1] > 0 && v[2] > 0))
          return "'" + text + "' must be three positive numbers";
        return "";
      },
      positive ? "A,B,C" : "X,Y,Z");
}

std::array<double, 3> parse_triple(const std::string& text) {
  std::array<double, 3> v{};
  if (!split_triple(text, v))
    throw CommandError("'" + text + "' is not three numbers X,Y,Z", kExitUsage);
  return v;
}

std::string extension_of(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  const size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot + 1);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

long long file_size(const std::string& path) {
  struct stat st {};
  if (stat(path.c_str(), &st) != 0) return -1;
  return static_cast<long long>(st.st_size);
}

std::string one_line(std::string text) {
  for (char& c : text)
    if (c == '\n' || c == '\r') c = ' ';
  while (!text.empty() && text.back() == ' ') text.pop_back();
  return text;
}

}  // namespace asmcli
