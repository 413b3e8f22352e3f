// VTK XML PolyData (.vtp, raw appended binary) and ParaView collections
// (.pvd). Write-only.
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "io/io.hpp"
#include "io/util.hpp"

namespace asmesh::io {
namespace {

using namespace detail;

constexpr bool kHostBigEndian = __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__;

/// Text safe inside an XML attribute value.
std::string xml_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      case '\n':
        out += "&#10;";
        break;
      case '\r':
        out += "&#13;";
        break;
      case '\t':
        out += "&#9;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// One array of the appended block: its XML element (with the offset filled
// in) and where its bytes come from.
struct Appended {
  std::string xml_before_offset;  // up to and including offset="
  std::string xml_after_offset;   // from the closing quote on
  const void* data = nullptr;     // raw values in host byte order
  std::uint64_t bytes = 0;
  std::vector<std::int64_t> owned_i64;  // for arrays built here
};

Appended data_array(const char* type, const std::string& name, int components, const void* data,
                    std::uint64_t bytes) {
  Appended a;
  a.xml_before_offset =
      std::string("<DataArray type=\"") + type + "\" Name=\"" + xml_escape(name) + "\"";
  if (components > 1)
    a.xml_before_offset += " NumberOfComponents=\"" + std::to_string(components) + "\"";
  a.xml_before_offset += " format=\"appended\" offset=\"";
  a.xml_after_offset = "\"/>\n";
  a.data = data;
  a.bytes = bytes;
  return a;
}

}  // namespace

void write_vtp(const std::string& path, const MeshData& mesh,
               const std::vector<std::int32_t>* surface_ids) {
  check_mesh_data(mesh, cannot_write(path));
  const std::size_t nv = mesh.vertex_count();
  const std::size_t nt = mesh.triangle_count();
  if (surface_ids && surface_ids->size() != nv)
    fail(ASM_E_INVALID_ARGUMENT, "cannot write '", path, "': ", surface_ids->size(),
         " surface ids for ", nv, " vertices");

  // Points, then Polys, then PointData arrays, in the order of the file.
  Appended points =
      data_array("Float64", "Points", 3, mesh.xyz.data(), mesh.xyz.size() * sizeof(double));
  Appended connectivity;
  Appended offsets;
  {
    std::vector<std::int64_t> conn(mesh.tri.begin(), mesh.tri.end());
    std::vector<std::int64_t> offs(nt);
    for (std::size_t t = 0; t < nt; ++t) offs[t] = static_cast<std::int64_t>(3 * (t + 1));
    connectivity =
        data_array("Int64", "connectivity", 1, nullptr, conn.size() * sizeof(std::int64_t));
    connectivity.owned_i64 = std::move(conn);
    offsets = data_array("Int64", "offsets", 1, nullptr, offs.size() * sizeof(std::int64_t));
    offsets.owned_i64 = std::move(offs);
  }
  std::vector<Appended> point_data;
  for (const FieldData& f : mesh.fields)
    point_data.push_back(data_array("Float64", f.name, f.components, f.values.data(),
                                    f.values.size() * sizeof(double)));
  if (surface_ids)
    point_data.push_back(data_array("Int32", "surface_id", 1, surface_ids->data(),
                                    surface_ids->size() * sizeof(std::int32_t)));

  std::vector<Appended*> order = {&points, &connectivity, &offsets};
  for (Appended& a : point_data) order.push_back(&a);
  std::uint64_t offset = 0;
  std::vector<std::uint64_t> offsets_of(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    offsets_of[i] = offset;
    offset += sizeof(std::uint64_t) + order[i]->bytes;
  }
  auto element = [&](std::size_t i) {
    return order[i]->xml_before_offset + std::to_string(offsets_of[i]) + order[i]->xml_after_offset;
  };

  OutputFile out(path);
  std::string& b = out.buffer();
  b += "<?xml version=\"1.0\"?>\n";
  b += "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"";
  b += kHostBigEndian ? "BigEndian" : "LittleEndian";
  b += "\" header_type=\"UInt64\">\n<PolyData>\n";
  if (!mesh.metadata.empty()) {
    // Metadata as one-tuple string arrays (ASCII: character codes, each
    // string ended by 0), shown by ParaView under Field Data.
    b += "<FieldData>\n";
    for (const auto& [key, value] : mesh.metadata) {
      b += "<Array type=\"String\" Name=\"" + xml_escape(key) +
           "\" NumberOfTuples=\"1\" format=\"ascii\">\n";
      for (const char c : value) {
        append_int(b, static_cast<int>(static_cast<unsigned char>(c)));
        b += ' ';
      }
      b += "0\n</Array>\n";
      out.maybe_flush();
    }
    b += "</FieldData>\n";
  }
  b += "<Piece NumberOfPoints=\"" + std::to_string(nv) +
       "\" NumberOfVerts=\"0\" NumberOfLines=\"0\" NumberOfStrips=\"0\" "
       "NumberOfPolys=\"" +
       std::to_string(nt) + "\">\n";
  b += "<PointData";
  for (const FieldData& f : mesh.fields) {
    if (f.components == 1) {
      b += " Scalars=\"" + xml_escape(f.name) + "\"";
      break;
    }
  }
  b += ">\n";
  for (std::size_t i = 3; i < order.size(); ++i) b += element(i);
  b += "</PointData>\n<CellData>\n</CellData>\n";
  b += "<Points>\n" + element(0) + "</Points>\n";
  b += "<Polys>\n" + element(1) + element(2) + "</Polys>\n";
  b += "</Piece>\n</PolyData>\n<AppendedData encoding=\"raw\">\n_";
  for (const Appended* a : order) {
    const std::uint64_t n = a->bytes;
    out.write(&n, sizeof n);
    const void* data = a->data;
    if (!a->owned_i64.empty()) data = a->owned_i64.data();
    out.write(data, static_cast<std::size_t>(n));
  }
  b += "\n</AppendedData>\n</VTKFile>\n";
  out.close();
}

void write_pvd(const std::string& path, const std::vector<std::pair<double, std::string>>& frames) {
  OutputFile out(path);
  std::string& b = out.buffer();
  b += "<?xml version=\"1.0\"?>\n";
  b += "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"";
  b += kHostBigEndian ? "BigEndian" : "LittleEndian";
  b += "\">\n<Collection>\n";
  for (const auto& [time, file] : frames) {
    b += "<DataSet timestep=\"";
    append_double(b, time);
    b += "\" group=\"\" part=\"0\" file=\"" + xml_escape(file) + "\"/>\n";
    out.maybe_flush();
  }
  b += "</Collection>\n</VTKFile>\n";
  out.close();
}

}  // namespace asmesh::io
