// libFuzzer harness: asm_mesh_create on arrays decoded from the input, then
// asm_restructure of whatever was accepted (small pass and node caps, so
// that one run stays fast).
//
// Input: byte 0 picks how the mesh is made, bytes 1..4 the parameters, the
// rest feeds the chosen construction:
//   0: raw arrays: a vertex count, int16 coordinates (scaled), triangle
//      indices (mostly refused by create; exercises its validation);
//   1: an icosphere (level 0 or 1) or octahedron with every node moved by a
//      fuzzed amount, some moved almost onto another node or edge midpoint
//      (near-degenerate triangles, folds, inverted parts);
//   2: two spheres merged into one mesh, apart, touching or intersecting;
//   3: a star-shaped surface r(d) = 1 + sum of fuzzed bumps.
// Oracles: create/restructure fail only with the documented statuses and a
// proper message, leave the mesh bit for bit unchanged on failure, and a
// restructured mesh is valid (see fuzz_common.hpp), within the node cap,
// agrees with its report, keeps its volume within a factor 4 of the
// input's and has no folded triangle (check_restructured_shape).
#include "fuzz_common.hpp"

namespace {

struct Input {
  const uint8_t* p;
  size_t n;
  size_t i = 0;
  bool empty() const { return i >= n; }
  uint8_t u8() { return i < n ? p[i++] : 0; }
  int16_t i16() { return static_cast<int16_t>(static_cast<uint16_t>(u8() | (u8() << 8))); }
  double unit() { return static_cast<double>(i16()) / 32768.0; }  // [-1, 1)
};

const double kOctaXyz[18] = {1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1};
const int32_t kOctaTri[24] = {0, 2, 4, 1, 4, 2, 0, 4, 3, 1, 3, 4,
                              0, 5, 2, 1, 2, 5, 0, 3, 5, 1, 5, 3};

asm_mesh* from_raw(Input& in) {
  const size_t nv = 4 + in.u8() % 29;
  const size_t nt = 4 + in.u8() % 61;
  const double scale = std::ldexp(1.0, static_cast<int>(in.u8() % 64) - 32);
  std::vector<double> xyz(3 * nv);
  for (double& x : xyz) x = in.unit() * scale;
  std::vector<int32_t> tri(3 * nt);
  for (int32_t& t : tri) t = static_cast<int32_t>(in.u8() % nv);
  const std::vector<double> xyz0 = xyz;
  const std::vector<int32_t> tri0 = tri;
  asm_mesh* m = reinterpret_cast<asm_mesh*>(&xyz);  // must be reset
  const asm_status st = asm_mesh_create(&m, xyz.data(), nv, tri.data(), nt);
  if (!fuzz::same_bits(xyz, xyz0) || tri != tri0) fuzz::fuzz_fail("create changed its input");
  if (st != ASM_OK) {
    if (m != nullptr) fuzz::fuzz_fail("a failed create returned a handle", st);
    fuzz::check_status(st, {ASM_E_INVALID_MESH});
    fuzz::check_message(st);
    return nullptr;
  }
  return m;
}

// Arrays moved by the input and created again; nullptr if create refuses.
asm_mesh* perturbed(Input& in) {
  const uint8_t kind = in.u8() % 3;
  fuzz::Arrays a;
  if (kind == 2) {
    a.xyz.assign(kOctaXyz, kOctaXyz + 18);
    a.tri.assign(kOctaTri, kOctaTri + 24);
  } else {
    asm_mesh* s = nullptr;
    if (asm_mesh_create_sphere(&s, kind, 1.0, nullptr) != ASM_OK) fuzz::fuzz_fail("sphere");
    a = fuzz::arrays_of(s);
    asm_mesh_destroy(s);
  }
  const size_t nv = a.xyz.size() / 3;
  const double amplitude = std::ldexp(1.0, -static_cast<int>(in.u8() % 40));
  for (double& x : a.xyz) x += amplitude * in.unit();
  // Pull a few nodes almost onto another node or an edge midpoint: the gap
  // left is 2^-e of the distance, down to 2^-60 (angles of 1e-18 rad).
  const int pulls = in.u8() % 6;
  for (int k = 0; k < pulls && !in.empty(); ++k) {
    const size_t v = in.u8() % nv, w = in.u8() % nv, u = in.u8() % nv;
    const double keep = std::ldexp(1.0, -static_cast<int>(in.u8() % 61));
    for (int c = 0; c < 3; ++c) {
      const double target = 0.5 * (a.xyz[3 * w + c] + a.xyz[3 * u + c]);
      a.xyz[3 * v + c] = target + keep * (a.xyz[3 * v + c] - target);
    }
  }
  asm_mesh* m = nullptr;
  const asm_status st = asm_mesh_create(&m, a.xyz.data(), nv, a.tri.data(), a.tri.size() / 3);
  if (st != ASM_OK) {
    fuzz::check_status(st, {ASM_E_INVALID_MESH});
    fuzz::check_message(st);
    return nullptr;
  }
  return m;
}

asm_mesh* two_spheres(Input& in) {
  const int32_t la = in.u8() % 2, lb = in.u8() % 2;
  const double rb = 0.25 + 2.0 * (0.5 + 0.5 * in.unit());
  // Centre distance around ra + rb = touching: from deep overlap to apart.
  const double d = (1.0 + rb) * (1.0 + 0.5 * in.unit());
  const double dir[3] = {in.unit(), in.unit(), in.unit()};
  const double len = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
  const double c[3] = {len > 1e-3 ? d * dir[0] / len : d, len > 1e-3 ? d * dir[1] / len : 0.0,
                       len > 1e-3 ? d * dir[2] / len : 0.0};
  asm_mesh *a = nullptr, *b = nullptr, *m = nullptr;
  if (asm_mesh_create_sphere(&a, la, 1.0, nullptr) != ASM_OK ||
      asm_mesh_create_sphere(&b, lb, rb, c) != ASM_OK)
    fuzz::fuzz_fail("sphere");
  const asm_status st = asm_mesh_merge(&m, a, b);
  asm_mesh_destroy(a);
  asm_mesh_destroy(b);
  if (st != ASM_OK) fuzz::fuzz_fail("merging two valid spheres failed", st);
  return m;
}

struct Bumps {
  double amp[4];
  double k[4][3];
};

int bump_radius(double* out_r, const double* dirs, size_t n, void* user) {
  const Bumps& b = *static_cast<const Bumps*>(user);
  for (size_t i = 0; i < n; ++i) {
    double r = 1.0;
    for (int j = 0; j < 4; ++j)
      r += b.amp[j] * std::sin(b.k[j][0] * dirs[3 * i] + b.k[j][1] * dirs[3 * i + 1] +
                               b.k[j][2] * dirs[3 * i + 2]);
    out_r[i] = r;
  }
  return 0;
}

asm_mesh* star(Input& in) {
  const int32_t level = in.u8() % 3;
  Bumps b{};
  for (int j = 0; j < 4; ++j) {
    b.amp[j] = 0.24 * in.unit();  // r stays >= 0.04
    for (int c = 0; c < 3; ++c) b.k[j][c] = 8.0 * in.unit();
  }
  asm_mesh* m = nullptr;
  const asm_status st = asm_mesh_create_star(&m, level, bump_radius, nullptr, &b);
  if (st != ASM_OK) {
    // A star surface with positive radii can still fold where r changes
    // fast: create refuses it like any other bad mesh.
    fuzz::check_status(st, {ASM_E_INVALID_MESH});
    fuzz::check_message(st);
    return nullptr;
  }
  return m;
}

constexpr int64_t kMaxVertices = 3000;

double total_volume(const asm_mesh* m) {
  double v = 0;
  if (asm_mesh_volume(&v, m, ASM_ALL_SURFACES) != ASM_OK) fuzz::fuzz_fail("volume of a valid mesh");
  return v;
}

// A restructured mesh stays on the input's surface, facing the same way:
// its volume within a factor 4 of the input's (only a coarse input's chordal
// error may change it), and no folded triangle: none facing against the sum
// of its corners' area-weighted normals, nor against the output's own fitted
// normal at all three corners. (The own fit at one corner is no reference
// alone: on a coarse unconverged output a fit that did not converge can
// point anywhere.)
void check_restructured_shape(const asm_mesh* m, double volume_in, const asm_params* params) {
  const double v = total_volume(m);
  if (!(v <= 4.0 * volume_in) || !(4.0 * v >= volume_in))
    fuzz::fuzz_fail("the restructured volume is far from the input's");
  const fuzz::Arrays a = fuzz::arrays_of(m);
  const size_t nv = a.xyz.size() / 3, nt = a.tri.size() / 3;
  std::vector<double> n(3 * nv), area(3 * nv, 0.0), f(3 * nt);
  if (asm_mesh_geometry(n.data(), n.size(), m, params, ASM_GEOMETRY_NORMALS) != ASM_OK)
    fuzz::fuzz_fail("normals of a restructured mesh");
  for (size_t t = 0; t < nt; ++t) {
    const double* p[3];
    for (int k = 0; k < 3; ++k) p[k] = &a.xyz[3 * static_cast<size_t>(a.tri[3 * t + k])];
    double e1[3], e2[3];
    for (int c = 0; c < 3; ++c) {
      e1[c] = p[1][c] - p[0][c];
      e2[c] = p[2][c] - p[0][c];
    }
    f[3 * t] = e1[1] * e2[2] - e1[2] * e2[1];
    f[3 * t + 1] = e1[2] * e2[0] - e1[0] * e2[2];
    f[3 * t + 2] = e1[0] * e2[1] - e1[1] * e2[0];
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c)
        area[3 * static_cast<size_t>(a.tri[3 * t + k]) + c] += f[3 * t + c];
  }
  for (size_t t = 0; t < nt; ++t) {
    const double* ft = &f[3 * t];
    double sum[3] = {0, 0, 0};
    int against = 0;
    for (int k = 0; k < 3; ++k) {
      const size_t w = static_cast<size_t>(a.tri[3 * t + k]);
      const double* nk = &n[3 * w];
      if (!(ft[0] * nk[0] + ft[1] * nk[1] + ft[2] * nk[2] > 0)) ++against;
      const double len = std::sqrt(area[3 * w] * area[3 * w] + area[3 * w + 1] * area[3 * w + 1] +
                                   area[3 * w + 2] * area[3 * w + 2]);
      for (int c = 0; c < 3; ++c) sum[c] += len > 0 ? area[3 * w + c] / len : 0.0;
    }
    if (against == 3 || !(ft[0] * sum[0] + ft[1] * sum[1] + ft[2] * sum[2] > 0))
      fuzz::fuzz_fail("a restructured triangle faces against the surface (folded)");
  }
}

