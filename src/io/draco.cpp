// Google Draco (.drc) encoding and decoding.
//
// Exact mode (bits 0): float64 POSITION and float64 GENERIC attributes, the
// sequential mesh encoder. Draco stores float64 values raw and keeps the
// order of points and faces, so decoding gives back every double bit for
// bit, in the same order.
//
// Compressed mode (bits 8..30): edgebreaker, float32 POSITION and fields,
// each quantized by Draco to `bits` bits. Edgebreaker renumbers the points
// (and drops unreferenced ones), so the original vertex index travels as a
// UINT32 GENERIC attribute "asm_vertex_index"; decoding puts the vertices
// back in their original order and sorts the triangles canonically.
//
// Fields are GENERIC attributes whose attribute metadata holds "name",
// "asm_flags" and "asm_components"; mesh metadata are geometry metadata
// string entries. See docs/io.md.
#include <draco/attributes/attribute_quantization_transform.h>
#include <draco/attributes/point_attribute.h>
#include <draco/compression/decode.h>
#include <draco/compression/expert_encode.h>
#include <draco/core/decoder_buffer.h>
#include <draco/core/encoder_buffer.h>
#include <draco/mesh/mesh.h>
#include <draco/metadata/geometry_metadata.h>

#include <algorithm>
#include <array>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "io/io.hpp"
#include "io/util.hpp"

