#include "core/field_rules.hpp"

#include <cmath>

#include "core/error.hpp"

namespace asmesh {

std::string name_problem(const std::string& name, bool allow_reserved) {
  if (name.empty()) return "the name is empty";
  if (name.size() > kMaxNameLength)
    return "the name is " + std::to_string(name.size()) + " characters long (at most 63)";
  for (std::size_t i = 0; i < name.size(); ++i) {
    const char c = name[i];
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '.' || c == '-';
    if (!ok)
      return "character " + std::to_string(i) + " (code " +
             std::to_string(static_cast<unsigned char>(c)) + ") is not one of [A-Za-z0-9_.-]";
  }
  if (!allow_reserved && name.compare(0, 4, "asm_") == 0)
    return "names starting with 'asm_' are reserved";
  return "";
}

namespace {

// An invalid name as it may appear in a message: non-printable bytes as
// \xNN, at most 64 characters (names come from files too).
std::string shown(const std::string& name) {
  static const char hex[] = "0123456789abcdef";
  std::string out;
  for (std::size_t i = 0; i < name.size() && i < 64; ++i) {
    const unsigned char c = static_cast<unsigned char>(name[i]);
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    }
  }
  if (name.size() > 64) out += "...";
  return out;
}

}  // namespace

void check_field(const FieldData& f, std::size_t n_vertices) {
  const std::string why = name_problem(f.name, true);
  if (!why.empty()) fail(ASM_E_INVALID_MESH, "field '", shown(f.name), "': ", why);
  if (f.components < 1 || f.components > kMaxFieldComponents)
    fail(ASM_E_INVALID_MESH, "field '", f.name, "' has ", f.components,
         " components (allowed 1..16)");
  if (f.values.size() != n_vertices * static_cast<std::size_t>(f.components))
    fail(ASM_E_INVALID_MESH, "field '", f.name, "' has ", f.values.size(), " values, expected ",
         n_vertices, " vertices x ", f.components, " components");
  for (std::size_t i = 0; i < f.values.size(); ++i)
    if (!std::isfinite(f.values[i]))
      fail(ASM_E_INVALID_MESH, "field '", f.name, "': vertex ", i / f.components, " component ",
           i % f.components, " is not finite (", f.values[i], ")");
}

}  // namespace asmesh
