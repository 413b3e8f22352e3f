// asm_mesh_*: creation, generators, copies, counts, copy-out, measures.
#include <cmath>
#include <cstring>

#include "capi/guard.hpp"
#include "core/generators.hpp"
#include "core/log.hpp"

using asmesh::fail;
using asmesh::capi::guarded;
using asmesh::capi::require;

namespace {

asmesh::Vec3 center_or_origin(const double* c) {
  return c ? asmesh::Vec3(c[0], c[1], c[2]) : asmesh::Vec3::Zero();
}

void check_surface(const asm_mesh* mesh, int32_t surface) {
  if (surface < ASM_ALL_SURFACES || surface >= mesh->mesh.surface_count())
    fail(ASM_E_INVALID_ARGUMENT, "surface ", surface, " does not exist (the mesh has ",
         mesh->mesh.surface_count(), " surfaces; use 0..", mesh->mesh.surface_count() - 1,
         " or ASM_ALL_SURFACES)");
}

void check_capacity(size_t capacity, size_t needed, const char* unit) {
  if (capacity < needed)
    fail(ASM_E_INVALID_ARGUMENT, "capacity ", capacity, " is too small: ", needed, " ", unit,
         " are needed");
}

// Level guard against the node cap before a generator allocates anything.
void check_level_cap(int32_t subdivisions) {
  if (subdivisions < 0 || subdivisions > asmesh::kMaxSubdivisions)
    fail(ASM_E_INVALID_ARGUMENT, "subdivisions = ", subdivisions, " is outside 0..",
         asmesh::kMaxSubdivisions);
  const double n = 10.0 * std::pow(4.0, subdivisions) + 2.0;
  const double cap = static_cast<double>(asmesh::default_params().get_int(ASM_PARAM_MAX_VERTICES));
  if (n > cap)
    fail(ASM_E_LIMIT, "subdivisions = ", subdivisions, " would create ", n,
         " vertices, more than the cap of ", cap);
}

}  // namespace