asm_params* params_from(Input& in) {
  asm_params* p = nullptr;
  const uint8_t b1 = in.u8(), b2 = in.u8(), b3 = in.u8(), b4 = in.u8();
  if (asm_params_create(&p) != ASM_OK) fuzz::fuzz_fail("params");
  const asm_status st[] = {
      asm_params_set_int(p, ASM_PARAM_MAX_PASSES, 1 + b1 % 4),
      asm_params_set_int(p, ASM_PARAM_MAX_VERTICES, kMaxVertices),
      asm_params_set_int(p, ASM_PARAM_MAX_THREADS, 1),
      asm_params_set_double(p, ASM_PARAM_ALPHA, 0.2 + 0.8 * (b2 / 255.0)),
      asm_params_set_double(p, ASM_PARAM_GAP_COEFFICIENT, (b3 & 3) == 0 ? 0.0 : (b3 >> 2) / 16.0),
      asm_params_set_double(p, ASM_PARAM_EPSILON, b4 & 1 ? 0.05 : 0.2),
      asm_params_set_double(p, ASM_PARAM_RELAX_STEP, b4 & 2 ? 0.25 : 0.1),
      asm_params_set_double(p, ASM_PARAM_MAX_LENGTH, b4 & 4 ? 0.3 + (b4 >> 3) / 8.0 : 0.0),
      // (A bit of b1 that MAX_PASSES leaves: inputs found before it keep
      // their decoding where it is clear.)
      asm_params_set_int(p, ASM_PARAM_FEATURES, (b1 >> 2) & 1),
      // (Another free bit of b1: the paper's criterion alone, or the band.)
      asm_params_set_double(p, ASM_PARAM_VALENCE_BAND, (b1 >> 3) & 1 ? 0.0 : 0.25),
  };
  for (asm_status s : st)
    if (s != ASM_OK) fuzz::fuzz_fail("setting a parameter within its bounds failed", s);
  return p;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  Input in{data, size};
  const uint8_t mode = in.u8() % 4;
  asm_params* params = params_from(in);
  asm_mesh* m = nullptr;
  switch (mode) {
    case 0:
      m = from_raw(in);
      break;
    case 1:
      m = perturbed(in);
      break;
    case 2:
      m = two_spheres(in);
      break;
    default:
      m = star(in);
      break;
  }
  static const bool verbose = std::getenv("ASMESH_FUZZ_VERBOSE") != nullptr;
  if (m == nullptr) {
    if (verbose) std::fprintf(stderr, "mode %d: not created: %s\n", mode, asm_last_error());
    asm_params_destroy(params);
    return 0;
  }
  fuzz::check_valid_mesh(m);
  const fuzz::Arrays before = fuzz::arrays_of(m);
  const double volume_in = total_volume(m);
  // ASMESH_FUZZ_DUMP=FILE.off writes the created mesh (for a reproducer
  // that needs no harness).
  if (const char* dump = std::getenv("ASMESH_FUZZ_DUMP"))
    asm_mesh_write(m, dump, ASM_FORMAT_AUTO, nullptr);
  if (verbose) {
    const int32_t keys[] = {
        ASM_PARAM_MAX_PASSES,   ASM_PARAM_ALPHA,       ASM_PARAM_GAP_COEFFICIENT,
        ASM_PARAM_EPSILON,      ASM_PARAM_RELAX_STEP,  ASM_PARAM_MAX_LENGTH,
        ASM_PARAM_MAX_VERTICES, ASM_PARAM_MAX_THREADS, ASM_PARAM_FEATURES,
        ASM_PARAM_VALENCE_BAND};
    std::fprintf(stderr, "params:");
    for (int32_t key : keys) {
      int32_t type = 0;
      asm_param_type(&type, key);
      if (type == ASM_PARAM_TYPE_INT) {
        int64_t v = 0;
        asm_params_get_int(&v, params, key);
        std::fprintf(stderr, " %s=%" PRId64, asm_param_name(key), v);
      } else {
        double v = 0;
        asm_params_get_double(&v, params, key);
        std::fprintf(stderr, " %s=%.17g", asm_param_name(key), v);
      }
    }
    std::fprintf(stderr, "\n");
    double volume = 0;
    asm_mesh_volume(&volume, m, ASM_ALL_SURFACES);
    std::fprintf(stderr, "mode %d: created, %zu nodes, volume %.17g\n", mode, before.xyz.size() / 3,
                 volume);
  }

  asm_restructure_report report;
  std::memset(&report, 0xab, sizeof report);
  report.struct_size = sizeof report;
  const asm_status st = asm_restructure(m, params, &report);
  if (verbose)
    std::fprintf(stderr,
                 "mode %d: restructure %s: nodes %" PRId64 " -> %" PRId64
                 ", %d passes, converged %d, target %.1f, %.3f s%s%s\n",
                 mode, asm_status_string(st), report.nodes_in, report.nodes_out, report.passes,
                 report.converged, report.target_nodes, report.seconds, st ? ": " : "",
                 st ? asm_last_error() : "");
  if (verbose && (st == ASM_OK || st == ASM_E_NOT_CONVERGED)) {
    size_t ns = 0;
    asm_mesh_surface_count(&ns, m);
    for (size_t s = 0; s < ns; ++s) {
      double volume = 0, area = 0;
      asm_mesh_volume(&volume, m, static_cast<int32_t>(s));
      asm_mesh_area(&area, m, static_cast<int32_t>(s));
      std::fprintf(stderr, "  surface %zu: volume %.17g, area %.17g\n", s, volume, area);
    }
  }
  if (st == ASM_OK || st == ASM_E_NOT_CONVERGED) {
    if (st == ASM_E_NOT_CONVERGED) fuzz::check_message(st);
    fuzz::check_valid_mesh(m);
    size_t nv = 0;
    asm_mesh_vertex_count(&nv, m);
    if (nv > static_cast<size_t>(kMaxVertices))
      fuzz::fuzz_fail("restructure exceeded the node cap");
    if (report.nodes_out != static_cast<int64_t>(nv) ||
        report.nodes_in != static_cast<int64_t>(before.xyz.size() / 3))
      fuzz::fuzz_fail("the report's node counts disagree with the mesh");
    if ((st == ASM_OK) != (report.converged == 1))
      fuzz::fuzz_fail("the report's converged flag disagrees with the status", st);
    check_restructured_shape(m, volume_in, params);
  } else {
    fuzz::check_status(st, {ASM_E_INVALID_MESH, ASM_E_LIMIT});
    fuzz::check_message(st);
    const fuzz::Arrays after = fuzz::arrays_of(m);
    if (!fuzz::same_bits(before.xyz, after.xyz) || before.tri != after.tri)
      fuzz::fuzz_fail("a failed restructure changed the mesh", st);
  }
  asm_mesh_destroy(m);
  asm_params_destroy(params);
  return 0;
}
