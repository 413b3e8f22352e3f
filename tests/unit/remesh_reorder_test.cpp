// The spatial renumbering of the working mesh (remesh/reorder.hpp) keeps
// every surface's id: SurfaceMesh numbers surfaces by their lowest vertex
// index, and a plain Morton order would renumber the drops of a mesh
// (a two-drop mesh refined past 20 000 nodes had its drops swapped).
#include <gtest/gtest.h>

#include "core/generators.hpp"
#include "remesh/reorder.hpp"
#include "remesh_test_util.hpp"

namespace asmesh {
namespace {

// Two unit spheres, the first at +x (so its nodes come last along a Morton
// curve over the pair), the second at -x.
SurfaceMesh two_spheres(int level) {
  MeshData a = make_sphere(level, 1.0, Vec3(3, 0, 0)).to_data();
  const MeshData b = make_sphere(level, 1.0, Vec3(-3, 0, 0)).to_data();
  const std::int32_t na = static_cast<std::int32_t>(a.vertex_count());
  a.xyz.insert(a.xyz.end(), b.xyz.begin(), b.xyz.end());
  for (std::int32_t i : b.tri) a.tri.push_back(i + na);
  return SurfaceMesh::from_data(a, 1000000);
}

TEST(RemeshReorder, SurfacesKeepTheirIds) {
  SurfaceMesh m = two_spheres(3);
  ASSERT_GT(m.centroid(0).x(), 2.9);
  const std::vector<index_t> map = reorder_spatially(m);
  ASSERT_FALSE(map.empty());
  EXPECT_EQ(m.surface_count(), 2);
  EXPECT_GT(m.centroid(0).x(), 2.9);
  EXPECT_LT(m.centroid(1).x(), -2.9);
  for (index_t v = 0; v < m.vertex_slots(); ++v)
    EXPECT_EQ(m.surface_ids()[static_cast<std::size_t>(v)], m.position(v).x() > 0 ? 0 : 1) << v;
}

TEST(RemeshReorder, OrderedMeshIsLeftAsItIs) {
  SurfaceMesh m = two_spheres(3);
  ASSERT_FALSE(reorder_spatially(m).empty());
  const MeshData before = m.to_data();
  const std::vector<index_t> map = reorder_spatially(m);
  ASSERT_EQ(map.size(), before.vertex_count());
  for (std::size_t v = 0; v < map.size(); ++v) EXPECT_EQ(map[v], static_cast<index_t>(v));
  const MeshData after = m.to_data();
  EXPECT_EQ(after.xyz, before.xyz);
  EXPECT_EQ(after.tri, before.tri);
}

// The restructuring renumbers after bulk refinement (here from 100 nodes on).
TEST(RemeshReorder, RefinedDropsKeepTheirIds) {
  SurfaceMesh m = two_spheres(2);
  RestructureTuning tuning;
  tuning.reorder_min_nodes = 100;
  const RestructureReport r = restructure(m, test::params(0.15), {}, tuning);
  ASSERT_TRUE(r.converged) << test::describe(r);
  ASSERT_GT(m.vertex_count(), 4 * 324);
  EXPECT_GT(m.centroid(0).x(), 2.9);
  EXPECT_LT(m.centroid(1).x(), -2.9);
}

}  // namespace
}  // namespace asmesh