namespace asmesh::io {
namespace {

using namespace detail;

constexpr const char* kVertexIndex = "asm_vertex_index";
constexpr const char* kNameEntry = "name";
constexpr const char* kFlagsEntry = "asm_flags";
constexpr const char* kComponentsEntry = "asm_components";
// Above 24 bits float32 quantization gains no accuracy, and Draco 1.5's
// symbol encoder sizes a histogram by the largest residual (~2^(bits+1)
// ints: 8 GB at 30 bits).
constexpr int kMaxBits = 24;

std::string status_text(const draco::Status& s) {
  if (!s.error_msg_string().empty()) return s.error_msg_string();
  return "Draco status " + std::to_string(static_cast<int>(s.code()));
}

// A new attribute with one value per point (identity mapping).
std::unique_ptr<draco::PointAttribute> new_attribute(draco::GeometryAttribute::Type type,
                                                     int components, draco::DataType dt,
                                                     std::size_t n) {
  auto a = std::make_unique<draco::PointAttribute>();
  a->Init(type, static_cast<std::int8_t>(components), dt, false, n);
  a->SetIdentityMapping();
  return a;
}

// Fills a float64 (exact) or float32 (compressed) attribute from doubles.
void fill_values(draco::PointAttribute& a, const std::vector<double>& values, bool exact,
                 const std::string& context, const char* what, const std::string& name,
                 int components) {
  if (values.empty()) return;
  if (exact) {
    a.buffer()->Write(0, values.data(), values.size() * sizeof(double));
    return;
  }
  std::vector<float> f(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    const double v = values[i];
    if (!(std::fabs(v) <= static_cast<double>(FLT_MAX)))
      fail(ASM_E_INVALID_ARGUMENT, context, ": ", what, name, " of vertex ",
           i / static_cast<std::size_t>(components), " (", v,
           ") is not a finite float32 value; compressed Draco needs one "
           "(bits = 0 writes any double)");
    f[i] = static_cast<float>(v);
  }
  a.buffer()->Write(0, f.data(), f.size() * sizeof(float));
}

// Draco metadata cannot hold an empty value (the decoder refuses size 0),
// and no asmesh value contains a zero byte: "" is stored as "\0".
const std::string kEmptyValue(1, '\0');

std::vector<unsigned char> encode(const MeshData& mesh, const DracoOptions& options,
                                  const std::string& context) {
  check_mesh_data(mesh, context);
  const bool exact = options.bits == 0;
  if (!exact && (options.bits < 8 || options.bits > 30))
    fail(ASM_E_INVALID_ARGUMENT, context,
         ": Draco bits must be 0 (exact) or "
         "8..30, got ",
         options.bits);
  if (options.bits > kMaxBits)
    fail(ASM_E_UNSUPPORTED, context, ": Draco bits ", options.bits,
         " are not supported: Draco 1.5 quantizes in float32 (24 significant "
         "bits) and its entropy coder allocates tables of 2^bits entries; use "
         "8..",
         kMaxBits, ", or 0 for exact");
  if (options.speed < 0 || options.speed > 10)
    fail(ASM_E_INVALID_ARGUMENT, context, ": Draco speed must be 0..10, got ", options.speed);
  const std::size_t nv = mesh.vertex_count();
  const std::size_t nt = mesh.triangle_count();
  if (nt == 0) fail(ASM_E_INVALID_ARGUMENT, context, ": the mesh has no triangles");
  if (!exact) {
    // Edgebreaker keeps only vertices that a triangle uses.
    std::vector<char> used(nv, 0);
    for (const std::int32_t v : mesh.tri) used[static_cast<std::size_t>(v)] = 1;
    for (std::size_t v = 0; v < nv; ++v) {
      if (!used[v])
        fail(ASM_E_INVALID_MESH, context, ": vertex ", v,
             " is used by no triangle, and compressed Draco (bits > 0) would "
             "drop it; bits = 0 keeps it");
    }
  }
  for (const auto& [key, value] : mesh.metadata) {
    if (key.empty() || key.size() > 255)
      fail(ASM_E_INVALID_ARGUMENT, context, ": metadata key ", quoted(key),
           " must have 1..255 bytes for Draco");
    if (value.find('\0') != std::string::npos)
      fail(ASM_E_INVALID_ARGUMENT, context, ": metadata value of '", key, "' contains a zero byte");
  }

  draco::Mesh dm;
  dm.set_num_points(static_cast<draco::PointIndex::ValueType>(nv));
  dm.SetNumFaces(nt);
  for (std::size_t t = 0; t < nt; ++t) {
    draco::Mesh::Face face;
    for (int c = 0; c < 3; ++c)
      face[c] = draco::PointIndex(
          static_cast<std::uint32_t>(mesh.tri[3 * t + static_cast<std::size_t>(c)]));
    dm.SetFace(draco::FaceIndex(static_cast<std::uint32_t>(t)), face);
  }
  const draco::DataType real = exact ? draco::DT_FLOAT64 : draco::DT_FLOAT32;

  auto pos = new_attribute(draco::GeometryAttribute::POSITION, 3, real, nv);
  fill_values(*pos, mesh.xyz, exact, context, "a coordinate", "", 3);
  const int pos_id = dm.AddAttribute(std::move(pos));

  std::vector<int> field_ids;
  for (const FieldData& f : mesh.fields) {
    if (f.name.size() > 255)
      fail(ASM_E_INVALID_ARGUMENT, context, ": field name ", quoted(f.name),
           " is longer than 255 bytes");
    // The decoder takes an attribute of this name for the vertex order: a
    // field so named would come back as a permutation, or not at all.
    if (f.name == kVertexIndex)
      fail(ASM_E_UNSUPPORTED, context, ": field '", kVertexIndex,
           "' has the name asmesh's Draco files reserve for the vertex order");
    auto a = new_attribute(draco::GeometryAttribute::GENERIC, f.components, real, nv);
    fill_values(*a, f.values, exact, context, "field ", "'" + f.name + "'", f.components);
    const int id = dm.AddAttribute(std::move(a));
    auto md = std::make_unique<draco::AttributeMetadata>();
    md->AddEntryString(kNameEntry, f.name);
    md->AddEntryInt(kFlagsEntry, static_cast<std::int32_t>(f.flags));
    md->AddEntryInt(kComponentsEntry, f.components);
    dm.AddAttributeMetadata(id, std::move(md));
    field_ids.push_back(id);
  }
  if (!exact) {
    auto a = new_attribute(draco::GeometryAttribute::GENERIC, 1, draco::DT_UINT32, nv);
    std::vector<std::uint32_t> index(nv);
    for (std::size_t v = 0; v < nv; ++v) index[v] = static_cast<std::uint32_t>(v);
    if (nv) a->buffer()->Write(0, index.data(), nv * sizeof(std::uint32_t));
    const int id = dm.AddAttribute(std::move(a));
    auto md = std::make_unique<draco::AttributeMetadata>();
    md->AddEntryString(kNameEntry, kVertexIndex);
    dm.AddAttributeMetadata(id, std::move(md));
  }
  if (!mesh.metadata.empty()) {
    // The geometry metadata exists already when fields added attribute
    // metadata.
    if (!dm.metadata()) dm.AddMetadata(std::make_unique<draco::GeometryMetadata>());
    for (const auto& [key, value] : mesh.metadata)
      dm.metadata()->AddEntryString(key, value.empty() ? kEmptyValue : value);
  }

  draco::ExpertEncoder encoder(dm);
  encoder.SetSpeedOptions(options.speed, options.speed);
  if (exact) {
    encoder.SetEncodingMethod(draco::MESH_SEQUENTIAL_ENCODING);
  } else {
    encoder.SetEncodingMethod(draco::MESH_EDGEBREAKER_ENCODING);
    encoder.SetAttributeQuantization(pos_id, options.bits);
    for (const int id : field_ids) encoder.SetAttributeQuantization(id, options.bits);
  }
  draco::EncoderBuffer buffer;
  const draco::Status status = encoder.EncodeToBuffer(&buffer);
  if (!status.ok())
    fail(ASM_E_INVALID_MESH, context, ": Draco could not encode the mesh: ", status_text(status));
  const auto* bytes = reinterpret_cast<const unsigned char*>(buffer.data());
  return std::vector<unsigned char>(bytes, bytes + buffer.size());
}

// --------------------------------------------------------------- decoding ---

// All values of an attribute as doubles, value-major (values[i * k + c]),
// dequantizing in double precision when the decoder left them quantized.
std::vector<double> attribute_doubles(const draco::PointAttribute& a, const std::string& where,
                                      const std::string& what) {
  const std::size_t k = static_cast<std::size_t>(a.num_components());
  const std::size_t n = a.size();
  std::vector<double> out(n * k);
  if (n == 0) return out;
  const std::uint8_t* base = a.GetAddress(draco::AttributeValueIndex(0));
  const std::size_t stride = static_cast<std::size_t>(a.byte_stride());
  const draco::AttributeTransformData* transform = a.GetAttributeTransformData();
  if (transform) {
    draco::AttributeQuantizationTransform q;
    if (transform->transform_type() != draco::ATTRIBUTE_QUANTIZATION_TRANSFORM ||
        !q.InitFromAttribute(a) || a.data_type() != draco::DT_INT32)
      fail(ASM_E_FORMAT, where, ": ", what,
           " uses an unsupported Draco "
           "attribute transform");
    const int bits = q.quantization_bits();
    if (bits < 1 || bits > 30)
      fail(ASM_E_FORMAT, where, ": ", what, " has ", bits, " quantization bits");
    const double step =
        static_cast<double>(q.range()) / static_cast<double>((std::uint32_t{1} << bits) - 1);
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t c = 0; c < k; ++c) {
        std::int32_t v;
        std::memcpy(&v, base + i * stride + c * 4, 4);
        out[i * k + c] =
            static_cast<double>(q.min_value(static_cast<int>(c))) + static_cast<double>(v) * step;
      }
    }
    return out;
  }
  auto convert = [&](auto tag) {
    using T = decltype(tag);
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t c = 0; c < k; ++c) {
        T v;
        std::memcpy(&v, base + i * stride + c * sizeof(T), sizeof(T));
        out[i * k + c] = static_cast<double>(v);
      }
    }
  };
  switch (a.data_type()) {
    case draco::DT_INT8:
      convert(std::int8_t{});
      break;
    case draco::DT_UINT8:
      convert(std::uint8_t{});
      break;
    case draco::DT_INT16:
      convert(std::int16_t{});
      break;
    case draco::DT_UINT16:
      convert(std::uint16_t{});
      break;
    case draco::DT_INT32:
      convert(std::int32_t{});
      break;
    case draco::DT_UINT32:
      convert(std::uint32_t{});
      break;
    case draco::DT_INT64:
      convert(std::int64_t{});
      break;
    case draco::DT_UINT64:
      convert(std::uint64_t{});
      break;
    case draco::DT_FLOAT32:
      convert(float{});
      break;
    case draco::DT_FLOAT64:
      if (stride == k * sizeof(double)) {
        std::memcpy(out.data(), base, n * k * sizeof(double));
      } else {
        convert(double{});
      }
      break;
    default:
      fail(ASM_E_FORMAT, where, ": ", what, " has a non-numeric data type (",
           static_cast<int>(a.data_type()), ")");
  }
  return out;
}

