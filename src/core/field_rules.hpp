// Rules for field and metadata names and values, shared by the mesh builder,
// the readers and the C API.
#pragma once

#include <cstddef>
#include <string>

#include "core/mesh_data.hpp"

namespace asmesh {

constexpr int kMaxFieldComponents = 16;
constexpr std::size_t kMaxNameLength = 63;
constexpr std::size_t kMaxMetadataValue = 65535;

/// "" if `name` is a valid field or metadata key (1..63 of [A-Za-z0-9_.-]),
/// else the reason. Reserved "asm_" names are allowed only if allow_reserved.
std::string name_problem(const std::string& name, bool allow_reserved);

/// Throws Error(ASM_E_INVALID_MESH) naming the field and the problem:
/// bad name, components outside 1..16, wrong value count, non-finite value.
void check_field(const FieldData& f, std::size_t n_vertices);

}  // namespace asmesh
