// VTK XML PolyData (.vtp) and ParaView collection (.pvd) writers (src/io).
#include <gtest/gtest.h>

#include <cstring>
#include <map>
#include <string>

#include "io_test_util.hpp"

using namespace iotest;
namespace io = asmesh::io;

namespace {

// A written .vtp taken apart: its XML part and each appended array's bytes,
// by array name.
struct Vtp {
  std::string xml;
  std::map<std::string, std::string> arrays;
  std::map<std::string, std::string> elements;  // the <DataArray .../> text
};

Vtp parse_vtp(const std::string& file) {
  Vtp v;
  const std::string marker = "<AppendedData encoding=\"raw\">\n_";
  const std::size_t at = file.find(marker);
  EXPECT_NE(at, std::string::npos);
  if (at == std::string::npos) return v;
  v.xml = file.substr(0, at);
  const std::size_t base = at + marker.size();
  // Every <DataArray ... Name="..." ... offset="..."/> element.
  auto attribute = [](const std::string& element, const std::string& key) {
    const std::size_t k = element.find(" " + key + "=\"");
    if (k == std::string::npos) return std::string();
    const std::size_t b = k + key.size() + 3;
    return element.substr(b, element.find('"', b) - b);
  };
  for (std::size_t p = v.xml.find("<DataArray"); p != std::string::npos;
       p = v.xml.find("<DataArray", p + 1)) {
    const std::string element = v.xml.substr(p, v.xml.find("/>", p) + 2 - p);
    const std::string name = attribute(element, "Name");
    const std::size_t off = base + std::stoull(attribute(element, "offset"));
    std::uint64_t n = 0;
    EXPECT_LE(off + 8, file.size());
    std::memcpy(&n, file.data() + off, 8);
    EXPECT_LE(off + 8 + n, file.size());
    v.arrays[name] = file.substr(off + 8, n);
    v.elements[name] = element;
  }
  EXPECT_EQ(file.substr(file.size() - 28), "\n</AppendedData>\n</VTKFile>\n");
  return v;
}

template <class T>
std::vector<T> values_of(const std::string& bytes) {
  std::vector<T> out(bytes.size() / sizeof(T));
  std::memcpy(out.data(), bytes.data(), out.size() * sizeof(T));
  return out;
}

}  // namespace

TEST(IoVtk, VtpHoldsPointsTrianglesFieldsSurfaceIdsAndMetadata) {
  const MeshData m = octahedron();
  const std::vector<int32_t> ids = {0, 0, 1, 1, 2, 2};
  io::write_vtp(tmp_path("octa.vtp"), m, &ids);
  const Vtp v = parse_vtp(read_bytes(tmp_path("octa.vtp")));
  EXPECT_NE(v.xml.find("<VTKFile type=\"PolyData\" version=\"1.0\" "
                       "byte_order=\"LittleEndian\" header_type=\"UInt64\">"),
            std::string::npos);
  EXPECT_NE(v.xml.find("NumberOfPoints=\"6\""), std::string::npos);
  EXPECT_NE(v.xml.find("NumberOfPolys=\"8\""), std::string::npos);
  EXPECT_NE(v.xml.find("<PointData Scalars=\"c\">"), std::string::npos);
  ASSERT_EQ(v.arrays.size(), 6u);  // Points, connectivity, offsets, c, u, surface_id

  EXPECT_NE(v.elements.at("Points").find("type=\"Float64\""), std::string::npos);
  EXPECT_NE(v.elements.at("Points").find("NumberOfComponents=\"3\""), std::string::npos);
  EXPECT_TRUE(same_bits(values_of<double>(v.arrays.at("Points")), m.xyz));

  EXPECT_NE(v.elements.at("connectivity").find("type=\"Int64\""), std::string::npos);
  const std::vector<int64_t> conn = values_of<int64_t>(v.arrays.at("connectivity"));
  EXPECT_EQ(std::vector<int32_t>(conn.begin(), conn.end()), m.tri);
  const std::vector<int64_t> offs = values_of<int64_t>(v.arrays.at("offsets"));
  ASSERT_EQ(offs.size(), 8u);
  for (std::size_t t = 0; t < 8; ++t) EXPECT_EQ(offs[t], static_cast<int64_t>(3 * t + 3));

  EXPECT_EQ(v.elements.at("c").find("NumberOfComponents"), std::string::npos);
  EXPECT_TRUE(same_bits(values_of<double>(v.arrays.at("c")), m.fields[0].values));
  EXPECT_NE(v.elements.at("u").find("NumberOfComponents=\"3\""), std::string::npos);
  EXPECT_TRUE(same_bits(values_of<double>(v.arrays.at("u")), m.fields[1].values));
  EXPECT_NE(v.elements.at("surface_id").find("type=\"Int32\""), std::string::npos);
  EXPECT_EQ(values_of<int32_t>(v.arrays.at("surface_id")), ids);

  // Metadata: one-tuple string arrays of character codes ended by 0.
  EXPECT_NE(v.xml.find("<Array type=\"String\" Name=\"time\" NumberOfTuples=\"1\" "
                       "format=\"ascii\">\n48 46 53 0\n</Array>"),
            std::string::npos);
  EXPECT_NE(v.xml.find("Name=\"empty\" NumberOfTuples=\"1\" format=\"ascii\">\n0\n"),
            std::string::npos);
}