// Canonical triangle order: each triangle rotated to start at its smallest
// index (orientation kept), then sorted lexicographically; a bucket sort by
// the first index, the few triangles of a bucket sorted by insertion.
void canonical_order(std::vector<std::int32_t>& tri, std::size_t nv) {
  const std::size_t nt = tri.size() / 3;
  std::vector<std::array<std::int32_t, 3>> t(nt);
  std::vector<std::size_t> start(nv + 1, 0);
  for (std::size_t f = 0; f < nt; ++f) {
    const std::int32_t a = tri[3 * f], b = tri[3 * f + 1], c = tri[3 * f + 2];
    if (b < a && b <= c) {
      t[f] = {b, c, a};
    } else if (c < a && c < b) {
      t[f] = {c, a, b};
    } else {
      t[f] = {a, b, c};
    }
    ++start[static_cast<std::size_t>(t[f][0]) + 1];
  }
  for (std::size_t v = 0; v < nv; ++v) start[v + 1] += start[v];
  std::vector<std::size_t> next(start.begin(), start.end() - 1);
  std::vector<std::array<std::int32_t, 3>> sorted(nt);
  for (const auto& x : t) sorted[next[static_cast<std::size_t>(x[0])]++] = x;
  for (std::size_t v = 0; v < nv; ++v) {
    for (std::size_t i = start[v] + 1; i < start[v + 1]; ++i) {
      const std::array<std::int32_t, 3> x = sorted[i];
      std::size_t j = i;
      for (; j > start[v] && x < sorted[j - 1]; --j) sorted[j] = sorted[j - 1];
      sorted[j] = x;
    }
  }
  for (std::size_t f = 0; f < nt; ++f)
    std::copy(sorted[f].begin(), sorted[f].end(), tri.begin() + static_cast<std::ptrdiff_t>(3 * f));
}

