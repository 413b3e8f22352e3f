// Draco encoding/decoding (src/io): exact and compressed modes, files of
// other encoders, and robustness against broken buffers.
#include <gtest/gtest.h>

#include <draco/compression/encode.h>
#include <draco/mesh/mesh.h>
#include <draco/point_cloud/point_cloud.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>

#include "io_test_util.hpp"

using namespace iotest;
namespace io = asmesh::io;

namespace {

std::vector<unsigned char> encode(const MeshData& m, int bits, int speed = 5) {
  io::DracoOptions o;
  o.bits = bits;
  o.speed = speed;
  return io::encode_draco(m, o);
}

MeshData decode(const std::vector<unsigned char>& b,
                const asmesh::ReadLimits& limits = {}) {
  return io::decode_draco(b.data(), b.size(), limits);
}

// A double with random bits that is finite (subnormals, -0.0, huge and tiny
// values all occur), or a few special values.
double random_double(std::mt19937_64& rng) {
  for (;;) {
    const std::uint64_t bits = rng();
    double d;
    std::memcpy(&d, &bits, 8);
    if (std::isfinite(d)) return d;
  }
}

MeshData random_mesh(std::mt19937_64& rng) {
  MeshData m = uv_sphere(8, 12);
  for (double& x : m.xyz) x = random_double(rng);
  const double specials[] = {-0.0, 0.0, 5e-324, -5e-324, 2.2250738585072009e-308,
                             std::numeric_limits<double>::max(),
                             -std::numeric_limits<double>::max(), 1e-300, 0.1};
  std::copy(std::begin(specials), std::end(specials), m.xyz.begin());
  FieldData s{"s", 1, ASM_FIELD_CONSERVED, {}};
  FieldData w{"w", 16, 0, {}};
  for (std::size_t v = 0; v < m.vertex_count(); ++v) s.values.push_back(random_double(rng));
  for (std::size_t i = 0; i < 16 * m.vertex_count(); ++i) w.values.push_back(random_double(rng));
  m.fields = {s, w};
  m.metadata = {{"time", "1.25"}, {"empty", ""}, {"long", std::string(70000, 'x')},
                {"newline", "a\nb"}};
  return m;
}

// Error bound of compressed mode, per component (docs/io.md). Draco maps an
// attribute onto a grid of step range / (2^bits - 1), where range is the
// largest extent over the attribute's components, and rounds to the nearest
// point: at most half a step, which is below range / 2^bits. It computes in
// float32, which adds at most about 2^-24 * (max|x| + 5 range); decoding
// here is in double. Bound tested: range / 2^bits + 2^-21 * (range + max|x|);
// and range / 2^bits alone for positions (max|x| ~ range) at bits <= 18, where
// float32 rounding is far below the step.
double error_bound(const std::vector<double>& values, int k, int bits,
                   bool with_float = true) {
  double range = 0, big = 0;
  for (int c = 0; c < k; ++c) {
    double lo = INFINITY, hi = -INFINITY;
    for (std::size_t i = c; i < values.size(); i += k) {
      lo = std::min(lo, values[i]);
      hi = std::max(hi, values[i]);
      big = std::max(big, std::fabs(values[i]));
    }
    range = std::max(range, hi - lo);
  }
  return range / std::ldexp(1.0, bits) +
         (with_float ? std::ldexp(range + big, -21) : 0.0);
}

double max_error(const std::vector<double>& a, const std::vector<double>& b) {
  double e = 0;
  for (std::size_t i = 0; i < a.size(); ++i) e = std::max(e, std::fabs(a[i] - b[i]));
  return e;
}

// Triangles rotated to start at their smallest index, then sorted.
std::vector<int32_t> canonical(const std::vector<int32_t>& tri) {
  std::vector<std::array<int32_t, 3>> t;
  for (std::size_t i = 0; i < tri.size(); i += 3) {
    std::array<int32_t, 3> a = {tri[i], tri[i + 1], tri[i + 2]};
    std::rotate(a.begin(), std::min_element(a.begin(), a.end()), a.end());
    t.push_back(a);
  }
  std::sort(t.begin(), t.end());
  std::vector<int32_t> out;
  for (const auto& a : t) out.insert(out.end(), a.begin(), a.end());
  return out;
}

MeshData field_sphere(double cx, double cy, double cz, int n_lat = 40) {
  MeshData m = uv_sphere(n_lat, 2 * n_lat, 1.0, cx, cy, cz);
  FieldData c{"conc", 1, ASM_FIELD_CONSERVED, {}};
  FieldData u{"vel", 3, 0, {}};
  for (std::size_t v = 0; v < m.vertex_count(); ++v) {
    c.values.push_back(2 + std::sin(3 * m.xyz[3 * v]) * 1e-3);
    for (int k = 0; k < 3; ++k) u.values.push_back(std::cos(m.xyz[3 * v + k] * (k + 1)) * 50);
  }
  m.fields = {c, u};
  m.metadata = {{"time", "3.5"}, {"empty", ""}};
  return m;
}

// A Draco mesh made here with Draco's own API, as another program would.
std::unique_ptr<draco::Mesh> foreign_mesh(const MeshData& m) {
  auto dm = std::make_unique<draco::Mesh>();
  const std::size_t nv = m.vertex_count();
  dm->set_num_points(static_cast<uint32_t>(nv));
  for (std::size_t t = 0; t < m.triangle_count(); ++t) {
    draco::Mesh::Face f;
    for (int c = 0; c < 3; ++c) f[c] = draco::PointIndex(static_cast<uint32_t>(m.tri[3 * t + c]));
    dm->AddFace(f);
  }
  draco::GeometryAttribute pos;
  pos.Init(draco::GeometryAttribute::POSITION, nullptr, 3, draco::DT_FLOAT32, false, 12, 0);
  const int pid = dm->AddAttribute(pos, true, static_cast<uint32_t>(nv));
  for (std::size_t v = 0; v < nv; ++v) {
    const float x[3] = {float(m.xyz[3 * v]), float(m.xyz[3 * v + 1]), float(m.xyz[3 * v + 2])};
    dm->attribute(pid)->SetAttributeValue(draco::AttributeValueIndex(static_cast<uint32_t>(v)), x);
  }
  draco::GeometryAttribute gen;
  gen.Init(draco::GeometryAttribute::GENERIC, nullptr, 1, draco::DT_UINT16, false, 2, 0);
  const int gid = dm->AddAttribute(gen, true, static_cast<uint32_t>(nv));
  for (std::size_t v = 0; v < nv; ++v) {
    const uint16_t val = static_cast<uint16_t>(v * 7);
    dm->attribute(gid)->SetAttributeValue(draco::AttributeValueIndex(static_cast<uint32_t>(v)), &val);
  }
  return dm;
}

std::vector<unsigned char> draco_encode(const draco::Mesh& dm, bool sequential) {
  draco::Encoder enc;
  if (sequential) enc.SetEncodingMethod(draco::MESH_SEQUENTIAL_ENCODING);
  draco::EncoderBuffer buf;
  const draco::Status s = enc.EncodeMeshToBuffer(dm, &buf);
  EXPECT_TRUE(s.ok()) << s.error_msg_string();
  return std::vector<unsigned char>(buf.data(), buf.data() + buf.size());
}

// Decoding a broken buffer: an asmesh format error or a mesh, never anything
// else (and never a crash).
int decode_outcome(const unsigned char* data, std::size_t size) {
  try {
    io::decode_draco(data, size, {});
    return 1;
  } catch (const asmesh::Error& e) {
    EXPECT_TRUE(e.status() == ASM_E_FORMAT || e.status() == ASM_E_LIMIT) << e.what();
    return 0;
  }
}

}  // namespace