TEST(IoVtk, VtpWithoutFieldsOrIds) {
  io::write_vtp(tmp_path("tetra.vtp"), tetrahedron(), nullptr);
  const Vtp v = parse_vtp(read_bytes(tmp_path("tetra.vtp")));
  EXPECT_EQ(v.arrays.size(), 3u);
  EXPECT_EQ(v.xml.find("FieldData"), std::string::npos);
  EXPECT_NE(v.xml.find("<PointData>"), std::string::npos);
}

TEST(IoVtk, NamesAreXmlEscaped) {
  MeshData m = tetrahedron();
  m.fields.push_back({"a<b&\"c\"", 1, 0, {1, 2, 3, 4}});
  m.metadata["k"] = "v";
  io::write_vtp(tmp_path("esc.vtp"), m, nullptr);
  const std::string text = read_bytes(tmp_path("esc.vtp"));
  EXPECT_NE(text.find("Name=\"a&lt;b&amp;&quot;c&quot;\""), std::string::npos);
}

TEST(IoVtk, Errors) {
  const std::vector<int32_t> ids = {0, 0};
  expect_error([&] { io::write_vtp(tmp_path("ids.vtp"), tetrahedron(), &ids); },
               ASM_E_INVALID_ARGUMENT, {"ids.vtp", "2 surface ids for 4 vertices"});
  expect_error([] { io::write_vtp(tmp_path("no/dir/x.vtp"), tetrahedron(), nullptr); },
               ASM_E_IO, {"cannot open", "x.vtp", "for writing"});
  expect_error([] { io::write_pvd(tmp_path("no/dir/x.pvd"), {}); }, ASM_E_IO,
               {"cannot open", "x.pvd"});
}

TEST(IoVtk, PvdListsFramesWithTimes) {
  io::write_pvd(tmp_path("series.pvd"),
                {{0.0, "s_000000.vtp"}, {0.125, "s_000001.vtp"}, {1e-3, "a&b.vtp"}});
  const std::string text = read_bytes(tmp_path("series.pvd"));
  EXPECT_NE(text.find("<VTKFile type=\"Collection\" version=\"0.1\""), std::string::npos);
  EXPECT_NE(text.find("<DataSet timestep=\"0\" group=\"\" part=\"0\" file=\"s_000000.vtp\"/>"),
            std::string::npos);
  EXPECT_NE(text.find("<DataSet timestep=\"0.125\" group=\"\" part=\"0\" file=\"s_000001.vtp\"/>"),
            std::string::npos);
  EXPECT_NE(text.find("timestep=\"0.001\" group=\"\" part=\"0\" file=\"a&amp;b.vtp\""),
            std::string::npos);
  EXPECT_NE(text.find("</Collection>\n</VTKFile>\n"), std::string::npos);
}
