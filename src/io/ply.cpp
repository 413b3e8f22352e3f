// PLY (Stanford polygon files): ascii, binary_little_endian and
// binary_big_endian reading; ascii and binary little-endian writing.
//
// Vertex x, y, z may have any scalar type; every other scalar vertex property
// becomes a field, NAME_0..NAME_{k-1} (adjacent) grouped into a k-component
// field NAME. Faces come from the vertex_indices (or vertex_index) list and
// are fan-triangulated; every other element and property is skipped. The
// writer records each field's name, components and flags and every metadata
// entry in "comment asmesh ..." header lines, which the reader honours.
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <map>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "io/io.hpp"
#include "io/util.hpp"

namespace asmesh::io {
namespace {

using namespace detail;

// ------------------------------------------------------------------ types ---

enum class PlyType : std::uint8_t { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

bool parse_type(std::string_view name, PlyType& type) {
  static const struct {
    const char* name;
    PlyType type;
  } kTypes[] = {
      {"char", PlyType::Int8},       {"int8", PlyType::Int8},       {"uchar", PlyType::UInt8},
      {"uint8", PlyType::UInt8},     {"short", PlyType::Int16},     {"int16", PlyType::Int16},
      {"ushort", PlyType::UInt16},   {"uint16", PlyType::UInt16},   {"int", PlyType::Int32},
      {"int32", PlyType::Int32},     {"uint", PlyType::UInt32},     {"uint32", PlyType::UInt32},
      {"float", PlyType::Float32},   {"float32", PlyType::Float32}, {"double", PlyType::Float64},
      {"float64", PlyType::Float64},
  };
  for (const auto& t : kTypes) {
    if (name == t.name) {
      type = t.type;
      return true;
    }
  }
  return false;
}

std::size_t type_size(PlyType t) {
  switch (t) {
    case PlyType::Int8:
    case PlyType::UInt8:
      return 1;
    case PlyType::Int16:
    case PlyType::UInt16:
      return 2;
    case PlyType::Int32:
    case PlyType::UInt32:
    case PlyType::Float32:
      return 4;
    case PlyType::Float64:
      return 8;
  }
  return 8;
}

bool is_integer(PlyType t) { return t != PlyType::Float32 && t != PlyType::Float64; }

// ----------------------------------------------------------------- header ---

struct Property {
  std::string name;
  PlyType type = PlyType::Float64;  // item type for a list
  bool list = false;
  PlyType count_type = PlyType::UInt8;
  std::size_t line = 0;
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> props;
  std::size_t line = 0;
};

struct FieldComment {
  std::string name;
  int components = 1;
  std::uint32_t flags = 0;
  std::size_t line = 0;
};

enum class Encoding { Ascii, BinaryLE, BinaryBE };

struct Header {
  Encoding encoding = Encoding::Ascii;
  std::vector<Element> elements;
  std::vector<FieldComment> fields;
  std::map<std::string, std::string> metadata;
  std::size_t body_offset = 0;  // byte offset of the data after end_header
  std::size_t body_line = 0;    // line number of the first data line
};

std::string decode_or_fail(std::string_view token, const std::string& path, std::size_t line) {
  std::string out;
  if (!percent_decode(token, out))
    fail_at_line(path, line, "malformed %-escape in ", quoted(token));
  return out;
}

// "comment asmesh field NAME COMPONENTS FLAGS" / "comment asmesh meta KEY [VALUE]".
void parse_asmesh_comment(std::string_view rest, Header& h, const std::string& path,
                          std::size_t line) {
  std::string_view kind;
  std::string_view token;
  if (!next_token(rest, kind)) return;
  if (kind == "field") {
    FieldComment fc;
    fc.line = line;
    if (!next_token(rest, token))
      fail_at_line(path, line, "asmesh field comment has no field name");
    fc.name = decode_or_fail(token, path, line);
    if (!next_token(rest, token) || !parse_int(token, fc.components) || fc.components < 1 ||
        fc.components > 16)
      fail_at_line(path, line, "asmesh field comment for ", quoted(fc.name),
                   ": components must be an integer 1..16");
    if (!next_token(rest, token) || !parse_int(token, fc.flags))
      fail_at_line(path, line, "asmesh field comment for ", quoted(fc.name),
                   ": flags must be a non-negative integer");
    h.fields.push_back(std::move(fc));
  } else if (kind == "meta") {
    if (!next_token(rest, token)) fail_at_line(path, line, "asmesh meta comment has no key");
    std::string key = decode_or_fail(token, path, line);
    // The C API hands keys and values out as C strings: a zero byte (raw
    // or %00) would cut them short.
    if (key.find('\0') != std::string::npos)
      fail_at_line(path, line, "asmesh meta comment: key ", quoted(key), " contains a zero byte");
    std::string value;
    if (next_token(rest, token)) value = decode_or_fail(token, path, line);
    if (value.find('\0') != std::string::npos)
      fail_at_line(path, line, "asmesh meta comment: the value of ", quoted(key),
                   " contains a zero byte");
    h.metadata[std::move(key)] = std::move(value);
  }
  // Other asmesh comments (from later versions) are ignored.
}

Header parse_header(const std::string& data, const std::string& path) {
  Header h;
  LineReader lines(data.data(), data.data() + data.size());
  std::string_view line;
  std::string_view token;
  if (data.empty()) fail(ASM_E_FORMAT, path, ": empty file, expected 'ply'");
  lines.next(line);
  {
    std::string_view rest = line;
    if (!next_token(rest, token) || token != "ply" || next_token(rest, token))
      fail_at_line(path, 1, "expected 'ply', found ", quoted(line));
  }
  bool have_format = false;
  bool ended = false;
  while (lines.next(line)) {
    const std::size_t ln = lines.line_no();
    std::string_view keyword;
    if (!next_token(line, keyword)) continue;  // blank line
    if (keyword == "format") {
      if (!next_token(line, token)) fail_at_line(path, ln, "format line names no format");
      if (token == "ascii") {
        h.encoding = Encoding::Ascii;
      } else if (token == "binary_little_endian") {
        h.encoding = Encoding::BinaryLE;
      } else if (token == "binary_big_endian") {
        h.encoding = Encoding::BinaryBE;
      } else {
        fail_at_line(path, ln, "unknown format ", quoted(token),
                     " (ascii, binary_little_endian or binary_big_endian)");
      }
      have_format = true;
    } else if (keyword == "comment") {
      std::string_view rest = line;
      if (next_token(rest, token) && token == "asmesh") parse_asmesh_comment(rest, h, path, ln);
    } else if (keyword == "obj_info") {
      // ignored
    } else if (keyword == "element") {
      Element e;
      e.line = ln;
      if (!next_token(line, token)) fail_at_line(path, ln, "element line has no name");
      e.name = std::string(token);
      if (!next_token(line, token) || !parse_int(token, e.count))
        fail_at_line(path, ln, "element ", quoted(e.name), ": count ", quoted(token),
                     " is not a non-negative integer");
      h.elements.push_back(std::move(e));
    } else if (keyword == "property") {
      if (h.elements.empty()) fail_at_line(path, ln, "property before any element");
      Property p;
      p.line = ln;
      if (!next_token(line, token)) fail_at_line(path, ln, "property line has no type");
      if (token == "list") {
        p.list = true;
        if (!next_token(line, token) || !parse_type(token, p.count_type))
          fail_at_line(path, ln, "unknown list count type ", quoted(token));
        if (!is_integer(p.count_type))
          fail_at_line(path, ln, "list count type ", quoted(token), " is not an integer type");
        if (!next_token(line, token) || !parse_type(token, p.type))
          fail_at_line(path, ln, "unknown list item type ", quoted(token));
      } else if (!parse_type(token, p.type)) {
        fail_at_line(path, ln, "unknown property type ", quoted(token));
      }
      if (!next_token(line, token)) fail_at_line(path, ln, "property line has no name");
      p.name = std::string(token);
      h.elements.back().props.push_back(std::move(p));
    } else if (keyword == "end_header") {
      ended = true;
      break;
    } else {
      fail_at_line(path, ln, "unknown header keyword ", quoted(keyword));
    }
  }
  if (!ended) fail(ASM_E_FORMAT, path, ": header has no 'end_header' line");
  if (!have_format) fail_at_line(path, lines.line_no(), "header has no 'format' line");
  h.body_offset = static_cast<std::size_t>(lines.position() - data.data());
  h.body_line = lines.line_no() + 1;
  return h;
}

std::string element_noun(const Element& e) {
  if (e.name == "vertex") return "vertices";
  if (e.name == "face") return "faces";
  return quoted(e.name) + " elements";
}

// Before anything is allocated: every element's records must fit in what
// follows the header (binary: the exact minimum record size, lists empty;
// ascii: at least 2 bytes per value).
void check_sizes(const Header& h, std::size_t remaining, const std::string& path) {
  std::uint64_t left = remaining;
  if (h.encoding == Encoding::Ascii) ++left;  // the last value needs no separator
  for (const Element& e : h.elements) {
    std::uint64_t min_bytes = 0;
    for (const Property& p : e.props) {
      if (h.encoding == Encoding::Ascii)
        min_bytes += 2;
      else
        min_bytes += type_size(p.list ? p.count_type : p.type);
    }
    if (min_bytes == 0 || e.count == 0) continue;
    if (e.count > left / min_bytes)
      fail_at_line(path, e.line, "header claims ", e.count, " ", element_noun(e), " (at least ",
                   min_bytes, " bytes each), but the file holds only ", remaining,
                   " bytes after the header");
    left -= e.count * min_bytes;
  }
}

// ------------------------------------------------------------ data bodies ---

// Where a value goes: skipped, a coordinate, or a field component.
struct Dest {
  enum Kind : std::uint8_t { Skip, Coord, Field } kind = Skip;
  int field = 0;
  int comp = 0;
};

template <class U>
U byteswap(U u) {
  if constexpr (sizeof(U) == 1) return u;
  if constexpr (sizeof(U) == 2) return static_cast<U>(__builtin_bswap16(u));
  if constexpr (sizeof(U) == 4) return __builtin_bswap32(u);
  if constexpr (sizeof(U) == 8) return __builtin_bswap64(u);
}

template <class T>
T load(const unsigned char* p, bool swap) {
  using U = std::conditional_t<
      sizeof(T) == 1, std::uint8_t,
      std::conditional_t<sizeof(T) == 2, std::uint16_t,
                         std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>>>;
  U u;
  std::memcpy(&u, p, sizeof u);
  if (swap) u = byteswap(u);
  T v;
  std::memcpy(&v, &u, sizeof v);
  return v;
}

constexpr bool kHostBigEndian = __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__;

class BinaryBody {
 public:
  BinaryBody(const std::string& data, std::size_t offset, bool big_endian, const std::string& path)
      : data_(reinterpret_cast<const unsigned char*>(data.data())),
        size_(data.size()),
        pos_(offset),
        swap_(big_endian != kHostBigEndian),
        path_(path) {}

