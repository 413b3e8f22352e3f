// ASM_PARAM_FEATURES (remesh/features.hpp, docs/remesher.md "Sharp
// features"): a CAD-like input with sharp edges and corners -- a cube, each
// face a grid of right triangles -- keeps its edges and corners exactly
// when restructured with features on; without it the fits cannot follow
// the edges and the result is refused, with a message that names the option.
// The reference is the cube itself: volume 8, area 24, every node on one of
// its faces, its eight corners nodes of the output.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "asmesh/asmesh.h"

namespace {

// The cube [-1, 1]^3, each face an n x n grid of squares split into two
// right triangles, counter-clockwise seen from outside.
asm_mesh* grid_cube(int n) {
  std::map<std::array<long, 3>, int> index;
  std::vector<double> xyz;
  std::vector<int32_t> tri;
  auto vertex = [&](const std::array<double, 3>& p) {
    const std::array<long, 3> key{std::lround(p[0] * n), std::lround(p[1] * n),
                                  std::lround(p[2] * n)};
    auto it = index.find(key);
    if (it != index.end()) return it->second;
    const int id = static_cast<int>(xyz.size() / 3);
    xyz.insert(xyz.end(), p.begin(), p.end());
    index.emplace(key, id);
    return id;
  };
  for (int axis = 0; axis < 3; ++axis)
    for (int sign : {-1, 1}) {
      const int u = (axis + 1) % 3, w = (axis + 2) % 3;
      auto at = [&](int i, int j) {
        std::array<double, 3> p{};
        p[axis] = sign;
        p[u] = -1.0 + 2.0 * i / n;
        p[w] = -1.0 + 2.0 * j / n;
        return vertex(p);
      };
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          const int a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
          if (sign > 0)
            tri.insert(tri.end(), {a, b, c, a, c, d});
          else
            tri.insert(tri.end(), {a, c, b, a, d, c});
        }
    }
  asm_mesh* m = nullptr;
  EXPECT_EQ(asm_mesh_create(&m, xyz.data(), xyz.size() / 3, tri.data(), tri.size() / 3), ASM_OK);
  return m;
}

struct Measures {
  size_t nodes = 0;
  double volume = 0, area = 0;
  double off_surface = 0;  // max over nodes of | max_i |x_i| - 1 |
  int corners = 0;
};

Measures measure(const asm_mesh* m) {
  Measures r;
  size_t nt = 0;
  EXPECT_EQ(asm_mesh_vertex_count(&r.nodes, m), ASM_OK);
  EXPECT_EQ(asm_mesh_triangle_count(&nt, m), ASM_OK);
  std::vector<double> x(3 * r.nodes);
  std::vector<int32_t> t(3 * nt);
  EXPECT_EQ(asm_mesh_get_vertices(x.data(), r.nodes, m), ASM_OK);
  EXPECT_EQ(asm_mesh_get_triangles(t.data(), nt, m), ASM_OK);
  for (size_t f = 0; f < nt; ++f) {
    const double* a = &x[3 * static_cast<size_t>(t[3 * f])];
    const double* b = &x[3 * static_cast<size_t>(t[3 * f + 1])];
    const double* c = &x[3 * static_cast<size_t>(t[3 * f + 2])];
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    const double w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const double n[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2],
                         u[0] * w[1] - u[1] * w[0]};
    r.area += 0.5 * std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    r.volume += (a[0] * n[0] + a[1] * n[1] + a[2] * n[2]) / 6.0;
  }
  for (size_t v = 0; v < r.nodes; ++v) {
    const double* p = &x[3 * v];
    const double m3 = std::max({std::abs(p[0]), std::abs(p[1]), std::abs(p[2])});
    r.off_surface = std::max(r.off_surface, std::abs(m3 - 1.0));
    if (std::abs(std::abs(p[0]) - 1) < 1e-12 && std::abs(std::abs(p[1]) - 1) < 1e-12 &&
        std::abs(std::abs(p[2]) - 1) < 1e-12)
      ++r.corners;
  }
  return r;
}

// The cube to round-off: edges and corners kept.
void expect_the_cube(const Measures& out) {
  EXPECT_NEAR(out.volume, 8.0, 1e-12);
  EXPECT_NEAR(out.area, 24.0, 1e-12);
  EXPECT_LT(out.off_surface, 1e-12);
  EXPECT_EQ(out.corners, 8);
}