TEST(IoDraco, ExactModeIsBitForBitInOrder) {
  std::mt19937_64 rng(42);
  for (int round = 0; round < 3; ++round) {
    const MeshData m = random_mesh(rng);
    const MeshData r = decode(encode(m, 0, round * 5));
    expect_identical(m, r);
  }
}

TEST(IoDraco, ExactModeKeepsUnusedVerticesAndNonFiniteBits) {
  MeshData m = octahedron();
  m.xyz.insert(m.xyz.end(), {7, 8, 9});  // vertex 6: no triangle uses it
  for (FieldData& f : m.fields) f.values.resize(f.values.size() + f.components, -1);
  m.fields[0].values[6] = std::numeric_limits<double>::quiet_NaN();
  m.fields[0].values[5] = -std::numeric_limits<double>::infinity();
  const MeshData r = decode(encode(m, 0));
  expect_identical(m, r);
}

TEST(IoDraco, ExactFileRoundTrip) {
  const MeshData m = octahedron();
  io::write_draco(tmp_path("octa.drc"), m, {});
  expect_identical(m, io::read_draco(tmp_path("octa.drc"), {}));
}

TEST(IoDraco, CompressedStaysWithinTheQuantizationBound) {
  const MeshData m = field_sphere(0.3, -0.2, 0.1);
  std::size_t last_size = 0;
  for (const int bits : {8, 12, 16, 20, 24}) {
    const std::vector<unsigned char> b = encode(m, bits);
    const MeshData r = decode(b);
    ASSERT_EQ(r.vertex_count(), m.vertex_count()) << bits;
    // Vertex order restored; triangles the same set, in canonical order.
    EXPECT_EQ(r.tri, canonical(m.tri)) << bits;
    const double e = max_error(m.xyz, r.xyz);
    EXPECT_LE(e, error_bound(m.xyz, 3, bits)) << bits;
    ASSERT_EQ(r.fields.size(), 2u);
    for (std::size_t f = 0; f < 2; ++f) {
      EXPECT_EQ(r.fields[f].name, m.fields[f].name);
      EXPECT_EQ(r.fields[f].flags, m.fields[f].flags);
      EXPECT_EQ(r.fields[f].components, m.fields[f].components);
      EXPECT_LE(max_error(m.fields[f].values, r.fields[f].values),
                error_bound(m.fields[f].values, m.fields[f].components, bits))
          << bits << " " << m.fields[f].name;
    }
    EXPECT_EQ(r.metadata, m.metadata);
    if (bits <= 18) {
      EXPECT_LE(e, error_bound(m.xyz, 3, bits, false)) << bits;
    }
    EXPECT_GT(b.size(), last_size) << "more bits, more bytes";
    last_size = b.size();
  }
  // Compressed is much smaller than exact.
  EXPECT_LT(encode(m, 12).size() * 4, encode(m, 0).size());
}