// Counts a Draco mesh header claims, read before Draco decodes anything.
// Draco 1.5.5's edgebreaker decoder sizes its tables by the claimed face
// count before looking at the data (found by fuzzing: a 500-byte file made
// it ask for 4.7 GB); the sequential decoder bounds its count by the bytes
// left. This reads the header (DRACO, version, type, method, flags), skips
// the metadata and reads the connectivity counts as Draco 1.5.5 does
// (bitstream versions 1.x..2.2), so that they can be held to the limits
// first. Where the data ends early or is malformed the check stops
// quietly: Draco then refuses the data itself.
class DracoPeek {
 public:
  DracoPeek(const unsigned char* p, std::size_t n) : p_(p), end_(p + n) {}
  std::size_t left() const { return static_cast<std::size_t>(end_ - p_); }
  bool u8(std::uint32_t& v) {
    if (p_ == end_) return false;
    v = *p_++;
    return true;
  }
  bool u16(std::uint32_t& v) {
    if (left() < 2) return false;
    v = static_cast<std::uint32_t>(p_[0]) | static_cast<std::uint32_t>(p_[1]) << 8;
    p_ += 2;
    return true;
  }
  bool u32(std::uint32_t& v) {
    if (left() < 4) return false;
    v = 0;
    for (int i = 3; i >= 0; --i) v = v << 8 | p_[i];
    p_ += 4;
    return true;
  }
  // Draco's DecodeVarint<uint32_t>: at most 5 bytes, high bits dropped.
  bool varint(std::uint32_t& v) {
    std::uint64_t value = 0;
    for (int i = 0; i < 5; ++i) {
      std::uint32_t byte = 0;
      if (!u8(byte)) return false;
      value |= static_cast<std::uint64_t>(byte & 0x7f) << (7 * i);
      if (!(byte & 0x80)) {
        v = static_cast<std::uint32_t>(value);
        return true;
      }
    }
    return false;
  }
  bool skip(std::size_t n) {
    if (left() < n) return false;
    p_ += n;
    return true;
  }
  // A (geometry) metadata block: entries and nested sub-metadata.
  bool skip_metadata() {
    std::uint64_t pending = 1;
    bool root = true;
    while (pending > 0) {
      --pending;
      std::uint32_t n = 0;
      if (!root && (!u8(n) || !skip(n))) return false;  // sub-metadata name
      root = false;
      std::uint32_t entries = 0;
      if (!varint(entries)) return false;
      for (std::uint32_t i = 0; i < entries; ++i) {
        std::uint32_t size = 0;
        if (!u8(n) || !skip(n) || !varint(size) || size == 0 || !skip(size)) return false;
      }
      std::uint32_t subs = 0;
      if (!varint(subs) || subs > left()) return false;
      pending += subs;
    }
    return true;
  }

 private:
  const unsigned char* p_;
  const unsigned char* end_;
};

