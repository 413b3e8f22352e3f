// Tests of the time stepping of eq. (15), x' = u (src/evolve/time_step):
// Heun's second order against the exact flow map of a linear flow, the
// normal-velocity option against the exact deformed surface, host callbacks
// (arguments, failure, NaN), the fold check, bad steps, the automatic step
// and the strong guarantee (mesh and warm start unchanged bit for bit).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/generators.hpp"
#include "evolve/time_step.hpp"
#include "evolve/velocity_source.hpp"
#include "test_support.hpp"

using namespace asmesh;
using Eigen::Matrix3d;
using Eigen::Vector3d;
using ::test::expm;

namespace {

// A general (non-normal, compressible) gradient: strain, shear and rotation.
Matrix3d test_gradient() {
  Matrix3d g;
  g << 0.3, 0.8, 0.0,   //
      -0.2, -0.5, 0.3,  //
      0.1, 0.0, 0.4;
  return g;
}

double max_error_to_flow_map(const SurfaceMesh& start, const SurfaceMesh& end,
                             const Matrix3d& map) {
  double e = 0.0;
  for (index_t v = 0; v < start.vertex_slots(); ++v)
    e = std::max(e, (end.position(v) - map * start.position(v)).norm());
  return e;
}

SurfaceMesh run_linear(const SurfaceMesh& m0, const Matrix3d& g, double t_end, int steps,
                       bool normal) {
  SurfaceMesh m = m0;
  LinearVelocity src(g, Vector3d::Zero());
  StepOptions o;
  o.dt = t_end / steps;
  o.normal_velocity = normal;
  for (int s = 0; s < steps; ++s) heun_step(m, src, s * o.dt, o);
  return m;
}

bool same_bits(const SurfaceMesh& a, const SurfaceMesh& b) {
  if (a.vertex_slots() != b.vertex_slots()) return false;
  return std::memcmp(a.positions().data(), b.positions().data(),
                     sizeof(Vec3) * static_cast<std::size_t>(a.vertex_slots())) == 0;
}

struct CallLog {
  int calls = 0;
  std::vector<double> times;
  std::size_t n = 0;
  int fail_at_call = -1;  // return 3 on this call
  int nan_vertex = -1;    // write NaN at this point on the second call
  double scale = 1.0;     // u = scale * (-y, x, 0): rigid rotation
};

int rotation_callback(double* out, const double* xyz, std::size_t n, double t, void* user) {
  auto* log = static_cast<CallLog*>(user);
  log->times.push_back(t);
  log->n = n;
  const int call = log->calls++;
  if (call == log->fail_at_call) return 3;
  for (std::size_t i = 0; i < n; ++i) {
    out[3 * i] = -log->scale * xyz[3 * i + 1];
    out[3 * i + 1] = log->scale * xyz[3 * i];
    out[3 * i + 2] = 0.0;
  }
  if (call == 1 && log->nan_vertex >= 0)
    out[3 * static_cast<std::size_t>(log->nan_vertex) + 1] = std::nan("");
  return 0;
}

// Moves vertex 0 through the drop to -2 x0 (only that vertex).
int poke_callback(double* out, const double* xyz, std::size_t n, double, void*) {
  for (std::size_t i = 0; i < 3 * n; ++i) out[i] = 0.0;
  for (int a = 0; a < 3; ++a) out[a] = -3.0 * xyz[a];
  return 0;
}

template <class F>
Error expect_error(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << "no asmesh::Error thrown";
  return Error(ASM_OK, "");
}

}  // namespace

TEST(EvolveHeun, SecondOrderOnLinearFlow) {
  // x' = G x has the flow map exp(G t); Heun's global error is O(dt^2): the
  // error ratio is 4 when dt halves. Full velocity, no restructuring.
  const SurfaceMesh m0 = make_sphere(1, 1.0, Vector3d(0.2, -0.1, 0.3));
  const Matrix3d g = test_gradient();
  const double t_end = 1.0;
  const Matrix3d map = expm(g * t_end);
  double e[3];
  for (int k = 0; k < 3; ++k)
    e[k] = max_error_to_flow_map(m0, run_linear(m0, g, t_end, 8 << k, false), map);
  std::printf("Heun error at dt = 1/8, 1/16, 1/32: %.3e %.3e %.3e (ratios %.3f %.3f)\n", e[0], e[1],
              e[2], e[0] / e[1], e[1] / e[2]);
  EXPECT_NEAR(e[0] / e[1], 4.0, 0.3);
  EXPECT_NEAR(e[1] / e[2], 4.0, 0.15);
  EXPECT_LT(e[2], 1e-3);
}

