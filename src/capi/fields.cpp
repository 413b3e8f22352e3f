// asm_mesh_field_* and asm_mesh_*metadata*: named per-vertex fields and
// string metadata owned by the mesh.
#include <cmath>
#include <cstring>
#include <iterator>

#include "capi/guard.hpp"
#include "core/field_rules.hpp"

using asmesh::fail;
using asmesh::capi::guarded;
using asmesh::capi::require;
using asmesh::capi::require_name;

namespace {

const asmesh::FieldData& field_or_fail(const asm_mesh* mesh, const char* name) {
  require(name, "name");
  const asmesh::FieldData* f = mesh->mesh.find_field(name);
  if (!f) fail(ASM_E_NOT_FOUND, "the mesh has no field named '", name, "'");
  return *f;
}

}  // namespace

extern "C" {

ASM_API asm_status asm_mesh_field_add(asm_mesh* mesh, const char* name, int32_t components,
                                      int32_t flags) {
  return guarded("asm_mesh_field_add", [&] {
    require(mesh, "mesh");
    require_name(name, "field name", false);
    if (components < 1 || components > asmesh::kMaxFieldComponents)
      fail(ASM_E_INVALID_ARGUMENT, "components = ", components, " is outside 1..",
           asmesh::kMaxFieldComponents);
    if (flags & ~ASM_FIELD_CONSERVED)
      fail(ASM_E_INVALID_ARGUMENT, "flags = ", flags,
           " has unknown bits (known: ASM_FIELD_CONSERVED)");
    if (mesh->mesh.find_field(name))
      fail(ASM_E_INVALID_ARGUMENT, "a field named '", name, "' exists already");
    asmesh::FieldData f;
    f.name = name;
    f.components = components;
    f.flags = static_cast<uint32_t>(flags);
    f.values.assign(static_cast<size_t>(mesh->mesh.vertex_slots()) * components, 0.0);
    mesh->mesh.fields().push_back(std::move(f));
  });
}

ASM_API asm_status asm_mesh_field_remove(asm_mesh* mesh, const char* name) {
  return guarded("asm_mesh_field_remove", [&] {
    require(mesh, "mesh");
    field_or_fail(mesh, name);
    auto& fs = mesh->mesh.fields();
    for (auto it = fs.begin(); it != fs.end(); ++it)
      if (it->name == name) {
        fs.erase(it);
        break;
      }
  });
}

ASM_API asm_status asm_mesh_field_count(size_t* out, const asm_mesh* mesh) {
  return guarded("asm_mesh_field_count", [&] {
    require(out, "out");
    require(mesh, "mesh");
    *out = mesh->mesh.fields().size();
  });
}

ASM_API asm_status asm_mesh_field_name(const char** out, const asm_mesh* mesh, size_t index) {
  return guarded("asm_mesh_field_name", [&] {
    require(out, "out");
    *out = nullptr;
    require(mesh, "mesh");
    if (index >= mesh->mesh.fields().size())
      fail(ASM_E_INVALID_ARGUMENT, "field index ", index, " is out of range (the mesh has ",
           mesh->mesh.fields().size(), " fields)");
    *out = mesh->mesh.fields()[index].name.c_str();
  });
}

ASM_API asm_status asm_mesh_field_components(int32_t* out, const asm_mesh* mesh, const char* name) {
  return guarded("asm_mesh_field_components", [&] {
    require(out, "out");
    require(mesh, "mesh");
    *out = field_or_fail(mesh, name).components;
  });
}

ASM_API asm_status asm_mesh_field_flags(int32_t* out, const asm_mesh* mesh, const char* name) {
  return guarded("asm_mesh_field_flags", [&] {
    require(out, "out");
    require(mesh, "mesh");
    *out = static_cast<int32_t>(field_or_fail(mesh, name).flags);
  });
}

ASM_API asm_status asm_mesh_field_get(double* out, size_t capacity, const asm_mesh* mesh,
                                      const char* name) {
  return guarded("asm_mesh_field_get", [&] {
    require(out, "out");
    require(mesh, "mesh");
    const asmesh::FieldData& f = field_or_fail(mesh, name);
    if (capacity < f.values.size())
      fail(ASM_E_INVALID_ARGUMENT, "capacity ", capacity, " is too small: field '", name, "' has ",
           f.values.size(), " values");
    std::copy(f.values.begin(), f.values.end(), out);
  });
}

ASM_API asm_status asm_mesh_field_set(asm_mesh* mesh, const char* name, const double* values,
                                      size_t n_values) {
  return guarded("asm_mesh_field_set", [&] {
    require(mesh, "mesh");
    require(values, "values");
    field_or_fail(mesh, name);
    asmesh::FieldData* f = mesh->mesh.find_field(name);
    if (n_values != f->values.size())
      fail(ASM_E_INVALID_ARGUMENT, "n_values = ", n_values, " but field '", name, "' needs ",
           f->values.size(), " (", mesh->mesh.vertex_count(), " vertices x ", f->components,
           " components)");
    for (size_t i = 0; i < n_values; ++i)
      if (!std::isfinite(values[i]))
        fail(ASM_E_INVALID_ARGUMENT, "value ", i, " (vertex ", i / f->components, ", component ",
             i % f->components, ") is not finite: ", values[i]);
    std::copy(values, values + n_values, f->values.begin());
  });
}

ASM_API asm_status asm_mesh_set_metadata(asm_mesh* mesh, const char* key, const char* value) {
  return guarded("asm_mesh_set_metadata", [&] {
    require(mesh, "mesh");
    require_name(key, "metadata key", true);
    if (!value) {
      mesh->mesh.metadata().erase(key);
      return;
    }
    const size_t n = std::strlen(value);
    if (n > asmesh::kMaxMetadataValue)
      fail(ASM_E_INVALID_ARGUMENT, "metadata value for '", key, "' is ", n, " bytes long (at most ",
           asmesh::kMaxMetadataValue, ")");
    mesh->mesh.metadata()[key] = value;
  });
}

ASM_API asm_status asm_mesh_get_metadata(const char** out, const asm_mesh* mesh, const char* key) {
  return guarded("asm_mesh_get_metadata", [&] {
    require(out, "out");
    *out = nullptr;
    require(mesh, "mesh");
    require(key, "key");
    auto it = mesh->mesh.metadata().find(key);
    if (it == mesh->mesh.metadata().end())
      fail(ASM_E_NOT_FOUND, "the mesh has no metadata entry '", key, "'");
    *out = it->second.c_str();
  });
}

ASM_API asm_status asm_mesh_metadata_count(size_t* out, const asm_mesh* mesh) {
  return guarded("asm_mesh_metadata_count", [&] {
    require(out, "out");
    require(mesh, "mesh");
    *out = mesh->mesh.metadata().size();
  });
}

ASM_API asm_status asm_mesh_metadata_key(const char** out, const asm_mesh* mesh, size_t index) {
  return guarded("asm_mesh_metadata_key", [&] {
    require(out, "out");
    *out = nullptr;
    require(mesh, "mesh");
    if (index >= mesh->mesh.metadata().size())
      fail(ASM_E_INVALID_ARGUMENT, "metadata index ", index, " is out of range (the mesh has ",
           mesh->mesh.metadata().size(), " entries)");
    auto it = mesh->mesh.metadata().begin();
    std::advance(it, static_cast<std::ptrdiff_t>(index));
    *out = it->first.c_str();
  });
}

}  // extern "C"