void check_draco_counts(const void* data, std::size_t size, const ReadLimits& limits,
                        const std::string& where) {
  DracoPeek in(static_cast<const unsigned char*>(data), size);
  std::uint32_t major = 0, minor = 0, type = 0, method = 0, flags = 0;
  if (size < 5 || std::memcmp(data, "DRACO", 5) != 0) return;
  in.skip(5);
  if (!in.u8(major) || !in.u8(minor) || !in.u8(type) || !in.u8(method) || !in.u16(flags)) return;
  const std::uint32_t version = major << 8 | minor;
  if (type != draco::TRIANGULAR_MESH) return;
  if (version >= 0x0103 && (flags & METADATA_FLAG_MASK)) {
    std::uint32_t att_metadata = 0;
    if (!in.varint(att_metadata)) return;
    for (std::uint32_t i = 0; i < att_metadata; ++i) {
      std::uint32_t id = 0;
      if (!in.varint(id) || !in.skip_metadata()) return;
    }
    if (!in.skip_metadata()) return;
  }
  const bool fixed = version < 0x0200;  // counts as uint32, later varints
  auto count = [&](std::uint32_t& v) { return fixed ? in.u32(v) : in.varint(v); };
  std::uint32_t faces = 0, vertices = 0;
  if (method == draco::MESH_SEQUENTIAL_ENCODING) {
    // (Draco bounds the faces by the bytes left itself.)
    if (version < 0x0202 ? !(in.u32(faces) && in.u32(vertices))
                         : !(in.varint(faces) && in.varint(vertices)))
      return;
  } else if (method == draco::MESH_EDGEBREAKER_ENCODING) {
    std::uint32_t traversal = 0, new_vertices = 0, attribute_data = 0, symbols = 0, splits = 0;
    if (!in.u8(traversal)) return;
    if (version < 0x0202 && !count(new_vertices)) return;
    if (!count(vertices) || !count(faces) || !in.u8(attribute_data) || !count(symbols) ||
        !count(splits))
      return;
    // The standard traversal stores at least one bit per symbol (and Draco
    // allows at most 4/3 faces per symbol); the valence traversal is
    // entropy coded, bounded only by the limits below.
    if (traversal == draco::MESH_EDGEBREAKER_STANDARD_ENCODING && symbols / 8 > in.left())
      fail(ASM_E_FORMAT, where, ": the Draco data claims ", symbols,
           " edgebreaker symbols (at least one bit each), but only ", in.left(), " bytes follow");
  } else {
    return;
  }
  if (faces > limits.max_triangles)
    fail(ASM_E_LIMIT, where, ": the Draco data claims ", faces,
         " triangles, more than the triangle limit of ", limits.max_triangles);
  if (vertices > limits.max_vertices)
    fail(ASM_E_LIMIT, where, ": the Draco data claims ", vertices,
         " vertices, more than the vertex limit of ", limits.max_vertices);
}