  static constexpr bool kBinary = true;

  std::string where() const { return path_ + ": byte offset " + std::to_string(value_pos_); }
  std::size_t remaining() const { return size_ - pos_; }

  // Ensures n more bytes, else a truncation error naming the offset.
  void need(std::uint64_t n, const Element& e, std::uint64_t record, const Property& p) {
    value_pos_ = pos_;
    if (n > size_ - pos_)
      fail(ASM_E_FORMAT, path_, ": truncated binary data at byte offset ", pos_, ": ",
           printable(e.name), " ", record, " property ", quoted(p.name), " needs ", n,
           " bytes, but the file ends after ", size_ - pos_);
  }
  // A whole element of fixed-size records at once.
  void need_records(std::uint64_t count, std::uint64_t record_size, const Element& e) {
    value_pos_ = pos_;
    const std::uint64_t have = size_ - pos_;
    if (count > have / record_size) {
      const std::uint64_t whole = have / record_size;
      fail(ASM_E_FORMAT, path_, ": truncated binary data at byte offset ",
           pos_ + whole * record_size, ": ", printable(e.name), " ", whole, " of ", count,
           " is incomplete (", record_size, " bytes each)");
    }
  }

  void skip(std::uint64_t n) { pos_ += static_cast<std::size_t>(n); }

