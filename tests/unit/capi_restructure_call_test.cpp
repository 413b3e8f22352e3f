// The C layer's restructuring bridge (src/capi/restructure_call.hpp): the
// warm-start velocity carried through the node changes and restored on every
// error path, the user length scales from callbacks, the C report struct.
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "capi/restructure_call.hpp"
#include "core/error.hpp"
#include "core/generators.hpp"

namespace asmesh {
namespace {

Params params(double alpha) {
  Params p;
  p.set(ASM_PARAM_ALPHA, alpha, ASM_PARAM_TYPE_DOUBLE);
  p.set(ASM_PARAM_MAX_THREADS, 1, ASM_PARAM_TYPE_INT);
  return p;
}

// A linear velocity field u = G x, G = diag(1, 2, -1) plus a shear.
Eigen::Matrix3d gradient() {
  Eigen::Matrix3d g;
  g << 1, 0.5, 0, 0, 2, 0, 0, 0, -1;
  return g;
}
Vec3 linear_u(const Vec3& x) { return gradient() * x; }

// What barycentric interpolation on the frozen input costs a linear field
// at nodes on the unit sphere: a node is interpolated at its projection onto
// the plane of a frozen triangle, at most 1 - d below it (d the plane's
// distance from the centre), so |error| <= ||G||_2 max(1 - d).
double interpolation_bound(const SurfaceMesh& input) {
  double depth = 0;
  for (index_t f = 0; f < input.face_slots(); ++f) {
    const Vec3 n = input.face_area_vector(f).normalized();
    depth = std::max(depth, 1.0 - n.dot(input.position(input.corner(f, 0))));
  }
  const double norm = Eigen::JacobiSVD<Eigen::Matrix3d>(gradient()).singularValues()(0);
  return norm * depth;
}

void set_linear_warm_velocity(asm_mesh& m) {
  m.warm_velocity.resize(3 * static_cast<std::size_t>(m.mesh.vertex_slots()));
  for (index_t v = 0; v < m.mesh.vertex_slots(); ++v) {
    const Vec3 u = linear_u(m.mesh.position(v));
    for (int c = 0; c < 3; ++c) m.warm_velocity[3 * static_cast<std::size_t>(v) + c] = u[c];
  }
}

// Largest |u_warm - G x| over the nodes.
double linear_error(const asm_mesh& m) {
  double worst = 0;
  for (index_t v = 0; v < m.mesh.vertex_slots(); ++v) {
    const Vec3 u = linear_u(m.mesh.position(v));
    for (int c = 0; c < 3; ++c)
      worst =
          std::max(worst, std::abs(m.warm_velocity[3 * static_cast<std::size_t>(v) + c] - u[c]));
  }
  return worst;
}

int failing_callback(double*, const asm_mesh*, const double*, const double*, const double*, size_t,
                     void*) {
  return 5;
}

int half_callback(double* out, const asm_mesh*, const double* xyz, const double*, const double*,
                  size_t n, void*) {
  for (size_t i = 0; i < n; ++i)
    if (xyz[3 * i + 2] > 0) out[i] = 0.25;
  return 0;
}

TEST(CapiRestructureCall, WarmVelocityFollowsTheNewNodes) {
  asm_mesh m(make_sphere(3, 1.0, Vec3::Zero()));
  const double bound = interpolation_bound(m.mesh);
  set_linear_warm_velocity(m);
  const RestructureReport r = capi::restructure_mesh(m, params(0.2), nullptr);
  EXPECT_TRUE(r.converged);
  ASSERT_NE(m.mesh.vertex_count(), 642);
  ASSERT_EQ(m.warm_velocity.size(), 3 * static_cast<std::size_t>(m.mesh.vertex_slots()));
  EXPECT_LT(linear_error(m), bound) << "bound " << bound;
  EXPECT_TRUE(m.mesh.fields().empty());  // the temporary field is gone
}

TEST(CapiRestructureCall, StaleWarmVelocityIsCleared) {
  asm_mesh m(make_sphere(2, 1.0, Vec3::Zero()));
  m.warm_velocity.assign(12, 1.0);  // not 3 per vertex
  capi::restructure_mesh(m, params(0.3), nullptr);
  EXPECT_TRUE(m.warm_velocity.empty());
  EXPECT_TRUE(m.mesh.fields().empty());
}

TEST(CapiRestructureCall, ErrorsLeaveWarmVelocityAndFieldsAsTheyWere) {
  asm_mesh m(make_sphere(2, 1.0, Vec3::Zero()));
  m.mesh.fields().push_back(FieldData{"f", 1, 0, std::vector<double>(162, 3.0)});
  set_linear_warm_velocity(m);
  const std::vector<double> warm = m.warm_velocity;
  const std::vector<Vec3> pos = m.mesh.positions();
  // A callback failure happens before the temporary field exists ...
  m.length_scales.push_back({failing_callback, nullptr});
  try {
    capi::restructure_mesh(m, params(0.2), nullptr);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), ASM_E_CALLBACK);
    EXPECT_NE(std::string(e.what()).find("length-scale callback 0 returned 5"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(m.warm_velocity, warm);
  m.length_scales.clear();
  // ... the node cap after it: the field is removed and the values restored.
  Params p = params(0.01);
  p.set(ASM_PARAM_MAX_VERTICES, 1000, ASM_PARAM_TYPE_INT);
  try {
    capi::restructure_mesh(m, p, nullptr);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), ASM_E_LIMIT) << e.what();
  }
  EXPECT_EQ(m.warm_velocity, warm);
  ASSERT_EQ(m.mesh.fields().size(), 1u);
  EXPECT_EQ(m.mesh.fields()[0].name, "f");
  EXPECT_EQ(m.mesh.positions(), pos);
}

TEST(CapiRestructureCall, NotConvergedCarriesWarmVelocityToo) {
  asm_mesh m(make_sphere(2, 1.0, Vec3::Zero()));
  const double bound = interpolation_bound(m.mesh);
  set_linear_warm_velocity(m);
  Params p = params(0.2);
  p.set(ASM_PARAM_MAX_PASSES, 1, ASM_PARAM_TYPE_INT);
  RestructureReport on_failure;
  try {
    capi::restructure_mesh(m, p, &on_failure);
    FAIL() << "converged in one pass";
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), ASM_E_NOT_CONVERGED) << e.what();
  }
  EXPECT_EQ(on_failure.nodes_out, m.mesh.vertex_count());
  ASSERT_EQ(m.warm_velocity.size(), 3 * static_cast<std::size_t>(m.mesh.vertex_slots()));
  EXPECT_LT(linear_error(m), bound) << "bound " << bound;
  EXPECT_TRUE(m.mesh.fields().empty());
}

