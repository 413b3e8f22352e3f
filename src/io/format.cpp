// Format detection and dispatch.
#include <cctype>
#include <cstdint>
#include <string>

#include "io/io.hpp"
#include "io/util.hpp"

namespace asmesh::io {

std::int32_t format_from_path(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  const std::size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash))
    fail(ASM_E_UNSUPPORTED, "cannot tell the format of '", path,
         "': no file extension (known: .obj .off .ply .vtp .drc)");
  std::string ext = path.substr(dot + 1);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == "obj") return ASM_FORMAT_OBJ;
  if (ext == "off") return ASM_FORMAT_OFF;
  if (ext == "ply") return ASM_FORMAT_PLY;
  if (ext == "vtp") return ASM_FORMAT_VTP;
  if (ext == "drc" || ext == "draco") return ASM_FORMAT_DRACO;
  fail(ASM_E_UNSUPPORTED, "cannot tell the format of '", path, "': unknown extension '.",
       path.substr(dot + 1), "' (known: .obj .off .ply .vtp .drc)");
}

MeshData read_file(const std::string& path, std::int32_t format, const ReadLimits& limits) {
  if (format == ASM_FORMAT_AUTO) format = format_from_path(path);
  switch (format) {
    case ASM_FORMAT_OBJ:
      return read_obj(path, limits);
    case ASM_FORMAT_OFF:
      return read_off(path, limits);
    case ASM_FORMAT_PLY:
      return read_ply(path, limits);
    case ASM_FORMAT_DRACO:
      return read_draco(path, limits);
    case ASM_FORMAT_VTP:
      fail(ASM_E_UNSUPPORTED, "cannot read '", path, "': VTK PolyData (.vtp) is write-only");
    default:
      fail(ASM_E_INVALID_ARGUMENT, "cannot read '", path, "': unknown format code ", format);
  }
}

void write_file(const std::string& path, const MeshData& mesh, std::int32_t format,
                const DracoOptions& draco, bool ply_ascii,
                const std::vector<std::int32_t>* surface_ids) {
  if (format == ASM_FORMAT_AUTO) format = format_from_path(path);
  switch (format) {
    case ASM_FORMAT_OBJ:
      write_obj(path, mesh);
      return;
    case ASM_FORMAT_OFF:
      write_off(path, mesh);
      return;
    case ASM_FORMAT_PLY:
      write_ply(path, mesh, ply_ascii);
      return;
    case ASM_FORMAT_VTP:
      write_vtp(path, mesh, surface_ids);
      return;
    case ASM_FORMAT_DRACO:
      write_draco(path, mesh, draco);
      return;
    default:
      fail(ASM_E_INVALID_ARGUMENT, "cannot write '", path, "': unknown format code ", format);
  }
}

}  // namespace asmesh::io