  double read_double(PlyType t) {
    value_pos_ = pos_;
    const unsigned char* p = data_ + pos_;
    pos_ += type_size(t);
    switch (t) {
      case PlyType::Int8:
        return static_cast<std::int8_t>(*p);
      case PlyType::UInt8:
        return *p;
      case PlyType::Int16:
        return load<std::int16_t>(p, swap_);
      case PlyType::UInt16:
        return load<std::uint16_t>(p, swap_);
      case PlyType::Int32:
        return load<std::int32_t>(p, swap_);
      case PlyType::UInt32:
        return load<std::uint32_t>(p, swap_);
      case PlyType::Float32:
        return load<float>(p, swap_);
      case PlyType::Float64:
        return load<double>(p, swap_);
    }
    return 0;
  }

  // Integer types only (the header parser made sure of it).
  std::int64_t read_int(PlyType t) {
    value_pos_ = pos_;
    const unsigned char* p = data_ + pos_;
    pos_ += type_size(t);
    switch (t) {
      case PlyType::Int8:
        return static_cast<std::int8_t>(*p);
      case PlyType::UInt8:
        return *p;
      case PlyType::Int16:
        return load<std::int16_t>(p, swap_);
      case PlyType::UInt16:
        return load<std::uint16_t>(p, swap_);
      case PlyType::Int32:
        return load<std::int32_t>(p, swap_);
      case PlyType::UInt32:
        return load<std::uint32_t>(p, swap_);
      default:
        return 0;
    }
  }