TEST(IoDraco, CompressedBitCountsAndSpeedsFarFromTheOrigin) {
  const MeshData m = field_sphere(-5, 2, 0);
  for (const int bits : {9, 11, 14, 17, 19, 22, 23}) {
    const MeshData r = decode(encode(m, bits, bits % 11));
    EXPECT_LE(max_error(m.xyz, r.xyz), error_bound(m.xyz, 3, bits)) << bits;
    EXPECT_EQ(r.tri, canonical(m.tri));
  }
}

TEST(IoDraco, CompressedRejectsUnusedVerticesAndBadOptions) {
  MeshData m = tetrahedron();
  m.xyz.insert(m.xyz.end(), {5, 5, 5});
  expect_error([&] { encode(m, 12); }, ASM_E_INVALID_MESH,
               {"vertex 4 is used by no triangle"});
  expect_error([] { encode(tetrahedron(), 7); }, ASM_E_INVALID_ARGUMENT,
               {"bits", "8..30", "got 7"});
  expect_error([] { encode(tetrahedron(), 31); }, ASM_E_INVALID_ARGUMENT, {"got 31"});
  expect_error([] { encode(tetrahedron(), 25); }, ASM_E_UNSUPPORTED,
               {"bits 25 are not supported", "8..24"});
  expect_error([] { encode(tetrahedron(), 0, 11); }, ASM_E_INVALID_ARGUMENT,
               {"speed", "got 11"});
  MeshData big = tetrahedron();
  big.xyz[0] = 1e300;
  expect_error([&] { encode(big, 16); }, ASM_E_INVALID_ARGUMENT,
               {"vertex 0", "float32"});
  expect_error([] { encode(MeshData{}, 0); }, ASM_E_INVALID_ARGUMENT, {"no triangles"});
  MeshData meta = tetrahedron();
  meta.metadata[std::string(300, 'k')] = "v";
  expect_error([&] { encode(meta, 0); }, ASM_E_INVALID_ARGUMENT, {"1..255 bytes"});
}