MeshData decode(const void* data, std::size_t size, const ReadLimits& limits,
                const std::string& where) {
  if (!data || size == 0) fail(ASM_E_FORMAT, where, ": empty Draco data");
  draco::DecoderBuffer buffer;
  buffer.Init(static_cast<const char*>(data), size);
  auto type = draco::Decoder::GetEncodedGeometryType(&buffer);
  if (!type.ok()) fail(ASM_E_FORMAT, where, ": not Draco data: ", status_text(type.status()));
  if (type.value() == draco::POINT_CLOUD)
    fail(ASM_E_FORMAT, where,
         ": the Draco data is a point cloud (no faces); "
         "a triangle mesh is needed");
  if (type.value() != draco::TRIANGULAR_MESH)
    fail(ASM_E_FORMAT, where, ": unknown Draco geometry type ", static_cast<int>(type.value()));
  check_draco_counts(data, size, limits, where);
  buffer.Init(static_cast<const char*>(data), size);
  draco::Decoder decoder;
  // Quantized values come out as integers with their parameters, and are
  // dequantized here in double precision.
  decoder.SetSkipAttributeTransform(draco::GeometryAttribute::POSITION);
  decoder.SetSkipAttributeTransform(draco::GeometryAttribute::GENERIC);
  auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
  if (!decoded.ok())
    fail(ASM_E_FORMAT, where, ": invalid Draco data: ", status_text(decoded.status()));
  const std::unique_ptr<draco::Mesh> dm = std::move(decoded).value();
  const std::size_t np = dm->num_points();
  const std::size_t nf = dm->num_faces();
  if (nf == 0)
    fail(ASM_E_FORMAT, where,
         ": the Draco mesh has no faces (a point cloud); "
         "a triangle mesh is needed");
  if (nf > limits.max_triangles)
    fail(ASM_E_LIMIT, where, ": ", nf,
         " triangles, more than the triangle "
         "limit of ",
         limits.max_triangles);
  const draco::PointAttribute* pos = dm->GetNamedAttribute(draco::GeometryAttribute::POSITION);
  if (!pos) fail(ASM_E_FORMAT, where, ": the Draco mesh has no POSITION attribute");
  if (pos->num_components() != 3)
    fail(ASM_E_FORMAT, where, ": the POSITION attribute has ",
         static_cast<int>(pos->num_components()), " components, expected 3");

  const draco::GeometryMetadata* gm = dm->GetMetadata();
  auto attribute_name = [&](int id, std::string& name) {
    const draco::AttributeMetadata* md = gm ? dm->GetAttributeMetadataByAttributeId(id) : nullptr;
    return md && md->GetEntryString(kNameEntry, &name);
  };
  int index_id = -1;
  for (int id = 0; id < dm->num_attributes(); ++id) {
    std::string name;
    if (dm->attribute(id)->attribute_type() == draco::GeometryAttribute::GENERIC &&
        attribute_name(id, name) && name == kVertexIndex) {
      // (Else one would be the order and the other a field of that name,
      // which no encoder writes: found by fuzzing.)
      if (index_id >= 0)
        fail(ASM_E_FORMAT, where, ": attributes ", index_id, " and ", id, " are both named '",
             kVertexIndex, "'");
      index_id = id;
    }
  }
  auto check_index = [&](const draco::PointAttribute& a, draco::PointIndex p, const char* what) {
    const draco::AttributeValueIndex i = a.mapped_index(p);
    if (i.value() >= a.size())
      fail(ASM_E_FORMAT, where, ": point ", p.value(), " maps to ", what, " value ", i.value(),
           " of ", a.size());
    return static_cast<std::size_t>(i.value());
  };

  // The vertex of each point: asm_vertex_index (files written compressed by
  // asmesh), else the POSITION value the point uses (Draco's order).
  std::vector<std::uint32_t> vertex_of(np);
  std::size_t nv = 0;
  if (index_id >= 0) {
    const draco::PointAttribute& ia = *dm->attribute(index_id);
    if (ia.num_components() != 1)
      fail(ASM_E_FORMAT, where, ": ", kVertexIndex, " has ", static_cast<int>(ia.num_components()),
           " components");
    const std::vector<double> idx = attribute_doubles(ia, where, kVertexIndex);
    for (std::size_t p = 0; p < np; ++p) {
      const double v =
          idx[check_index(ia, draco::PointIndex(static_cast<std::uint32_t>(p)), kVertexIndex)];
      if (!(v >= 0 && v < static_cast<double>(np)) || v != std::floor(v))
        fail(ASM_E_FORMAT, where, ": point ", p, " has ", kVertexIndex, " ", v,
             ", out of range for ", np, " points");
      vertex_of[p] = static_cast<std::uint32_t>(v);
      nv = std::max(nv, static_cast<std::size_t>(vertex_of[p]) + 1);
    }
  } else {
    for (std::size_t p = 0; p < np; ++p)
      vertex_of[p] = static_cast<std::uint32_t>(
          check_index(*pos, draco::PointIndex(static_cast<std::uint32_t>(p)), "POSITION"));
    nv = pos->size();
  }
  if (nv > limits.max_vertices)
    fail(ASM_E_LIMIT, where, ": ", nv,
         " vertices, more than the vertex limit "
         "of ",
         limits.max_vertices);

  // Spreads an attribute's values onto the vertices.
  std::vector<char> seen;
  auto gather = [&](const draco::PointAttribute& a, const std::string& what,
                    std::vector<double>& out) {
    const std::size_t k = static_cast<std::size_t>(a.num_components());
    const std::vector<double> values = attribute_doubles(a, where, what);
    out.assign(nv * k, 0.0);
    for (std::size_t p = 0; p < np; ++p) {
      const std::size_t i =
          check_index(a, draco::PointIndex(static_cast<std::uint32_t>(p)), what.c_str());
      std::copy_n(values.begin() + static_cast<std::ptrdiff_t>(i * k), k,
                  out.begin() + static_cast<std::ptrdiff_t>(vertex_of[p] * k));
    }
  };

  MeshData mesh;
  if (index_id >= 0) {
    seen.assign(nv, 0);
    for (std::size_t p = 0; p < np; ++p) seen[vertex_of[p]] = 1;
    for (std::size_t v = 0; v < nv; ++v) {
      if (!seen[v])
        fail(ASM_E_FORMAT, where, ": ", kVertexIndex, " never names vertex ", v, " of ", nv);
    }
    gather(*pos, "POSITION", mesh.xyz);
  } else {
    mesh.xyz = attribute_doubles(*pos, where, "POSITION");  // vertex = value
  }

  mesh.tri.resize(nf * 3);
  for (std::size_t f = 0; f < nf; ++f) {
    const draco::Mesh::Face& face = dm->face(draco::FaceIndex(static_cast<std::uint32_t>(f)));
    for (int c = 0; c < 3; ++c) {
      const std::uint32_t p = face[c].value();
      if (p >= np)
        fail(ASM_E_FORMAT, where, ": face ", f, " uses point ", p, ", but there are only ", np);
      mesh.tri[3 * f + static_cast<std::size_t>(c)] = static_cast<std::int32_t>(vertex_of[p]);
    }
  }
  if (index_id >= 0) canonical_order(mesh.tri, nv);

  for (int id = 0; id < dm->num_attributes(); ++id) {
    const draco::PointAttribute& a = *dm->attribute(id);
    if (id == index_id || a.attribute_type() != draco::GeometryAttribute::GENERIC)
      continue;  // NORMAL, COLOR, TEX_COORD, ... are not fields
    FieldData field;
    if (!attribute_name(id, field.name)) field.name = "generic_" + std::to_string(a.unique_id());
    const std::string what = "attribute " + quoted(field.name);
    field.components = a.num_components();
    if (field.components < 1 || field.components > 16)
      fail(ASM_E_FORMAT, where, ": ", what, " has ", field.components,
           " components (a field has 1..16)");
    const draco::AttributeMetadata* md = dm->GetAttributeMetadataByAttributeId(id);
    std::int32_t value = 0;
    if (md && md->GetEntryInt(kFlagsEntry, &value)) field.flags = static_cast<std::uint32_t>(value);
    if (md && md->GetEntryInt(kComponentsEntry, &value) && value != field.components)
      fail(ASM_E_FORMAT, where, ": ", what, " has ", field.components,
           " components, but its metadata says ", value);
    if (index_id < 0 && pos->is_mapping_identity() && a.is_mapping_identity() && a.size() == nv) {
      field.values = attribute_doubles(a, where, what);  // point = vertex
    } else {
      gather(a, what, field.values);
    }
    mesh.fields.push_back(std::move(field));
  }

  if (gm) {
    for (const auto& [key, entry] : gm->entries()) {
      if (key.compare(0, 4, "asm_") == 0) continue;
      const std::vector<std::uint8_t>& bytes = entry.data();
      std::string value(bytes.begin(), bytes.end());
      if (value == kEmptyValue) {
        value.clear();
      } else if (value.find('\0') != std::string::npos) {
        continue;  // a binary entry of another tool: not a string
      }
      // Nor can a key with a zero byte be a C string (the C API's).
      if (key.empty() || key.find('\0') != std::string::npos) continue;
      mesh.metadata[key] = std::move(value);
    }
  }
  return mesh;
}

}  // namespace

std::vector<unsigned char> encode_draco(const MeshData& mesh, const DracoOptions& options) {
  return encode(mesh, options, "cannot encode Draco");
}

MeshData decode_draco(const void* data, std::size_t size, const ReadLimits& limits) {
  return decode(data, size, limits, "Draco buffer");
}

MeshData read_draco(const std::string& path, const ReadLimits& limits) {
  const std::string data = read_file_bytes(path);
  if (data.empty()) fail(ASM_E_FORMAT, path, ": empty file");
  return decode(data.data(), data.size(), limits, path);
}

void write_draco(const std::string& path, const MeshData& mesh, const DracoOptions& options) {
  const std::vector<unsigned char> bytes = encode(mesh, options, cannot_write(path));
  OutputFile out(path);
  out.write(bytes.data(), bytes.size());
  out.close();
}

}  // namespace asmesh::io
