// asm_mesh_read/write/encode/decode and the VTK time series (asm_series_*).
#include "io/io.hpp"

#include <sys/stat.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "capi/guard.hpp"

using asmesh::fail;
using asmesh::capi::guarded;
using asmesh::capi::params_or_default;
using asmesh::capi::read_limits;
using asmesh::capi::require;

struct asm_series {
  std::string directory;
  std::string prefix;
  std::vector<std::pair<double, std::string>> frames;
};

namespace {

void check_format(int32_t format) {
  if (format < ASM_FORMAT_AUTO || format > ASM_FORMAT_DRACO)
    fail(ASM_E_INVALID_ARGUMENT, "format = ", format, " is not one of the ASM_FORMAT_* values");
}

asmesh::io::DracoOptions draco_options(const asmesh::Params& p) {
  asmesh::io::DracoOptions o;
  o.bits = static_cast<int>(p.get_int(ASM_PARAM_DRACO_BITS));
  o.speed = static_cast<int>(p.get_int(ASM_PARAM_DRACO_SPEED));
  return o;
}

asm_mesh* build(asmesh::MeshData d, const asmesh::Params& p, const std::string& origin) {
  try {
    return new asm_mesh{asmesh::SurfaceMesh::from_data(
        std::move(d), static_cast<size_t>(p.get_int(ASM_PARAM_MAX_VERTICES)))};
  } catch (const asmesh::Error& e) {
    throw asmesh::Error(e.status(), origin + ": " + e.what());
  }
}

}  // namespace

extern "C" {

ASM_API asm_status asm_mesh_read(asm_mesh** out, const char* path, int32_t format,
                                 const asm_params* params) {
  return guarded("asm_mesh_read", [&] {
    require(out, "out");
    *out = nullptr;
    require(path, "path");
    check_format(format);
    const asmesh::Params& p = params_or_default(params);
    *out = build(asmesh::io::read_file(path, format, read_limits(p)), p, path);
  });
}

ASM_API asm_status asm_mesh_write(const asm_mesh* mesh, const char* path, int32_t format,
                                  const asm_params* params) {
  return guarded("asm_mesh_write", [&] {
    require(mesh, "mesh");
    require(path, "path");
    check_format(format);
    const asmesh::Params& p = params_or_default(params);
    asmesh::io::write_file(path, mesh->mesh.to_data(), format, draco_options(p),
                           p.get_int(ASM_PARAM_PLY_ASCII) != 0, &mesh->mesh.surface_ids());
  });
}

ASM_API asm_status asm_mesh_encode(void** out, size_t* out_size, const asm_mesh* mesh,
                                   const asm_params* params) {
  return guarded("asm_mesh_encode", [&] {
    require(out, "out");
    require(out_size, "out_size");
    *out = nullptr;
    *out_size = 0;
    require(mesh, "mesh");
    const std::vector<unsigned char> bytes =
        asmesh::io::encode_draco(mesh->mesh.to_data(), draco_options(params_or_default(params)));
    void* buf = std::malloc(bytes.empty() ? 1 : bytes.size());
    if (!buf) throw std::bad_alloc();
    std::memcpy(buf, bytes.data(), bytes.size());
    *out = buf;
    *out_size = bytes.size();
  });
}

ASM_API asm_status asm_mesh_decode(asm_mesh** out, const void* data, size_t size,
                                   const asm_params* params) {
  return guarded("asm_mesh_decode", [&] {
    require(out, "out");
    *out = nullptr;
    require(data, "data");
    if (size == 0) fail(ASM_E_FORMAT, "the buffer is empty");
    const asmesh::Params& p = params_or_default(params);
    *out = build(asmesh::io::decode_draco(data, size, read_limits(p)), p, "Draco buffer");
  });
}

ASM_API asm_status asm_series_create(asm_series** out, const char* directory, const char* prefix) {
  return guarded("asm_series_create", [&] {
    require(out, "out");
    *out = nullptr;
    require(directory, "directory");
    require(prefix, "prefix");
    struct stat st {};
    if (stat(directory, &st) != 0 || !S_ISDIR(st.st_mode))
      fail(ASM_E_IO, "directory '", directory, "' does not exist");
    asmesh::capi::require_name(prefix, "prefix", true);
    *out = new asm_series{directory, prefix, {}};
  });
}

ASM_API asm_status asm_series_write(asm_series* series, const asm_mesh* mesh, double time) {
  return guarded("asm_series_write", [&] {
    require(series, "series");
    require(mesh, "mesh");
    if (!std::isfinite(time)) fail(ASM_E_INVALID_ARGUMENT, "time = ", time, " is not finite");
    if (!series->frames.empty() && time < series->frames.back().first)
      fail(ASM_E_INVALID_ARGUMENT, "time = ", time, " is before the previous frame's time ",
           series->frames.back().first);
    char name[96];
    std::snprintf(name, sizeof name, "%s_%06zu.vtp", series->prefix.c_str(), series->frames.size());
    asmesh::io::write_vtp(series->directory + "/" + name, mesh->mesh.to_data(),
                          &mesh->mesh.surface_ids());
    series->frames.emplace_back(time, name);
    try {
      asmesh::io::write_pvd(series->directory + "/" + series->prefix + ".pvd", series->frames);
    } catch (...) {
      series->frames.pop_back();
      throw;
    }
  });
}

ASM_API void asm_series_destroy(asm_series* series) { delete series; }

}  // extern "C"
