// Plain arrays describing a mesh: what readers produce and writers consume.
// It carries no connectivity; SurfaceMesh::from_data validates it and builds
// the connectivity (src/core/surface_mesh.hpp).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace asmesh {

/// A named per-vertex field: values[v * components + c].
struct FieldData {
  std::string name;
  int components = 1;
  std::uint32_t flags = 0;  // ASM_FIELD_* bits
  std::vector<double> values;
};

struct MeshData {
  std::vector<double> xyz;        // 3 per vertex
  std::vector<std::int32_t> tri;  // 3 per triangle, counter-clockwise outside
  std::vector<FieldData> fields;
  std::map<std::string, std::string> metadata;

  std::size_t vertex_count() const { return xyz.size() / 3; }
  std::size_t triangle_count() const { return tri.size() / 3; }
};

/// Limits a reader must respect before allocating anything.
struct ReadLimits {
  std::size_t max_vertices = 20000000;
  std::size_t max_triangles = 40000000;
};

}  // namespace asmesh