 private:
  const unsigned char* data_;
  std::size_t size_;
  std::size_t pos_;
  bool swap_;
  const std::string& path_;
  std::size_t value_pos_ = 0;
};

class AsciiBody {
 public:
  AsciiBody(const std::string& data, std::size_t offset, std::size_t line, const std::string& path)
      : p_(data.data() + offset), end_(data.data() + data.size()), line_(line), path_(path) {}

  static constexpr bool kBinary = false;

  std::string where() const { return path_ + ":" + std::to_string(token_line_); }
  std::size_t remaining() const { return static_cast<std::size_t>(end_ - p_); }

  void need(std::uint64_t, const Element&, std::uint64_t, const Property&) {}
  void need_records(std::uint64_t, std::uint64_t, const Element&) {}

  double read_double(PlyType t, const Element& e, std::uint64_t record, const Property& p) {
    const std::string_view tok = token(e, record, p);
    if (is_integer(t)) {
      std::int64_t v = 0;
      if (!parse_int(tok, v))
        fail(ASM_E_FORMAT, where(), ": ", printable(e.name), " ", record, " property ",
             quoted(p.name), ": ", quoted(tok), " is not an integer");
      return static_cast<double>(v);
    }
    double v = 0;
    if (!parse_double(tok, v))
      fail(ASM_E_FORMAT, where(), ": ", printable(e.name), " ", record, " property ",
           quoted(p.name), ": ", quoted(tok), " is not a number");
    return v;
  }

  std::int64_t read_int(PlyType, const Element& e, std::uint64_t record, const Property& p) {
    const std::string_view tok = token(e, record, p);
    std::int64_t v = 0;
    if (!parse_int(tok, v))
      fail(ASM_E_FORMAT, where(), ": ", printable(e.name), " ", record, " property ",
           quoted(p.name), ": ", quoted(tok), " is not an integer");
    return v;
  }

  void skip_value(const Element& e, std::uint64_t record, const Property& p) {
    token(e, record, p);
  }

