// cpp.restructure_hostile_test: asm_restructure on meshes that asm_mesh_create
// accepts but that once broke its contract (issue #6, fuzz_restructure; the
// harness inputs are tests/data/fuzz-regressions/fuzz_restructure/*.bin and
// docs/reliability.md, "Fuzzing", tells each story). Each mesh is read from
// its exact OFF dump (no fuzz build needed) and restructured with the
// harness's parameters, and with other pass caps; the contract is:
//   - ASM_OK or ASM_E_NOT_CONVERGED with a valid output: finite coordinates,
//     asm_mesh_create accepts its arrays again, every surface encloses a
//     positive volume within a sane factor of the input's, and no triangle
//     faces against the surface normal at its corners (the output's own
//     fits, as the next call would compute them);
//   - or a failure status with a message and the mesh bit for bit unchanged.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "asmesh/asmesh.h"
#include "core/mesh_data.hpp"
#include "core/surface_mesh.hpp"
#include "geometry/vertex_geometry.hpp"

namespace {

const std::string kDir = std::string(ASMESH_TEST_DATA) + "/fuzz-regressions/restructure_meshes";

struct Case {
  const char* name;  // NAME_input.off in kDir (the .bin is NAME.bin)
  int passes;
  double alpha, gap, epsilon, step, max_length;
  // Expected at the harness's parameters: true, the input restructures
  // (ASM_OK or ASM_E_NOT_CONVERGED with a valid mesh); false, the
  // restructuring is refused by its final check (ASM_E_INVALID_MESH,
  // "restructuring this mesh failed: ..., the mesh is unchanged").
  bool restructures;
  int features = 0;  // ASM_PARAM_FEATURES
};

// The parameters the harness decoded from each .bin (params_from() in
// tests/fuzz/fuzz_restructure.cpp; max_vertices 3000, max_threads 1). None
// of the first six inputs resolves its own surface: 8 to 68 of their
// triangles face against the local fits at their corners (kappa * edge
// 5-22), so the fits describe no surface a restructured mesh could follow;
// they are refused.
const Case kCases[] = {
    {"segfault_star162", 4, 1.0, 2.25, 0.05, 0.1, 0.0, false},
    {"nan_output", 3, 0.6015686274509804, 0.0, 0.2, 0.1, 0.0, false},
    {"diverges_star42", 3, 0.5011764705882353, 2.0625, 0.05, 0.1, 2.3, false},
    {"inverted_output", 3, 0.6015686274509804, 0.0, 0.2, 0.1, 0.0, false},
    {"inverted_output_2", 3, 0.2, 0.0, 0.2, 0.1, 0.0, false},
    {"inverted_output_3", 2, 0.23137254901960785, 0.0, 0.05, 0.25, 0.925, false},
    // Two intersecting spheres (42 nodes each), gap length scale on: the
    // nodes crowded towards the intersection, leaving edges across the
    // body (volume 3.7 -> 1.0 with every node on its sphere, no fold).
    {"collapsed_two_spheres", 3, 0.60156862745098039, 0.0625, 0.05, 0.25, 4.175, false},
    // A perturbed icosahedron whose output after two passes has a pleat (a
    // triangle standing more than 78 degrees off the surface): refused. The
    // harness decoded a cap of 1, which ran two passes until MAX_PASSES = 1
    // came to mean one pass (then it restructures, not converged). The
    // finding was replayed at its two passes until the relaxation's targets
    // began to lag its steps within a call (2026-12-23, session 10): on that
    // trajectory the pleat forms at 4, 6, 10 and 20 passes, and 1, 2, 3, 5
    // and 8 passes end valid and unconverged (OtherPassCaps checks the
    // contract at each): it is replayed at 4.
    {"pleat_icosahedron", 4, 0.2, 3.9375, 0.05, 0.25, 0.0, false},
    // A perturbed icosahedron restructured (not converged) to a valid mesh
    // on which the own fit at two nodes did not converge and points away
    // from its triangles (an oracle that trusted one corner's fit failed).
    {"unconverged_fit_icosahedron", 2, 0.40078431372549023, 0.0, 0.2, 0.1, 0.0, true},
    // A perturbed icosahedron whose output after three passes has a
    // triangle facing against its corners' stars, though within 78 degrees
    // of the (blended) surface normals there: refused.
    {"folded_icosahedron", 3, 0.2, 0.0, 0.2, 0.25, 0.0, false},
    // A perturbed star of 12 nodes with ASM_PARAM_FEATURES: 9 of them
    // unresolved, so every node was kept and the input came back unchanged
    // as ASM_OK, a triangle facing against the fits at its three corners.
    // More than half a surface unresolved is refused now (remesh/features.hpp).
    {"kept_star12", 4, 1.0, 3.9375, 0.05, 0.25, 4.175, false, 1},
    // Two 12-node spheres at one pass with the gap length scale: returned
    // ASM_E_NOT_CONVERGED with a triangle facing against the output's own
    // fits at all three corners (the final check tested the input's fits
    // only). An unconverged result is now checked against its own fits; the
    // offending round is refused and the round before it stands.
    {"two_spheres12_folded", 1, 0.21568627450980393, 0.375, 0.05, 0.1, 0.0, true},
};

struct Arrays {
  std::vector<double> xyz;
  std::vector<int32_t> tri;
  std::vector<int32_t> surface;
};

Arrays arrays_of(const asm_mesh* m) {
  Arrays a;
  size_t nv = 0, nt = 0;
  EXPECT_EQ(asm_mesh_vertex_count(&nv, m), ASM_OK);
  EXPECT_EQ(asm_mesh_triangle_count(&nt, m), ASM_OK);
  a.xyz.resize(3 * nv);
  a.tri.resize(3 * nt);
  a.surface.resize(nv);
  EXPECT_EQ(asm_mesh_get_vertices(a.xyz.data(), nv, m), ASM_OK);
  EXPECT_EQ(asm_mesh_get_triangles(a.tri.data(), nt, m), ASM_OK);
  EXPECT_EQ(asm_mesh_get_surface_ids(a.surface.data(), nv, m), ASM_OK);
  return a;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

std::vector<double> volumes(const asm_mesh* m) {
  size_t ns = 0;
  EXPECT_EQ(asm_mesh_surface_count(&ns, m), ASM_OK);
  std::vector<double> v(ns, 0.0);
  for (size_t s = 0; s < ns; ++s)
    EXPECT_EQ(asm_mesh_volume(&v[s], m, static_cast<int32_t>(s)), ASM_OK);
  return v;
}

// Folded triangles: facing against the sum of their corners' area-weighted
// normals, or against the output's own fitted normal at all three corners
// (where the fit is usable; the area-weighted normal elsewhere). The own fit
// at one corner alone is no reference: on a coarse unconverged output a fit
// that did not converge can point anywhere. (As the harness's oracle.)
long inverted_triangles(const Arrays& a) {
  asmesh::MeshData d;
  d.xyz = a.xyz;
  d.tri = a.tri;
  const asmesh::SurfaceMesh m = asmesh::SurfaceMesh::from_data(std::move(d), 100000000);
  const asmesh::VertexGeometry g = asmesh::compute_vertex_geometry(m);
  std::vector<asmesh::Vec3> normal(static_cast<std::size_t>(m.vertex_slots())), area(normal.size());
  for (asmesh::index_t v = 0; v < m.vertex_slots(); ++v) {
    const asmesh::FitStatus s = g.status[v];
    area[v] = asmesh::area_weighted_normal(m, v).normalized();
    normal[v] = (s == asmesh::FitStatus::kOk || s == asmesh::FitStatus::kNotConverged) ? g.normal[v]
                                                                                       : area[v];
  }
  long bad = 0;
  for (asmesh::index_t f = 0; f < m.face_slots(); ++f) {
    const asmesh::Vec3 n = m.face_area_vector(f);
    asmesh::Vec3 sum = asmesh::Vec3::Zero();
    int against = 0;
    for (int k = 0; k < 3; ++k) {
      against += !(n.dot(normal[m.corner(f, k)]) > 0);
      sum += area[m.corner(f, k)];
    }
    if (against == 3 || !(n.dot(sum) > 0)) ++bad;
  }
  return bad;
}

struct Outcome {
  asm_status status = ASM_OK;
  std::string message;
  size_t nodes_out = 0;
  double volume_in = 0, volume_out = 0;
};

// One call; checks the contract and returns what happened.
Outcome check_contract(const Case& c, int passes, double gap) {
  Outcome o;
  const std::string path = kDir + "/" + c.name + "_input.off";
  asm_mesh* m = nullptr;
  EXPECT_EQ(asm_mesh_read(&m, path.c_str(), ASM_FORMAT_OFF, nullptr), ASM_OK)
      << path << ": " << asm_last_error();
  if (!m) return o;
  asm_params* p = nullptr;
  EXPECT_EQ(asm_params_create(&p), ASM_OK);
  EXPECT_EQ(asm_params_set_int(p, ASM_PARAM_MAX_PASSES, passes), ASM_OK);
  EXPECT_EQ(asm_params_set_int(p, ASM_PARAM_MAX_VERTICES, 3000), ASM_OK);
  EXPECT_EQ(asm_params_set_int(p, ASM_PARAM_MAX_THREADS, 1), ASM_OK);
  EXPECT_EQ(asm_params_set_double(p, ASM_PARAM_ALPHA, c.alpha), ASM_OK);
  EXPECT_EQ(asm_params_set_double(p, ASM_PARAM_GAP_COEFFICIENT, gap), ASM_OK);
  EXPECT_EQ(asm_params_set_double(p, ASM_PARAM_EPSILON, c.epsilon), ASM_OK);
  EXPECT_EQ(asm_params_set_double(p, ASM_PARAM_RELAX_STEP, c.step), ASM_OK);
  EXPECT_EQ(asm_params_set_double(p, ASM_PARAM_MAX_LENGTH, c.max_length), ASM_OK);
  EXPECT_EQ(asm_params_set_int(p, ASM_PARAM_FEATURES, c.features), ASM_OK);

  const Arrays before = arrays_of(m);
  const std::vector<double> vin = volumes(m);
  for (double v : vin) o.volume_in += v;
  asm_restructure_report report;
  std::memset(&report, 0, sizeof report);
  report.struct_size = sizeof report;
  o.status = asm_restructure(m, p, &report);
  o.message = o.status == ASM_OK ? "" : asm_last_error();
  const Arrays after = arrays_of(m);
  o.nodes_out = after.xyz.size() / 3;
  if (o.status == ASM_OK || o.status == ASM_E_NOT_CONVERGED) {
    for (double x : after.xyz) {
      EXPECT_TRUE(std::isfinite(x)) << "non-finite coordinate in the output";
      if (!std::isfinite(x)) break;
    }
    asm_mesh* again = nullptr;
    const asm_status st = asm_mesh_create(&again, after.xyz.data(), after.xyz.size() / 3,
                                          after.tri.data(), after.tri.size() / 3);
    EXPECT_EQ(st, ASM_OK) << "asm_mesh_create refuses the output: " << asm_last_error();
    if (st == ASM_OK) {
      asm_mesh_destroy(again);
      EXPECT_EQ(inverted_triangles(after), 0) << "triangles facing against the surface";
    }
    const std::vector<double> vout = volumes(m);
    EXPECT_EQ(vout.size(), vin.size());
    for (double v : vout) {
      EXPECT_GT(v, 0) << "a surface of the output is inside out";
      o.volume_out += v;
    }
    // The nodes stay on the input's smooth surface: the volume can change
    // by the chordal error of a coarse input, not by orders of magnitude.
    EXPECT_GT(o.volume_out, 0.25 * o.volume_in);
    EXPECT_LT(o.volume_out, 4.0 * o.volume_in);
    EXPECT_EQ(report.nodes_out, static_cast<int64_t>(o.nodes_out));
    EXPECT_EQ(report.converged == 1, o.status == ASM_OK);
    if (o.status == ASM_E_NOT_CONVERGED) {
      EXPECT_FALSE(o.message.empty());
    }
  } else {
    EXPECT_TRUE(o.status == ASM_E_INVALID_MESH || o.status == ASM_E_LIMIT)
        << asm_status_string(o.status) << ": " << o.message;
    EXPECT_FALSE(o.message.empty());
    EXPECT_TRUE(same_bits(before.xyz, after.xyz) && before.tri == after.tri &&
                before.surface == after.surface)
        << "a failed restructure changed the mesh";
  }
  asm_params_destroy(p);
  asm_mesh_destroy(m);
  return o;
}

std::string describe(const Outcome& o) {
  return std::string(asm_status_string(o.status)) + " (" + o.message + "), " +
         std::to_string(o.nodes_out) + " nodes, volume " + std::to_string(o.volume_in) + " -> " +
         std::to_string(o.volume_out);
}

class RestructureHostile : public ::testing::TestWithParam<Case> {};

TEST_P(RestructureHostile, HarnessParameters) {
  const Case& c = GetParam();
  const Outcome o = check_contract(c, c.passes, c.gap);
  if (c.restructures) {
    EXPECT_TRUE(o.status == ASM_OK || o.status == ASM_E_NOT_CONVERGED) << describe(o);
  } else {
    EXPECT_EQ(o.status, ASM_E_INVALID_MESH) << describe(o);
    EXPECT_NE(o.message.find("restructuring this mesh failed: "), std::string::npos) << o.message;
    EXPECT_NE(o.message.find("the mesh is unchanged"), std::string::npos) << o.message;
  }
  RecordProperty("outcome", describe(o));
}

// The outcome of a given input moves with the pass cap (the README of the
// findings: one showed only at 10 passes): every cap keeps the contract.
TEST_P(RestructureHostile, OtherPassCaps) {
  const Case& c = GetParam();
  for (int passes : {1, 2, 4, 6, 10}) {
    SCOPED_TRACE("max_passes " + std::to_string(passes));
    check_contract(c, passes, c.gap);
  }
}

TEST_P(RestructureHostile, OtherGapCoefficients) {
  const Case& c = GetParam();
  for (double gap : {0.0, 2.25}) {
    SCOPED_TRACE("gap_coefficient " + std::to_string(gap));
    check_contract(c, c.passes, gap);
  }
}

// An input too coarse for its own curvature (the 1:1:4 ellipsoid from the
// 42-node sphere: edges up to 4x its fitted radii of curvature) folds and
// is refused; the message says why and names an input node, and the mesh
// is unchanged.
TEST(RestructureHostile, TooCoarseInputIsRefusedWithTheReason) {
  asm_mesh* m = nullptr;
  ASSERT_EQ(asm_mesh_create_ellipsoid(&m, 1, 1.0, 1.0, 4.0, nullptr), ASM_OK);
  const Arrays before = arrays_of(m);
  asm_params* p = nullptr;
  ASSERT_EQ(asm_params_create(&p), ASM_OK);
  EXPECT_EQ(asm_params_set_double(p, ASM_PARAM_ALPHA, 0.2), ASM_OK);
  EXPECT_EQ(asm_params_set_int(p, ASM_PARAM_MAX_PASSES, 10), ASM_OK);
  EXPECT_EQ(asm_params_set_int(p, ASM_PARAM_MAX_THREADS, 1), ASM_OK);
  EXPECT_EQ(asm_restructure(m, p, nullptr), ASM_E_INVALID_MESH);
  const std::string msg = asm_last_error();
  EXPECT_NE(msg.find("does not resolve its own surface"), std::string::npos) << msg;
  EXPECT_NE(msg.find("longer than their fitted radius of curvature"), std::string::npos) << msg;
  EXPECT_NE(msg.find("at input node "), std::string::npos) << msg;
  const Arrays after = arrays_of(m);
  EXPECT_TRUE(same_bits(before.xyz, after.xyz));
  EXPECT_EQ(before.tri, after.tri);
  asm_params_destroy(p);
  asm_mesh_destroy(m);
}

// The final check refuses only what breaks the contract: coarse but sound
// inputs (the icosahedron, a level-1 sphere, a mildly bumpy star, two
// spheres) still restructure at the harness's parameter ranges.
TEST(RestructureHostile, SoundCoarseInputsStillRestructure) {
  struct Shape {
    const char* what;
    asm_mesh* (*make)();
  };
  static const Shape shapes[] = {
      {"icosahedron",
       [] {
         asm_mesh* m = nullptr;
         EXPECT_EQ(asm_mesh_create_sphere(&m, 0, 1.0, nullptr), ASM_OK);
         return m;
       }},
      {"sphere level 1",
       [] {
         asm_mesh* m = nullptr;
         EXPECT_EQ(asm_mesh_create_sphere(&m, 1, 1.0, nullptr), ASM_OK);
         return m;
       }},
      {"star level 2",
       [] {
         asm_mesh* m = nullptr;
         EXPECT_EQ(asm_mesh_create_star(
                       &m, 2,
                       [](double* r, const double* d, size_t n, void*) {
                         for (size_t i = 0; i < n; ++i) r[i] = 1.0 + 0.1 * std::sin(3.0 * d[3 * i]);
                         return 0;
                       },
                       nullptr, nullptr),
                   ASM_OK);
         return m;
       }},
      {"two spheres",
       [] {
         asm_mesh *a = nullptr, *b = nullptr, *m = nullptr;
         const double c[3] = {2.5, 0.0, 0.0};
         EXPECT_EQ(asm_mesh_create_sphere(&a, 1, 1.0, nullptr), ASM_OK);
         EXPECT_EQ(asm_mesh_create_sphere(&b, 1, 0.8, c), ASM_OK);
         EXPECT_EQ(asm_mesh_merge(&m, a, b), ASM_OK);
         asm_mesh_destroy(a);
         asm_mesh_destroy(b);
         return m;
       }},
  };
  for (const Shape& sh : shapes)
    for (double alpha : {0.2, 0.6, 1.0})
      for (int passes : {2, 20}) {
        SCOPED_TRACE(std::string(sh.what) + ", alpha " + std::to_string(alpha) + ", passes " +
                     std::to_string(passes));
        asm_mesh* m = sh.make();
        ASSERT_NE(m, nullptr);
        asm_params* p = nullptr;
        ASSERT_EQ(asm_params_create(&p), ASM_OK);
        EXPECT_EQ(asm_params_set_int(p, ASM_PARAM_MAX_PASSES, passes), ASM_OK);
        EXPECT_EQ(asm_params_set_int(p, ASM_PARAM_MAX_VERTICES, 3000), ASM_OK);
        EXPECT_EQ(asm_params_set_int(p, ASM_PARAM_MAX_THREADS, 1), ASM_OK);
        EXPECT_EQ(asm_params_set_double(p, ASM_PARAM_ALPHA, alpha), ASM_OK);
        const asm_status st = asm_restructure(m, p, nullptr);
        EXPECT_TRUE(st == ASM_OK || st == ASM_E_NOT_CONVERGED)
            << asm_status_string(st) << ": " << asm_last_error();
        const Arrays a = arrays_of(m);
        EXPECT_EQ(inverted_triangles(a), 0);
        for (double v : volumes(m)) EXPECT_GT(v, 0);
        asm_params_destroy(p);
        asm_mesh_destroy(m);
      }
}

INSTANTIATE_TEST_SUITE_P(FuzzFindings, RestructureHostile, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<Case>& info) {
                           return std::string(info.param.name);
                         });

}  // namespace