TEST(EvolveHeun, UniformTranslationIsExact) {
  SurfaceMesh m = make_sphere(1, 1.0, Vector3d::Zero());
  const SurfaceMesh m0 = m;
  LinearVelocity src(Matrix3d::Zero(), Vector3d(0.5, -1.0, 2.0));
  StepOptions o;
  o.dt = 0.25;
  o.normal_velocity = false;
  const StepResult r = heun_step(m, src, 0.0, o);
  EXPECT_EQ(r.dt, 0.25);
  EXPECT_NEAR(r.max_speed, std::sqrt(0.25 + 1.0 + 4.0), 1e-15);
  for (index_t v = 0; v < m.vertex_slots(); ++v)
    EXPECT_LT((m.position(v) - m0.position(v) - Vector3d(0.125, -0.25, 0.5)).norm(), 1e-15);
}

TEST(EvolveHeun, NormalVelocityMovesTheSurfaceNotTheNodes) {
  // With V = n (n . u) the nodes do not follow the flow map, but they stay
  // on the exactly deformed surface exp(G t) S: |exp(-G t) x| = 1 for the
  // unit sphere S. The full velocity misses it by Heun's O(dt^2) only; the
  // normal velocity also by (fit normal error) x (tangential speed), which
  // is O(h^2) (measured with the paraboloid normals: 1.4e-2, 4.5e-3, 1.4e-3 on 162, 642,
  // 2562 nodes; with the two-ring cubic normals of src/evolve 8.9e-3, 2.2e-3, 3.9e-4; the
  // same for 16, 32 and 64 steps).
  Matrix3d g = Matrix3d::Zero();
  g.diagonal() << -0.25, -0.25, 0.5;  // axisymmetric strain
  g(0, 1) = 0.3;                      // and some shear
  const double t_end = 0.8;
  const Matrix3d inv = expm(-g * t_end);
  double off_normal[2], off_full[2], slide[2];
  for (int level = 2; level <= 3; ++level) {
    const SurfaceMesh m0 = make_sphere(level, 1.0, Vector3d::Zero());
    const SurfaceMesh mn = run_linear(m0, g, t_end, 16, true);
    const SurfaceMesh mf = run_linear(m0, g, t_end, 16, false);
    double& on = off_normal[level - 2];
    double& of = off_full[level - 2];
    double& sl = slide[level - 2];
    on = of = sl = 0.0;
    for (index_t v = 0; v < m0.vertex_slots(); ++v) {
      on = std::max(on, std::abs((inv * mn.position(v)).norm() - 1.0));
      of = std::max(of, std::abs((inv * mf.position(v)).norm() - 1.0));
      sl = std::max(sl, (mn.position(v) - mf.position(v)).norm());
    }
    std::printf("level %d: distance from the exact surface: normal %.2e, full %.2e; slide %.3f\n",
                level, on, of, sl);
    EXPECT_GT(sl, 0.3);   // the nodes went elsewhere ...
    EXPECT_LT(of, 1e-4);  // (Heun's time error)
    EXPECT_LT(on, 2e-2);  // ... but onto the same surface,
  }
  EXPECT_GT(off_normal[0] / off_normal[1], 2.8);  // at second order in h
}

TEST(EvolveHeun, CallbackGetsLivePointsAndStageTimes) {
  SurfaceMesh m = make_sphere(2, 1.0, Vector3d::Zero());
  CallLog log;
  CallbackVelocity src(rotation_callback, &log);
  StepOptions o;
  o.dt = 0.1;
  o.normal_velocity = false;
  std::vector<double> warm;
  heun_step(m, src, 2.0, o, &warm);
  ASSERT_EQ(log.calls, 2);
  EXPECT_EQ(log.n, 162u);
  EXPECT_EQ(log.times[0], 2.0);
  EXPECT_EQ(log.times[1], 2.1);
  // The warm start is the second stage's velocity, at the predicted nodes.
  ASSERT_EQ(warm.size(), 3u * 162u);
  const SurfaceMesh m0 = make_sphere(2, 1.0, Vector3d::Zero());
  for (index_t v = 0; v < 162; ++v) {
    const Vector3d x = m0.position(v), x1 = x + 0.1 * Vector3d(-x.y(), x.x(), 0.0);
    EXPECT_NEAR(warm[3 * v], -x1.y(), 1e-15);
    EXPECT_NEAR(warm[3 * v + 1], x1.x(), 1e-15);
  }
}