TEST(IoDraco, DecodesOtherEncodersInDracosOrder) {
  const MeshData m = uv_sphere(6, 10);
  for (const bool sequential : {true, false}) {
    const std::unique_ptr<draco::Mesh> dm = foreign_mesh(m);
    const MeshData r = decode(draco_encode(*dm, sequential));
    ASSERT_EQ(r.vertex_count(), m.vertex_count());
    ASSERT_EQ(r.triangle_count(), m.triangle_count());
    ASSERT_EQ(r.fields.size(), 1u);
    EXPECT_EQ(r.fields[0].name, "generic_1");
    EXPECT_EQ(r.fields[0].components, 1);
    EXPECT_TRUE(r.metadata.empty());
    // Whatever the order, each vertex keeps its own value: the generic
    // attribute held 7 * (original index); positions are float32.
    for (std::size_t v = 0; v < r.vertex_count(); ++v) {
      const std::size_t orig = static_cast<std::size_t>(r.fields[0].values[v] / 7);
      for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(r.xyz[3 * v + c], m.xyz[3 * orig + c], 1e-3) << v;
    }
    if (sequential) {  // the sequential encoder keeps the order
      for (std::size_t v = 0; v < r.vertex_count(); ++v)
        EXPECT_EQ(r.fields[0].values[v], 7.0 * v);
      EXPECT_EQ(r.tri, m.tri);
    }
  }
}

TEST(IoDraco, RejectsPointClouds) {
  draco::PointCloud pc;
  pc.set_num_points(3);
  draco::GeometryAttribute pos;
  pos.Init(draco::GeometryAttribute::POSITION, nullptr, 3, draco::DT_FLOAT32, false, 12, 0);
  const int id = pc.AddAttribute(pos, true, 3);
  for (uint32_t i = 0; i < 3; ++i) {
    const float x[3] = {float(i), 0, 0};
    pc.attribute(id)->SetAttributeValue(draco::AttributeValueIndex(i), x);
  }
  draco::Encoder enc;
  draco::EncoderBuffer buf;
  ASSERT_TRUE(enc.EncodePointCloudToBuffer(pc, &buf).ok());
  expect_error([&] { io::decode_draco(buf.data(), buf.size(), {}); }, ASM_E_FORMAT,
               {"Draco buffer", "point cloud"});
}

TEST(IoDraco, RejectsWideAndNonNumericAttributes) {
  const MeshData m = tetrahedron();
  {
    std::unique_ptr<draco::Mesh> dm = foreign_mesh(m);
    draco::GeometryAttribute wide;
    wide.Init(draco::GeometryAttribute::GENERIC, nullptr, 17, draco::DT_FLOAT32, false, 68, 0);
    const int id = dm->AddAttribute(wide, true, 4);
    const std::vector<float> zero(17, 0.f);
    for (uint32_t v = 0; v < 4; ++v)
      dm->attribute(id)->SetAttributeValue(draco::AttributeValueIndex(v), zero.data());
    expect_error([&] { decode(draco_encode(*dm, true)); }, ASM_E_FORMAT,
                 {"17 components"});
  }
  {
    std::unique_ptr<draco::Mesh> dm = foreign_mesh(m);
    draco::GeometryAttribute flags;
    flags.Init(draco::GeometryAttribute::GENERIC, nullptr, 1, draco::DT_BOOL, false, 1, 0);
    const int id = dm->AddAttribute(flags, true, 4);
    for (uint32_t v = 0; v < 4; ++v) {
      const bool b = v % 2;
      dm->attribute(id)->SetAttributeValue(draco::AttributeValueIndex(v), &b);
    }
    expect_error([&] { decode(draco_encode(*dm, true)); }, ASM_E_FORMAT,
                 {"non-numeric"});
  }
}