extern "C" {

ASM_API asm_status asm_mesh_create(asm_mesh** out, const double* xyz, size_t n_vertices,
                                   const int32_t* triangles, size_t n_triangles) {
  return guarded("asm_mesh_create", [&] {
    require(out, "out");
    *out = nullptr;
    require(xyz, "xyz");
    require(triangles, "triangles");
    const size_t cap =
        static_cast<size_t>(asmesh::default_params().get_int(ASM_PARAM_MAX_VERTICES));
    if (n_vertices > cap)
      fail(ASM_E_LIMIT, "n_vertices = ", n_vertices, " exceeds the cap of ", cap, " vertices");
    if (n_triangles > 2 * cap + 16)
      fail(ASM_E_LIMIT, "n_triangles = ", n_triangles, " exceeds the cap of ", 2 * cap + 16,
           " triangles");
    asmesh::MeshData d;
    d.xyz.assign(xyz, xyz + 3 * n_vertices);
    d.tri.assign(triangles, triangles + 3 * n_triangles);
    auto* m = new asm_mesh{asmesh::SurfaceMesh::from_data(std::move(d), cap)};
    *out = m;
  });
}

ASM_API asm_status asm_mesh_create_sphere(asm_mesh** out, int32_t subdivisions, double radius,
                                          const double* center) {
  return guarded("asm_mesh_create_sphere", [&] {
    require(out, "out");
    *out = nullptr;
    check_level_cap(subdivisions);
    if (!(std::isfinite(radius) && radius > 0.0))
      fail(ASM_E_INVALID_ARGUMENT, "radius = ", radius, " must be finite and positive");
    *out = new asm_mesh{asmesh::make_sphere(subdivisions, radius, center_or_origin(center))};
  });
}

ASM_API asm_status asm_mesh_create_ellipsoid(asm_mesh** out, int32_t subdivisions, double a,
                                             double b, double c, const double* center) {
  return guarded("asm_mesh_create_ellipsoid", [&] {
    require(out, "out");
    *out = nullptr;
    check_level_cap(subdivisions);
    *out = new asm_mesh{
        asmesh::make_ellipsoid(subdivisions, asmesh::Vec3(a, b, c), center_or_origin(center))};
  });
}

ASM_API asm_status asm_mesh_create_star(asm_mesh** out, int32_t subdivisions, asm_radius_fn radius,
                                        const double* center, void* user_data) {
  return guarded("asm_mesh_create_star", [&] {
    require(out, "out");
    *out = nullptr;
    if (!radius) fail(ASM_E_INVALID_ARGUMENT, "argument 'radius' is NULL");
    check_level_cap(subdivisions);
    auto fn = [&](const double* dirs, size_t n, double* r) {
      const int rc = radius(r, dirs, n, user_data);
      if (rc != 0) fail(ASM_E_CALLBACK, "the radius callback returned ", rc);
    };
    *out = new asm_mesh{asmesh::make_star(subdivisions, center_or_origin(center), fn)};
  });
}

ASM_API void asm_mesh_destroy(asm_mesh* mesh) { delete mesh; }

ASM_API asm_status asm_mesh_clone(asm_mesh** out, const asm_mesh* mesh) {
  return guarded("asm_mesh_clone", [&] {
    require(out, "out");
    *out = nullptr;
    require(mesh, "mesh");
    *out = new asm_mesh(*mesh);
  });
}

ASM_API asm_status asm_mesh_merge(asm_mesh** out, const asm_mesh* a, const asm_mesh* b) {
  return guarded("asm_mesh_merge", [&] {
    require(out, "out");
    *out = nullptr;
    require(a, "a");
    require(b, "b");
    asmesh::MeshData da = a->mesh.to_data(), db = b->mesh.to_data();
    const auto offset = static_cast<int32_t>(da.vertex_count());
    da.xyz.insert(da.xyz.end(), db.xyz.begin(), db.xyz.end());
    for (int32_t i : db.tri) da.tri.push_back(i + offset);
    // Fields present in both with the same components are kept (a's flags);
    // every other field is dropped with a warning.
    std::vector<asmesh::FieldData> kept;
    for (asmesh::FieldData& f : da.fields) {
      const asmesh::FieldData* g = nullptr;
      for (const asmesh::FieldData& x : db.fields)
        if (x.name == f.name) g = &x;
      if (g && g->components == f.components) {
        f.values.insert(f.values.end(), g->values.begin(), g->values.end());
        kept.push_back(std::move(f));
      } else if (g) {
        asmesh::log_message(ASM_LOG_WARNING, "asm_mesh_merge: field '" + f.name + "' has " +
                                                 std::to_string(f.components) +
                                                 " components in a but " +
                                                 std::to_string(g->components) + " in b: dropped");
      } else {
        asmesh::log_message(ASM_LOG_WARNING,
                            "asm_mesh_merge: field '" + f.name + "' is only in a: dropped");
      }
    }
    for (const asmesh::FieldData& g : db.fields)
      if (!a->mesh.find_field(g.name))
        asmesh::log_message(ASM_LOG_WARNING,
                            "asm_mesh_merge: field '" + g.name + "' is only in b: dropped");
    da.fields = std::move(kept);
    for (const auto& kv : db.metadata) da.metadata.emplace(kv.first, kv.second);
    const size_t cap =
        static_cast<size_t>(asmesh::default_params().get_int(ASM_PARAM_MAX_VERTICES));
    // Both meshes' length-scale callbacks (a's first); the time is a's.
    if (a->length_scales.size() + b->length_scales.size() > ASM_MAX_LENGTH_SCALES)
      fail(ASM_E_LIMIT, "a holds ", a->length_scales.size(), " and b ", b->length_scales.size(),
           " length-scale callbacks: more than ASM_MAX_LENGTH_SCALES = ", ASM_MAX_LENGTH_SCALES,
           " together");
    std::vector<asm_length_scale_entry> scales = a->length_scales;
    scales.insert(scales.end(), b->length_scales.begin(), b->length_scales.end());
    auto* m = new asm_mesh{asmesh::SurfaceMesh::from_data(std::move(da), cap)};
    m->length_scales = std::move(scales);
    m->time = a->time;
    *out = m;
  });
}

ASM_API asm_status asm_mesh_vertex_count(size_t* out, const asm_mesh* mesh) {
  return guarded("asm_mesh_vertex_count", [&] {
    require(out, "out");
    require(mesh, "mesh");
    *out = static_cast<size_t>(mesh->mesh.vertex_count());
  });
}

ASM_API asm_status asm_mesh_triangle_count(size_t* out, const asm_mesh* mesh) {
  return guarded("asm_mesh_triangle_count", [&] {
    require(out, "out");
    require(mesh, "mesh");
    *out = static_cast<size_t>(mesh->mesh.face_count());
  });
}

ASM_API asm_status asm_mesh_surface_count(size_t* out, const asm_mesh* mesh) {
  return guarded("asm_mesh_surface_count", [&] {
    require(out, "out");
    require(mesh, "mesh");
    *out = static_cast<size_t>(mesh->mesh.surface_count());
  });
}

ASM_API asm_status asm_mesh_get_vertices(double* out, size_t capacity, const asm_mesh* mesh) {
  return guarded("asm_mesh_get_vertices", [&] {
    require(out, "out");
    require(mesh, "mesh");
    const auto& m = mesh->mesh;
    check_capacity(capacity, static_cast<size_t>(m.vertex_count()), "vertices");
    for (asmesh::index_t v = 0; v < m.vertex_slots(); ++v)
      std::memcpy(out + 3 * static_cast<size_t>(v), m.position(v).data(), 3 * sizeof(double));
  });
}

ASM_API asm_status asm_mesh_get_triangles(int32_t* out, size_t capacity, const asm_mesh* mesh) {
  return guarded("asm_mesh_get_triangles", [&] {
    require(out, "out");
    require(mesh, "mesh");
    const auto& m = mesh->mesh;
    check_capacity(capacity, static_cast<size_t>(m.face_count()), "triangles");
    for (asmesh::index_t f = 0; f < m.face_slots(); ++f)
      for (int k = 0; k < 3; ++k) out[3 * static_cast<size_t>(f) + k] = m.corner(f, k);
  });
}

ASM_API asm_status asm_mesh_get_surface_ids(int32_t* out, size_t capacity, const asm_mesh* mesh) {
  return guarded("asm_mesh_get_surface_ids", [&] {
    require(out, "out");
    require(mesh, "mesh");
    const auto& m = mesh->mesh;
    check_capacity(capacity, static_cast<size_t>(m.vertex_count()), "vertices");
    std::copy(m.surface_ids().begin(), m.surface_ids().end(), out);
  });
}

ASM_API asm_status asm_mesh_set_vertices(asm_mesh* mesh, const double* xyz, size_t n_vertices) {
  return guarded("asm_mesh_set_vertices", [&] {
    require(mesh, "mesh");
    require(xyz, "xyz");
    if (n_vertices != static_cast<size_t>(mesh->mesh.vertex_count()))
      fail(ASM_E_INVALID_ARGUMENT, "n_vertices = ", n_vertices, " but the mesh has ",
           mesh->mesh.vertex_count(), " vertices");
    mesh->mesh.set_positions_checked(xyz);
  });
}

ASM_API asm_status asm_mesh_area(double* out, const asm_mesh* mesh, int32_t surface) {
  return guarded("asm_mesh_area", [&] {
    require(out, "out");
    require(mesh, "mesh");
    check_surface(mesh, surface);
    *out = mesh->mesh.area(surface);
  });
}

ASM_API asm_status asm_mesh_volume(double* out, const asm_mesh* mesh, int32_t surface) {
  return guarded("asm_mesh_volume", [&] {
    require(out, "out");
    require(mesh, "mesh");
    check_surface(mesh, surface);
    *out = mesh->mesh.volume(surface);
  });
}

ASM_API asm_status asm_mesh_centroid(double* out, const asm_mesh* mesh, int32_t surface) {
  return guarded("asm_mesh_centroid", [&] {
    require(out, "out");
    require(mesh, "mesh");
    check_surface(mesh, surface);
    const asmesh::Vec3 c = mesh->mesh.centroid(surface);
    out[0] = c.x();
    out[1] = c.y();
    out[2] = c.z();
  });
}

}  // extern "C"