TEST(EvolveHeun, CallbackFailureAndNaNLeaveEverythingUnchanged) {
  SurfaceMesh m = make_sphere(2, 1.0, Vector3d::Zero());
  const SurfaceMesh m0 = m;
  std::vector<double> warm(3 * 162, 0.25);
  const std::vector<double> warm0 = warm;
  StepOptions o;
  o.dt = 0.1;
  {
    CallLog log;
    log.fail_at_call = 1;
    CallbackVelocity src(rotation_callback, &log);
    const Error e = expect_error([&] { heun_step(m, src, 0.0, o, &warm); });
    EXPECT_EQ(e.status(), ASM_E_CALLBACK);
    EXPECT_NE(std::string(e.what()).find("returned 3"), std::string::npos) << e.what();
  }
  {
    CallLog log;
    log.nan_vertex = 77;
    CallbackVelocity src(rotation_callback, &log);
    const Error e = expect_error([&] { heun_step(m, src, 0.0, o, &warm); });
    EXPECT_EQ(e.status(), ASM_E_CALLBACK);
    EXPECT_NE(std::string(e.what()).find("vertex 77 "), std::string::npos) << e.what();
  }
  EXPECT_TRUE(same_bits(m, m0));
  EXPECT_EQ(warm, warm0);
}

TEST(EvolveHeun, FoldsAreRefusedAndTheMeshIsUnchanged) {
  SurfaceMesh m = make_sphere(2, 1.0, Vector3d::Zero());
  const SurfaceMesh m0 = m;
  StepOptions o;
  o.normal_velocity = false;
  {
    // u = -x with dt = 1.5: x1 = -x0/2 turns the surface inside out (the
    // triangles keep their area vectors; the volume changes sign).
    LinearVelocity src(-Matrix3d::Identity(), Vector3d::Zero());
    o.dt = 1.5;
    const Error e = expect_error([&] { heun_step(m, src, 0.0, o); });
    EXPECT_EQ(e.status(), ASM_E_INVALID_MESH);
    EXPECT_NE(std::string(e.what()).find("take a smaller dt"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("first stage"), std::string::npos) << e.what();
    // The same flow with a small step is fine (a shrinking sphere).
    o.dt = 0.1;
    SurfaceMesh ok = m0;
    EXPECT_NO_THROW(heun_step(ok, src, 0.0, o));
  }
  {
    // One vertex pushed through the drop: its star turns over.
    CallbackVelocity src(poke_callback, nullptr);
    o.dt = 1.0;
    const Error e = expect_error([&] { heun_step(m, src, 0.0, o); });
    EXPECT_EQ(e.status(), ASM_E_INVALID_MESH);
    EXPECT_NE(std::string(e.what()).find("folds triangle"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("vertices 0,"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(same_bits(m, m0));
}

TEST(EvolveHeun, BadStepsAreRefused) {
  SurfaceMesh m = make_sphere(1, 1.0, Vector3d::Zero());
  LinearVelocity src(Matrix3d::Zero(), Vector3d::Zero());
  StepOptions o;
  for (double dt : {0.0, -0.1, std::nan(""), std::numeric_limits<double>::infinity()}) {
    o.dt = dt;
    const Error e = expect_error([&] { heun_step(m, src, 0.0, o); });
    EXPECT_EQ(e.status(), ASM_E_INVALID_ARGUMENT) << dt;
    EXPECT_NE(std::string(e.what()).find("dt = "), std::string::npos) << e.what();
  }
  o.dt = 0.1;
  const Error e = expect_error([&] { heun_step(m, src, std::nan(""), o); });
  EXPECT_EQ(e.status(), ASM_E_INVALID_ARGUMENT);
  EXPECT_EQ(expect_error([] { CallbackVelocity(nullptr, nullptr); }).status(),
            ASM_E_INVALID_ARGUMENT);
  Matrix3d bad = Matrix3d::Zero();
  bad(1, 2) = std::nan("");
  EXPECT_EQ(expect_error([&] { LinearVelocity(bad, Vector3d::Zero()); }).status(),
            ASM_E_INVALID_ARGUMENT);
}

TEST(EvolveHeun, AutomaticStepIsFactorTimesShortestEdge) {
  // Octahedron: every edge sqrt(2).
  MeshData d;
  d.xyz = {1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1};
  d.tri = {0, 2, 4, 1, 4, 2, 0, 4, 3, 1, 3, 4, 0, 5, 2, 1, 2, 5, 0, 3, 5, 1, 5, 3};
  const SurfaceMesh oct = SurfaceMesh::from_data(d, 100);
  EXPECT_DOUBLE_EQ(shortest_edge(oct), std::sqrt(2.0));
  EXPECT_DOUBLE_EQ(automatic_time_step(oct, 0.5), 0.5 * std::sqrt(2.0));
  // Icosahedron of circumradius 1: every edge 4 / sqrt(10 + 2 sqrt(5)).
  const SurfaceMesh ico = make_sphere(0, 1.0, Vector3d::Zero());
  EXPECT_NEAR(shortest_edge(ico), 4.0 / std::sqrt(10.0 + 2.0 * std::sqrt(5.0)), 1e-14);
  EXPECT_EQ(expect_error([&] { automatic_time_step(oct, 0.0); }).status(), ASM_E_INVALID_ARGUMENT);
}