TEST(IoDraco, TruncatedBuffersFailCleanly) {
  for (const int bits : {0, 14}) {
    const std::vector<unsigned char> b = encode(field_sphere(0, 0, 0, 8), bits);
    int accepted = 0;
    const std::size_t step = std::max<std::size_t>(1, b.size() / 1000);
    for (std::size_t n = 0; n < b.size(); n += (n < 300 ? 1 : step)) {
      // A copy of exactly n bytes, so that reading past it is caught.
      std::vector<unsigned char> cut(b.begin(), b.begin() + n);
      accepted += decode_outcome(cut.data(), cut.size());
    }
    EXPECT_EQ(accepted, 0) << "bits " << bits;
  }
  expect_error([] { io::decode_draco(nullptr, 0, {}); }, ASM_E_FORMAT, {"empty"});
  const std::vector<unsigned char> b = encode(octahedron(), 0);
  const std::vector<unsigned char> cut(b.begin(), b.begin() + b.size() / 2);
  expect_error([&] { decode(cut); }, ASM_E_FORMAT, {"Draco buffer", "invalid Draco data"});
}

TEST(IoDraco, GarbageNeverCrashes) {
  std::mt19937_64 rng(7);
  for (int i = 0; i < 3000; ++i) {
    std::vector<unsigned char> g(rng() % 400);
    for (auto& c : g) c = static_cast<unsigned char>(rng());
    if (i % 2 && g.size() >= 5) std::memcpy(g.data(), "DRACO", 5);
    decode_outcome(g.data(), g.size());
  }
  for (const int bits : {0, 11}) {
    const std::vector<unsigned char> b = encode(field_sphere(0, 0, 0, 8), bits);
    for (int i = 0; i < 1500; ++i) {
      std::vector<unsigned char> g = b;
      for (int k = 0; k < 1 + i % 4; ++k) g[rng() % g.size()] ^= static_cast<unsigned char>(1 + rng() % 255);
      decode_outcome(g.data(), g.size());
    }
  }
  const std::string text = "not a draco file at all";
  expect_error([&] { io::decode_draco(text.data(), text.size(), {}); }, ASM_E_FORMAT,
               {"Draco buffer", "not Draco data"});
}

TEST(IoDraco, LimitsAndFiles) {
  const std::vector<unsigned char> b = encode(octahedron(), 0);
  asmesh::ReadLimits l;
  l.max_vertices = 5;
  expect_error([&] { decode(b, l); }, ASM_E_LIMIT, {"6 vertices", "limit of 5"});
  l = {};
  l.max_triangles = 7;
  expect_error([&] { decode(b, l); }, ASM_E_LIMIT, {"8 triangles", "limit of 7"});
  expect_error([] { io::read_draco(tmp_path("missing.drc"), {}); }, ASM_E_IO,
               {"cannot open", "missing.drc", "No such file or directory"});
  write_bytes(tmp_path("empty.drc"), "");
  expect_error([] { io::read_draco(tmp_path("empty.drc"), {}); }, ASM_E_FORMAT,
               {"empty.drc", "empty file"});
  write_bytes(tmp_path("cut.drc"), std::string(b.begin(), b.begin() + 40));
  expect_error([] { io::read_draco(tmp_path("cut.drc"), {}); }, ASM_E_FORMAT,
               {"cut.drc:", "invalid Draco data"});
  expect_error([] { io::write_draco(tmp_path("no/dir/x.drc"), octahedron(), {}); },
               ASM_E_IO, {"cannot open", "x.drc", "for writing"});
}

TEST(IoDraco, ManyVerticesEncodeAndDecodeQuickly) {
  const MeshData m = field_sphere(0, 0, 0);
  MeshData big = uv_sphere(200, 400);  // 79,602 vertices
  big.fields.push_back({"s", 1, 0, std::vector<double>(big.vertex_count(), 1.5)});
  const auto t0 = std::chrono::steady_clock::now();
  const MeshData exact = decode(encode(big, 0));
  const MeshData packed = decode(encode(big, 16));
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  expect_identical(big, exact);
  EXPECT_EQ(packed.tri, canonical(big.tri));
  EXPECT_LT(s, 3.0);
  (void)m;
}