 private:
  std::string_view token(const Element& e, std::uint64_t record, const Property& p) {
    while (p_ < end_) {
      const char c = *p_;
      if (c == '\n') {
        ++line_;
        ++p_;
      } else if (is_space(c)) {
        ++p_;
      } else {
        break;
      }
    }
    token_line_ = line_;
    if (p_ == end_)
      fail(ASM_E_FORMAT, path_, ":", line_, ": file ends in ", printable(e.name), " ", record,
           " (property ", quoted(p.name), ")");
    const char* start = p_;
    while (p_ < end_ && *p_ != '\n' && !is_space(*p_)) ++p_;
    return std::string_view(start, static_cast<std::size_t>(p_ - start));
  }

  const char* p_;
  const char* end_;
  std::size_t line_;
  std::size_t token_line_ = 0;
  const std::string& path_;
};

// Reads one scalar as a double / an integer / skips it, for either body.
template <class Body>
double scalar_double(Body& body, const Property& p, const Element& e, std::uint64_t r) {
  if constexpr (Body::kBinary) {
    return body.read_double(p.type);
  } else {
    return body.read_double(p.type, e, r, p);
  }
}
template <class Body>
std::int64_t scalar_int(Body& body, PlyType t, const Property& p, const Element& e,
                        std::uint64_t r) {
  if constexpr (Body::kBinary) {
    return body.read_int(t);
  } else {
    return body.read_int(t, e, r, p);
  }
}
template <class Body>
void skip_scalar(Body& body, PlyType t, const Property& p, const Element& e, std::uint64_t r) {
  if constexpr (Body::kBinary) {
    body.skip(type_size(t));
  } else {
    body.skip_value(e, r, p);
  }
}

struct Plan {
  const Element* vertex = nullptr;
  const Element* face = nullptr;
  std::vector<Dest> vertex_dest;  // per vertex property
  std::size_t face_list = 0;      // index of the vertex_indices property
};

template <class Body>
void read_body(Body& body, const Header& h, const Plan& plan, MeshData& mesh,
               const ReadLimits& limits, const std::string& path) {
  const std::uint64_t nv = plan.vertex->count;
  std::vector<std::int32_t> poly;
  for (const Element& e : h.elements) {
    const bool is_vertex = &e == plan.vertex;
    const bool is_face = &e == plan.face;
    if (e.props.empty()) continue;
    bool fixed = true;
    std::uint64_t record_size = 0;
    for (const Property& p : e.props) {
      fixed = fixed && !p.list;
      record_size += type_size(p.type);
    }
    if (fixed) body.need_records(e.count, record_size, e);
    if constexpr (Body::kBinary) {
      if (fixed && !is_vertex && !is_face) {  // skipped whole
        body.skip(e.count * record_size);
        continue;
      }
    }
    for (std::uint64_t r = 0; r < e.count; ++r) {
      for (std::size_t i = 0; i < e.props.size(); ++i) {
        const Property& p = e.props[i];
        if (!p.list) {
          if (!fixed) body.need(type_size(p.type), e, r, p);
          const Dest d = is_vertex ? plan.vertex_dest[i] : Dest{};
          if (d.kind == Dest::Skip) {
            skip_scalar(body, p.type, p, e, r);
          } else {
            const double v = scalar_double(body, p, e, r);
            if (d.kind == Dest::Coord)
              mesh.xyz[3 * r + static_cast<std::size_t>(d.comp)] = v;
            else
              mesh.fields[static_cast<std::size_t>(d.field)]
                  .values[r * static_cast<std::size_t>(mesh.fields[d.field].components) +
                          static_cast<std::size_t>(d.comp)] = v;
          }
          continue;
        }
        body.need(type_size(p.count_type), e, r, p);
        const std::int64_t n = scalar_int(body, p.count_type, p, e, r);
        if (n < 0)
          fail(ASM_E_FORMAT, body.where(), ": ", printable(e.name), " ", r, " property ",
               quoted(p.name), ": negative list count ", n);
        if (static_cast<std::uint64_t>(n) > body.remaining())
          fail(ASM_E_FORMAT, body.where(), ": ", printable(e.name), " ", r, " property ",
               quoted(p.name), ": list count ", n, " exceeds the data left in the file");
        body.need(static_cast<std::uint64_t>(n) * type_size(p.type), e, r, p);
        if (!(is_face && i == plan.face_list)) {
          if constexpr (Body::kBinary) {
            body.skip(static_cast<std::uint64_t>(n) * type_size(p.type));
          } else {
            for (std::int64_t k = 0; k < n; ++k) body.skip_value(e, r, p);
          }
          continue;
        }
        if (n < 3)
          fail(ASM_E_FORMAT, body.where(), ": face ", r, " has ", n,
               " vertices, expected at least 3");
        poly.clear();
        for (std::int64_t k = 0; k < n; ++k) {
          const std::int64_t index = scalar_int(body, p.type, p, e, r);
          if (index < 0 || static_cast<std::uint64_t>(index) >= nv)
            fail(ASM_E_FORMAT, body.where(), ": face ", r, ": vertex index ", index,
                 " is out of range (", nv, " vertices)");
          poly.push_back(static_cast<std::int32_t>(index));
        }
        if (mesh.triangle_count() + poly.size() - 2 > limits.max_triangles)
          fail(ASM_E_LIMIT, body.where(), ": face ", r, ": more than ", limits.max_triangles,
               " triangles (the triangle limit)");
        append_fan(mesh.tri, poly.data(), poly.size());
      }
    }
  }
  (void)path;
}

// Fields of the vertex element: first those the asmesh comments declare,
// then NAME_0..NAME_{k-1} runs (k >= 2), then single properties; ordered by
// their first property in the file.
// Values are allocated later, once the counts are checked.
void plan_fields(const Header& h, Plan& plan, MeshData& mesh, const std::string& path) {
  const Element& ve = *plan.vertex;
  const std::size_t np = ve.props.size();
  plan.vertex_dest.assign(np, Dest{});
  std::map<std::string, std::size_t> by_name;
  for (std::size_t i = 0; i < np; ++i) {
    if (!ve.props[i].list) by_name.emplace(ve.props[i].name, i);
  }
  const char* const coords[3] = {"x", "y", "z"};
  for (int c = 0; c < 3; ++c) {
    const auto it = by_name.find(coords[c]);
    if (it == by_name.end())
      fail_at_line(path, ve.line, "element 'vertex' has no scalar property '", coords[c], "'");
    plan.vertex_dest[it->second] = Dest{Dest::Coord, 0, c};
  }

  struct Pending {
    std::size_t first;  // property index, for the order
    FieldData field;
    std::vector<std::size_t> props;
  };
  std::vector<Pending> pending;
  std::set<std::string> names;
  auto taken = [&](std::size_t i) { return plan.vertex_dest[i].kind != Dest::Skip; };
  auto claim = [&](Pending&& p) {
    for (std::size_t c = 0; c < p.props.size(); ++c)
      plan.vertex_dest[p.props[c]] = Dest{Dest::Field, 0, static_cast<int>(c)};
    names.insert(p.field.name);
    pending.push_back(std::move(p));
  };

  for (const FieldComment& fc : h.fields) {
    Pending p;
    p.field.name = fc.name;
    p.field.components = fc.components;
    p.field.flags = fc.flags;
    for (int c = 0; c < fc.components; ++c) {
      const std::string pname = fc.components == 1 ? fc.name : fc.name + "_" + std::to_string(c);
      const auto it = by_name.find(pname);
      if (it == by_name.end() || taken(it->second))
        fail_at_line(path, fc.line, "field ", quoted(fc.name),
                     " is declared, but element 'vertex' has no free scalar "
                     "property ",
                     quoted(pname));
      p.props.push_back(it->second);
    }
    if (names.count(fc.name))
      fail_at_line(path, fc.line, "field ", quoted(fc.name), " is declared twice");
    p.first = *std::min_element(p.props.begin(), p.props.end());
    claim(std::move(p));
  }

  for (std::size_t i = 0; i < np; ++i) {
    const Property& pr = ve.props[i];
    if (pr.list || taken(i)) continue;
    Pending p;
    p.first = i;
    const std::string& n = pr.name;
    if (n.size() > 2 && n.compare(n.size() - 2, 2, "_0") == 0) {
      const std::string base = n.substr(0, n.size() - 2);
      std::size_t k = 1;
      while (i + k < np && k < 16 && !ve.props[i + k].list && !taken(i + k) &&
             ve.props[i + k].name == base + "_" + std::to_string(k))
        ++k;
      if (k >= 2 && !names.count(base) && !by_name.count(base)) {
        p.field.name = base;
        p.field.components = static_cast<int>(k);
        for (std::size_t c = 0; c < k; ++c) p.props.push_back(i + c);
        claim(std::move(p));
        continue;
      }
    }
    if (names.count(n)) continue;  // cannot be told apart: skipped
    p.field.name = n;
    p.field.components = 1;
    p.props.push_back(i);
    claim(std::move(p));
  }

  std::stable_sort(pending.begin(), pending.end(),
                   [](const Pending& a, const Pending& b) { return a.first < b.first; });
  for (std::size_t f = 0; f < pending.size(); ++f) {
    for (std::size_t c = 0; c < pending[f].props.size(); ++c)
      plan.vertex_dest[pending[f].props[c]].field = static_cast<int>(f);
    mesh.fields.push_back(std::move(pending[f].field));
  }
}

}  // namespace

MeshData read_ply(const std::string& path, const ReadLimits& limits) {
  const std::string data = read_file_bytes(path);
  const Header h = parse_header(data, path);
  Plan plan;
  for (const Element& e : h.elements) {
    if (!plan.vertex && e.name == "vertex") plan.vertex = &e;
    if (!plan.face && e.name == "face") plan.face = &e;
  }
  if (!plan.vertex) fail(ASM_E_FORMAT, path, ": no 'vertex' element");
  if (!plan.face) fail(ASM_E_FORMAT, path, ": no 'face' element");
  bool found = false;
  for (const char* name : {"vertex_indices", "vertex_index"}) {
    for (std::size_t i = 0; i < plan.face->props.size() && !found; ++i) {
      const Property& p = plan.face->props[i];
      if (p.name != name) continue;
      if (!p.list) fail_at_line(path, p.line, "face property ", quoted(p.name), " is not a list");
      if (!is_integer(p.type))
        fail_at_line(path, p.line, "face property ", quoted(p.name), " does not hold integers");
      plan.face_list = i;
      found = true;
    }
  }
  if (!found) fail_at_line(path, plan.face->line, "element 'face' has no 'vertex_indices' list");
  MeshData mesh;
  plan_fields(h, plan, mesh, path);  // checks x, y, z and the asmesh comments
  const std::uint64_t nv = plan.vertex->count;
  const std::uint64_t nf = plan.face->count;
  if (nv > limits.max_vertices)
    fail(ASM_E_LIMIT, path, ":", plan.vertex->line, ": header claims ", nv,
         " vertices, more than the vertex limit of ", limits.max_vertices);
  if (nf > limits.max_triangles)
    fail(ASM_E_LIMIT, path, ":", plan.face->line, ": header claims ", nf,
         " faces, more than the triangle limit of ", limits.max_triangles);
  check_sizes(h, data.size() - h.body_offset, path);
  if (nv == 0) fail_at_line(path, plan.vertex->line, "no vertices");
  if (nf == 0) fail_at_line(path, plan.face->line, "no faces");

  mesh.metadata = h.metadata;
  for (FieldData& f : mesh.fields)
    f.values.assign(static_cast<std::size_t>(nv) * static_cast<std::size_t>(f.components), 0.0);
  mesh.xyz.assign(static_cast<std::size_t>(nv) * 3, 0.0);
  mesh.tri.reserve(static_cast<std::size_t>(nf) * 3);
  if (h.encoding == Encoding::Ascii) {
    AsciiBody body(data, h.body_offset, h.body_line, path);
    read_body(body, h, plan, mesh, limits, path);
  } else {
    BinaryBody body(data, h.body_offset, h.encoding == Encoding::BinaryBE, path);
    read_body(body, h, plan, mesh, limits, path);
  }
  return mesh;
}

// ----------------------------------------------------------------- writer ---

namespace {

template <class T>
void put_le(std::string& out, T value) {
  using U = std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>;
  static_assert(sizeof(T) == sizeof(U));
  U u;
  std::memcpy(&u, &value, sizeof u);
  if (kHostBigEndian) u = byteswap(u);
  char bytes[sizeof u];
  std::memcpy(bytes, &u, sizeof u);
  out.append(bytes, sizeof u);
}

}  // namespace

void write_ply(const std::string& path, const MeshData& mesh, bool ascii) {
  check_mesh_data(mesh, cannot_write(path));
  std::vector<std::string> prop_names = {"x", "y", "z"};
  std::set<std::string> used(prop_names.begin(), prop_names.end());
  for (const FieldData& f : mesh.fields) {
    for (int c = 0; c < f.components; ++c) {
      std::string n = f.components == 1 ? f.name : f.name + "_" + std::to_string(c);
      if (n.empty() || percent_encode(n) != n)
        fail(ASM_E_UNSUPPORTED, "cannot write '", path, "': field name ", quoted(f.name),
             " is not a valid PLY property name");
      if (!used.insert(n).second)
        fail(ASM_E_UNSUPPORTED, "cannot write '", path, "': field '", f.name,
             "' needs the PLY property name '", n, "', which is already used");
      prop_names.push_back(std::move(n));
    }
  }

  OutputFile out(path);
  std::string& b = out.buffer();
  b += "ply\nformat ";
  b += ascii ? "ascii" : "binary_little_endian";
  b += " 1.0\ncomment written by asmesh\n";
  for (const FieldData& f : mesh.fields) {
    b += "comment asmesh field ";
    b += percent_encode(f.name);
    b += ' ';
    append_int(b, f.components);
    b += ' ';
    append_int(b, f.flags);
    b += '\n';
  }
  for (const auto& [key, value] : mesh.metadata) {
    b += "comment asmesh meta ";
    b += percent_encode(key);
    if (!value.empty()) {
      b += ' ';
      b += percent_encode(value);
    }
    b += '\n';
    out.maybe_flush();
  }
  b += "element vertex ";
  append_int(b, mesh.vertex_count());
  b += '\n';
  for (const std::string& n : prop_names) {
    b += "property double ";
    b += n;
    b += '\n';
  }
  b += "element face ";
  append_int(b, mesh.triangle_count());
  b += "\nproperty list uchar int vertex_indices\nend_header\n";

  const std::size_t nv = mesh.vertex_count();
  for (std::size_t v = 0; v < nv; ++v) {
    if (ascii) {
      for (int c = 0; c < 3; ++c) {
        if (c) b += ' ';
        append_double(b, mesh.xyz[3 * v + static_cast<std::size_t>(c)]);
      }
      for (const FieldData& f : mesh.fields) {
        const std::size_t k = static_cast<std::size_t>(f.components);
        for (std::size_t c = 0; c < k; ++c) {
          b += ' ';
          append_double(b, f.values[v * k + c]);
        }
      }
      b += '\n';
    } else {
      for (int c = 0; c < 3; ++c) put_le(b, mesh.xyz[3 * v + static_cast<std::size_t>(c)]);
      for (const FieldData& f : mesh.fields) {
        const std::size_t k = static_cast<std::size_t>(f.components);
        for (std::size_t c = 0; c < k; ++c) put_le(b, f.values[v * k + c]);
      }
    }
    out.maybe_flush();
  }
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    if (ascii) {
      b += '3';
      for (int c = 0; c < 3; ++c) {
        b += ' ';
        append_int(b, mesh.tri[3 * t + static_cast<std::size_t>(c)]);
      }
      b += '\n';
    } else {
      b += '\3';
      for (int c = 0; c < 3; ++c) put_le(b, mesh.tri[3 * t + static_cast<std::size_t>(c)]);
    }
    out.maybe_flush();
  }
  out.close();
}

}  // namespace asmesh::io
