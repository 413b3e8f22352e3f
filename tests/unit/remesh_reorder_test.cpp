// The spatial renumbering of the working mesh (remesh/reorder.hpp) keeps
// every surface's id: SurfaceMesh numbers surfaces by their lowest vertex
// index, and a plain Morton order would renumber the drops of a mesh
// (a two-drop mesh refined past 20 000 nodes had its drops swapped).
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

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

// SurfaceMesh::renumbered() (what the renumbering uses) builds the same
// mesh as from_data() of the permuted arrays: corners, twins, outgoing
// half-edges, valences, surface ids, fields. Here with a random vertex
// permutation and face order and rotations, after edits (deleted slots).
TEST(RemeshReorder, RenumberedEqualsFromDataOfThePermutedArrays) {
  SurfaceMesh m = two_spheres(2);
  FieldData f{"f", 2, 0, {}};
  for (index_t v = 0; v < m.vertex_slots(); ++v) f.values.insert(f.values.end(), {1.0 * v, -2.0 * v});
  m.fields().push_back(f);
  // Edits, so that slots are deleted and reused: flips and a removal.
  for (index_t h = 0; h < 60; h += 7) m.flip(h);
  std::vector<index_t> ring;
  m.one_ring(40, ring);
  ASSERT_EQ(ring.size(), 6u);
  ASSERT_TRUE(m.remove_vertex(40, {{{ring[0], ring[1], ring[2]}}, {{ring[0], ring[2], ring[3]}},
                                   {{ring[0], ring[3], ring[4]}}, {{ring[0], ring[4], ring[5]}}}));
  std::mt19937 rng(3);
  std::vector<index_t> live, map(static_cast<std::size_t>(m.vertex_slots()), kInvalid);
  for (index_t v = 0; v < m.vertex_slots(); ++v)
    if (!m.vertex_deleted(v)) live.push_back(v);
  std::vector<index_t> perm(live.size());
  for (std::size_t i = 0; i < perm.size(); ++i) perm[i] = static_cast<index_t>(i);
  std::shuffle(perm.begin(), perm.end(), rng);
  for (std::size_t i = 0; i < live.size(); ++i) map[live[i]] = perm[i];
  std::vector<std::pair<index_t, int>> faces;
  for (index_t g = 0; g < m.face_slots(); ++g)
    if (!m.face_deleted(g)) faces.push_back({g, static_cast<int>(rng() % 3)});
  std::shuffle(faces.begin(), faces.end(), rng);

  const SurfaceMesh r = m.renumbered(map, faces);
  MeshData d;
  d.xyz.resize(3 * live.size());
  for (index_t v : live)
    for (int c = 0; c < 3; ++c) d.xyz[3 * map[v] + c] = m.position(v)[c];
  for (const auto& [g, k] : faces)
    for (int i = 0; i < 3; ++i) d.tri.push_back(map[m.corner(g, (i + k) % 3)]);
  FieldData fd{"f", 2, 0, std::vector<double>(2 * live.size())};
  for (index_t v : live)
    for (int c = 0; c < 2; ++c) fd.values[2 * map[v] + c] = m.fields().back().values[2 * v + c];
  d.fields.push_back(fd);
  const SurfaceMesh e = SurfaceMesh::from_data(d, 1000000);

  EXPECT_EQ(r.check_consistency(), "");
  ASSERT_EQ(r.vertex_slots(), e.vertex_slots());
  ASSERT_EQ(r.face_slots(), e.face_slots());
  for (index_t h = 0; h < 3 * e.face_slots(); ++h) {
    EXPECT_EQ(r.from(h), e.from(h)) << h;
    EXPECT_EQ(r.opposite(h), e.opposite(h)) << h;
  }
  for (index_t v = 0; v < e.vertex_slots(); ++v) {
    EXPECT_EQ(r.outgoing(v), e.outgoing(v)) << v;
    EXPECT_EQ(r.valence(v), e.valence(v)) << v;
    EXPECT_EQ(r.position(v), e.position(v)) << v;
  }
  EXPECT_EQ(r.surface_ids(), e.surface_ids());
  EXPECT_EQ(r.surface_count(), 2);
  EXPECT_EQ(r.fields().back().values, e.fields().back().values);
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