asm_params* params(double alpha, int features) {
  asm_params* p = nullptr;
  EXPECT_EQ(asm_params_create(&p), ASM_OK);
  EXPECT_EQ(asm_params_set_double(p, ASM_PARAM_ALPHA, alpha), ASM_OK);
  EXPECT_EQ(asm_params_set_int(p, ASM_PARAM_FEATURES, features), ASM_OK);
  EXPECT_EQ(asm_params_set_int(p, ASM_PARAM_MAX_THREADS, 1), ASM_OK);
  return p;
}

// The grid cubes of 6, 8 and 16 squares per edge at alpha 0.5 to 0.1
// converge and keep their edges and corners exactly (docs/remesher.md,
// "Sharp features", has the table).
TEST(RemeshFeatures, CubeKeepsItsEdgesAndCorners) {
  struct Case {
    int n;
    double alpha;
  };
  for (const Case c : {Case{8, 0.3}, Case{8, 0.5}, Case{8, 0.1}, Case{6, 0.3}, Case{6, 0.2},
                       Case{6, 0.5}, Case{16, 0.3}, Case{16, 0.1}}) {
    SCOPED_TRACE("grid " + std::to_string(c.n) + ", alpha " + std::to_string(c.alpha));
    asm_mesh* m = grid_cube(c.n);
    const Measures in = measure(m);
    asm_params* p = params(c.alpha, 1);
    asm_restructure_report r;
    r.struct_size = sizeof r;
    EXPECT_EQ(asm_restructure(m, p, &r), ASM_OK) << asm_last_error();
    const Measures out = measure(m);
    EXPECT_NE(out.nodes, in.nodes);  // it was restructured
    EXPECT_GT(r.nodes_added + r.nodes_removed, 0);
    EXPECT_GE(r.kept_nodes, 12 * (c.n - 1) + 8);  // at least the edges' and corners' nodes
    expect_the_cube(out);
    asm_params_destroy(p);
    asm_mesh_destroy(m);
  }
}

// Under a pass cap the mesh that comes back (ASM_E_NOT_CONVERGED: valid,
// restructured) keeps the cube as exactly.
TEST(RemeshFeatures, CappedCubesKeepTheirShapeToo) {
  struct Case {
    int n;
    double alpha;
    int passes;
  };
  for (const Case c : {Case{6, 0.5, 4}, Case{8, 0.2, 6}, Case{16, 0.5, 8}}) {
    SCOPED_TRACE("grid " + std::to_string(c.n) + ", alpha " + std::to_string(c.alpha));
    asm_mesh* m = grid_cube(c.n);
    asm_params* p = params(c.alpha, 1);
    EXPECT_EQ(asm_params_set_int(p, ASM_PARAM_MAX_PASSES, c.passes), ASM_OK);
    const asm_status st = asm_restructure(m, p, nullptr);
    EXPECT_TRUE(st == ASM_OK || st == ASM_E_NOT_CONVERGED) << asm_last_error();
    const Measures out = measure(m);
    expect_the_cube(out);
    asm_params_destroy(p);
    asm_mesh_destroy(m);
  }
}

// Features off (the default): the cube is refused, unchanged, and the
// message points at the option.
TEST(RemeshFeatures, WithoutFeaturesTheCubeIsRefusedWithTheHint) {
  asm_mesh* m = grid_cube(8);
  const Measures in = measure(m);
  asm_params* p = params(0.3, 0);
  EXPECT_EQ(asm_params_set_int(p, ASM_PARAM_MAX_PASSES, 10), ASM_OK);
  EXPECT_EQ(asm_restructure(m, p, nullptr), ASM_E_INVALID_MESH);
  const std::string msg = asm_last_error();
  EXPECT_NE(msg.find("ASM_PARAM_FEATURES"), std::string::npos) << msg;
  const Measures after = measure(m);
  EXPECT_EQ(after.nodes, in.nodes);
  EXPECT_EQ(after.volume, in.volume);
  asm_params_destroy(p);
  asm_mesh_destroy(m);
}

TEST(RemeshFeatures, ParameterIsZeroOrOne) {
  asm_params* p = nullptr;
  ASSERT_EQ(asm_params_create(&p), ASM_OK);
  int64_t v = -1;
  EXPECT_EQ(asm_params_get_int(&v, p, ASM_PARAM_FEATURES), ASM_OK);
  EXPECT_EQ(v, 0);
  EXPECT_EQ(asm_params_set_int(p, ASM_PARAM_FEATURES, 2), ASM_E_INVALID_ARGUMENT);
  EXPECT_NE(std::string(asm_last_error()).find("features"), std::string::npos);
  EXPECT_EQ(asm_params_get_int(&v, p, ASM_PARAM_FEATURES), ASM_OK);
  EXPECT_EQ(v, 0);
  asm_params_destroy(p);
}

}  // namespace
