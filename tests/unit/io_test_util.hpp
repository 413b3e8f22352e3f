// Shared helpers of the io_*_test.cpp suites: small meshes built by hand,
// temporary files and error checks.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <iterator>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/mesh_data.hpp"
#include "io/io.hpp"

namespace iotest {

using asmesh::FieldData;
using asmesh::MeshData;

/// Regular octahedron (outward CCW), slightly perturbed so the coordinates
/// are not short decimals, with a conserved scalar field "c", a 3-component
/// field "u" and three metadata entries.
inline MeshData octahedron() {
  MeshData m;
  m.xyz = {1.0 / 3.0 + 1, 0.1,  -0.0, -1, 1e-300, 0.2,  0, 1, 2.0 / 7.0,
           0.3,           -1,   0,    0,  0.125,  1.1,  5e-324, 0, -1};
  m.tri = {0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4,
           2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5};
  FieldData c;
  c.name = "c";
  c.components = 1;
  c.flags = ASM_FIELD_CONSERVED;
  c.values = {0.5, 1.0 / 3.0, -2.5e-7, 4, 5, 6e300};
  FieldData u;
  u.name = "u";
  u.components = 3;
  for (int i = 0; i < 18; ++i) u.values.push_back(std::sqrt(i + 0.5) - 2);
  m.fields = {c, u};
  m.metadata = {{"time", "0.5"},
                {"note", "two\nlines, 100% sure\t"},
                {"empty", ""}};
  return m;
}

/// Tetrahedron (outward CCW), geometry only.
inline MeshData tetrahedron() {
  MeshData m;
  m.xyz = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  m.tri = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
  return m;
}

/// UV sphere with n_lat rings (poles included), outward CCW.
inline MeshData uv_sphere(int n_lat, int n_lon, double radius = 1,
                          double cx = 0, double cy = 0, double cz = 0) {
  MeshData m;
  const double pi = 3.14159265358979323846;
  auto add = [&](double x, double y, double z) {
    m.xyz.push_back(cx + radius * x);
    m.xyz.push_back(cy + radius * y);
    m.xyz.push_back(cz + radius * z);
  };
  auto face = [&](int a, int b, int c) {
    m.tri.push_back(a);
    m.tri.push_back(b);
    m.tri.push_back(c);
  };
  add(0, 0, 1);
  for (int i = 1; i < n_lat; ++i) {
    for (int j = 0; j < n_lon; ++j) {
      const double t = pi * i / n_lat, p = 2 * pi * j / n_lon;
      add(std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t));
    }
  }
  add(0, 0, -1);
  const int nv = static_cast<int>(m.xyz.size() / 3);
  auto ring = [&](int i, int j) { return 1 + (i - 1) * n_lon + (j % n_lon); };
  for (int j = 0; j < n_lon; ++j) face(0, ring(1, j), ring(1, j + 1));
  for (int i = 1; i < n_lat - 1; ++i) {
    for (int j = 0; j < n_lon; ++j) {
      const int a = ring(i, j), b = ring(i, j + 1), c = ring(i + 1, j),
                d = ring(i + 1, j + 1);
      face(a, c, b);
      face(b, c, d);
    }
  }
  for (int j = 0; j < n_lon; ++j)
    face(ring(n_lat - 1, j), nv - 1, ring(n_lat - 1, j + 1));
  return m;
}

// A per-test file name: CTest runs the cases of one executable as parallel
// processes, so two tests must never share a temporary file.
inline std::string tmp_path(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string prefix = info ? std::string(info->test_suite_name()) + "." + info->name() + "." : "";
  return std::string(ASMESH_TEST_TMP) + "/" + prefix + name;
}

inline std::string data_path(const std::string& name) {
  return std::string(ASMESH_TEST_DATA) + "/io/" + name;
}

inline void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  ASSERT_TRUE(f.good()) << path;
}

inline std::string read_bytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

/// Runs fn, expecting an asmesh::Error with this status whose message holds
/// every one of parts. Returns the message.
inline std::string expect_error(const std::function<void()>& fn,
                                asm_status status,
                                std::initializer_list<std::string> parts) {
  try {
    fn();
  } catch (const asmesh::Error& e) {
    EXPECT_EQ(e.status(), status) << e.what();
    for (const std::string& p : parts)
      EXPECT_NE(std::string(e.what()).find(p), std::string::npos)
          << "message '" << e.what() << "' lacks '" << p << "'";
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not an asmesh::Error: " << e.what();
    return "";
  }
  ADD_FAILURE() << "no error thrown";
  return "";
}

inline bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

/// Bit-for-bit equality of coordinates, triangles (same order), fields
/// (name, components, flags, values) and, if with_meta, metadata.
inline void expect_identical(const MeshData& a, const MeshData& b,
                             bool with_fields = true, bool with_meta = true) {
  EXPECT_TRUE(same_bits(a.xyz, b.xyz)) << "coordinates differ";
  EXPECT_EQ(a.tri, b.tri);
  if (with_fields) {
    ASSERT_EQ(a.fields.size(), b.fields.size());
    for (std::size_t i = 0; i < a.fields.size(); ++i) {
      EXPECT_EQ(a.fields[i].name, b.fields[i].name);
      EXPECT_EQ(a.fields[i].components, b.fields[i].components);
      EXPECT_EQ(a.fields[i].flags, b.fields[i].flags) << a.fields[i].name;
      EXPECT_TRUE(same_bits(a.fields[i].values, b.fields[i].values))
          << "field " << a.fields[i].name << " differs";
    }
  }
  if (with_meta) {
    EXPECT_EQ(a.metadata, b.metadata);
  }
}

}  // namespace iotest