TEST(CapiRestructureCall, UserLengthScalesAreTheMinimumOverCallbacks) {
  asm_mesh m(make_sphere(2, 1.0, Vec3::Zero()));
  EXPECT_TRUE(capi::user_length_scales(m).empty());  // no callback: none
  m.length_scales.push_back({half_callback, nullptr});
  m.length_scales.push_back({half_callback, nullptr});
  const std::vector<double> L = capi::user_length_scales(m);
  ASSERT_EQ(L.size(), 162u);
  for (index_t v = 0; v < 162; ++v) {
    if (m.mesh.position(v).z() > 0)
      EXPECT_EQ(L[v], 0.25);
    else
      EXPECT_EQ(L[v], std::numeric_limits<double>::infinity());
  }
}

TEST(CapiRestructureCall, ReportStructSize) {
  RestructureReport r;
  r.nodes_in = 10;
  r.nodes_out = 12;
  r.added = 3;
  r.removed = 1;
  r.target_nodes = 1;
  r.target_nodes_out = 11.5;
  r.max_rel_deviation = 0.25;
  asm_restructure_report out;
  std::memset(&out, 0, sizeof out);
  out.struct_size = sizeof out;
  capi::fill_restructure_report(&out, r);
  EXPECT_EQ(out.nodes_added, 3);
  EXPECT_EQ(out.nodes_removed, 1);
  EXPECT_EQ(out.target_nodes, 11.5);  // on the output (target_nodes_out)
  EXPECT_EQ(out.max_tension, 0.25);   // max |l / l0 - 1|
  EXPECT_EQ(out.struct_size, sizeof out);
  // Repair removals (Nc = 3, 4 at the input) are the count difference the
  // passes leave unexplained: 10 + 3 - 1 - 11 = 1 more removal.
  r.nodes_out = 11;
  r.repairs = 3;
  capi::fill_restructure_report(&out, r);
  EXPECT_EQ(out.nodes_removed, 2);
  EXPECT_EQ(out.flips, 2);  // the other two repair operations were flips
  for (std::size_t bad : {std::size_t{0}, sizeof(std::size_t) - 1, capi::kMaxReportSize + 1}) {
    out.struct_size = bad;
    EXPECT_THROW(capi::fill_restructure_report(&out, r), Error);
  }
}

}  // namespace
}  // namespace asmesh
