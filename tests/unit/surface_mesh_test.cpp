// Tests of the mesh core: validation messages, connectivity, local
// operations and generators (src/core).
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "core/generators.hpp"
#include "core/surface_mesh.hpp"

using namespace asmesh;

namespace {

MeshData tetra() {
  MeshData d;
  d.xyz = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  d.tri = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
  return d;
}

// Expects from_data to fail with `status` and a message containing `needle`.
void expect_invalid(MeshData d, asm_status status, const std::string& needle) {
  try {
    SurfaceMesh::from_data(std::move(d), 1000);
    ADD_FAILURE() << "accepted a mesh that should fail with: " << needle;
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), status) << e.what();
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(SurfaceMesh, TetrahedronBuilds) {
  SurfaceMesh m = SurfaceMesh::from_data(tetra(), 1000);
  EXPECT_EQ(m.vertex_count(), 4);
  EXPECT_EQ(m.face_count(), 4);
  EXPECT_EQ(m.surface_count(), 1);
  EXPECT_NEAR(m.volume(-1), 1.0 / 6.0, 1e-15);
  EXPECT_EQ(m.check_consistency(), "");
  for (index_t v = 0; v < 4; ++v) EXPECT_EQ(m.valence(v), 3);
}

TEST(SurfaceMesh, RejectsBadInput) {
  MeshData d = tetra();
  d.xyz[4] = std::nan("");
  expect_invalid(d, ASM_E_INVALID_MESH, "vertex 1 has a non-finite coordinate (y");
  d = tetra();
  d.tri[7] = 9;
  expect_invalid(d, ASM_E_INVALID_MESH, "triangle 2 (corner 1) uses vertex 9");
  d = tetra();
  d.tri[7] = -3;
  expect_invalid(d, ASM_E_INVALID_MESH, "uses vertex -3");
  d = tetra();
  d.tri[2] = 0;
  expect_invalid(d, ASM_E_INVALID_MESH, "triangle 0 is degenerate");
  d = tetra();
  d.tri.resize(9);
  expect_invalid(d, ASM_E_INVALID_MESH, "a closed surface needs at least 4");
  d = tetra();
  std::swap(d.tri[0], d.tri[1]);
  expect_invalid(d, ASM_E_INVALID_MESH, "inconsistently oriented");
  d = tetra();
  for (int t = 0; t < 4; ++t) std::swap(d.tri[3 * t], d.tri[3 * t + 1]);
  expect_invalid(d, ASM_E_INVALID_MESH, "negative volume");
  d = tetra();
  d.xyz.insert(d.xyz.end(), {5, 5, 5});
  expect_invalid(d, ASM_E_INVALID_MESH, "vertex 4 is not used by any triangle");
  expect_invalid(MeshData{}, ASM_E_INVALID_MESH, "no vertices");
  d = tetra();
  d.xyz[9] = 0;  // vertex 3 = origin: triangles through it collapse
  d.xyz[11] = 0;
  expect_invalid(d, ASM_E_INVALID_MESH, "degenerate");
}

TEST(SurfaceMesh, RejectsOpenNonManifoldAndDuplicates) {
  MeshData d = icosphere_data(1);
  MeshData open = d;
  open.tri.resize(open.tri.size() - 3);
  expect_invalid(open, ASM_E_INVALID_MESH, "not closed");
  MeshData dup = d;
  dup.tri.insert(dup.tri.end(), {d.tri[0], d.tri[1], d.tri[2]});
  expect_invalid(dup, ASM_E_INVALID_MESH, "duplicates");
  // Two tetrahedra sharing one vertex: a non-manifold (bow-tie) vertex.
  MeshData bow = tetra();
  bow.xyz.insert(bow.xyz.end(), {0, 0, -1, 0, -1, 0, -1, 0, 0});
  // second tetra: vertices 0, 4, 5, 6 mirrored so it is outward oriented
  bow.tri.insert(bow.tri.end(), {0, 5, 4, 0, 4, 6, 0, 6, 5, 4, 5, 6});
  expect_invalid(bow, ASM_E_INVALID_MESH, "vertex 0 is non-manifold");
  // Three triangles on one edge.
  MeshData fin = tetra();
  fin.xyz.insert(fin.xyz.end(), {1, 1, 1});
  fin.tri.insert(fin.tri.end(), {1, 2, 4});
  expect_invalid(fin, ASM_E_INVALID_MESH, "non-manifold: it is shared by 3 triangles");
}

TEST(Generators, IcosphereCounts) {
  for (int level = 0; level <= 5; ++level) {
    SurfaceMesh m = make_sphere(level, 2.0, Vec3(1, 2, 3));
    const index_t expect = static_cast<index_t>(10 * std::pow(4, level) + 2);
    EXPECT_EQ(m.vertex_count(), expect);
    EXPECT_EQ(m.face_count(), 2 * expect - 4);
    EXPECT_EQ(m.check_consistency(), "");
    EXPECT_NEAR((m.centroid(0) - Vec3(1, 2, 3)).norm(), 0.0, 1e-12);
    for (index_t v = 0; v < m.vertex_slots(); ++v)
      EXPECT_NEAR((m.position(v) - Vec3(1, 2, 3)).norm(), 2.0, 1e-12);
  }
  // The inscribed polyhedron's volume converges to 4/3 pi r^3 from below,
  // at second order in the edge length (error / 4 per level).
  const double exact = 4.0 / 3.0 * M_PI;
  const double e4 = exact - make_sphere(4, 1.0, Vec3::Zero()).volume(0);
  const double e5 = exact - make_sphere(5, 1.0, Vec3::Zero()).volume(0);
  EXPECT_GT(e5, 0.0);
  EXPECT_NEAR(e4 / e5, 4.0, 0.1);
}

TEST(Generators, BadArguments) {
  EXPECT_THROW(make_sphere(-1, 1.0, Vec3::Zero()), Error);
  EXPECT_THROW(make_sphere(10, 1.0, Vec3::Zero()), Error);
  EXPECT_THROW(make_ellipsoid(2, Vec3(1, 0, 1), Vec3::Zero()), Error);
  EXPECT_THROW(make_star(2, Vec3::Zero(),
                         [](const double*, std::size_t n, double* r) {
                           for (std::size_t i = 0; i < n; ++i) r[i] = i == 7 ? -1.0 : 1.0;
                         }),
               Error);
}

TEST(Topology, FlipSplitRemoveCompact) {
  SurfaceMesh m = make_sphere(2, 1.0, Vec3::Zero());
  const double vol0 = m.volume(0);
  const index_t nv0 = m.vertex_count();
  // Flip an edge and flip it back.
  const index_t h = m.outgoing(0);
  const index_t a = m.from(h), b = m.to(h);
  ASSERT_TRUE(m.can_flip(h));
  ASSERT_TRUE(m.flip(h));
  EXPECT_EQ(m.check_consistency(), "");
  EXPECT_EQ(m.find_halfedge(a, b), kInvalid);
  // Edge split.
  const index_t h2 = m.outgoing(5);
  const Vec3 p = 0.5 * (m.position(m.from(h2)) + m.position(m.to(h2)));
  const index_t nv = m.split_edge(h2, p);
  ASSERT_NE(nv, kInvalid);
  EXPECT_EQ(m.valence(nv), 4);
  EXPECT_EQ(m.vertex_count(), nv0 + 1);
  EXPECT_EQ(m.check_consistency(), "");
  // Three-node addition (face split into four, neighbours into two).
  const index_t f = 10;
  std::array<Vec3, 3> mids;
  for (int k = 0; k < 3; ++k)
    mids[k] = 0.5 * (m.position(m.corner(f, k)) + m.position(m.corner(f, (k + 1) % 3)));
  const auto added = m.split_face_4(f, mids);
  ASSERT_NE(added[0], kInvalid);
  EXPECT_EQ(m.vertex_count(), nv0 + 4);
  EXPECT_EQ(m.check_consistency(), "");
  for (index_t v : added) EXPECT_EQ(m.valence(v), 5);  // Fig. 10: no Nc < 5 created
  // Remove the edge-split vertex again (valence 4: fan from its first neighbour).
  std::vector<index_t> ring;
  m.one_ring(nv, ring);
  ASSERT_EQ(ring.size(), 4u);
  ASSERT_TRUE(m.remove_vertex(nv, {{{ring[0], ring[1], ring[2]}}, {{ring[0], ring[2], ring[3]}}}));
  EXPECT_EQ(m.check_consistency(), "");
  EXPECT_EQ(m.vertex_count(), nv0 + 3);
  // A fill that does not cover the polygon is refused, the mesh unchanged.
  m.one_ring(added[0], ring);
  const std::string before = m.check_consistency();
  EXPECT_FALSE(m.remove_vertex(added[0], {{{ring[0], ring[1], ring[2]}}}));
  EXPECT_EQ(m.check_consistency(), before);
  // Compaction keeps geometry and topology.
  m.compact();
  EXPECT_TRUE(m.is_compact());
  EXPECT_EQ(m.check_consistency(), "");
  EXPECT_EQ(m.vertex_count(), nv0 + 3);
  EXPECT_NEAR(m.volume(0), vol0, 0.05);
  // Round trip through arrays.
  SurfaceMesh again = SurfaceMesh::from_data(m.to_data(), 100000);
  EXPECT_EQ(again.vertex_count(), m.vertex_count());
  EXPECT_DOUBLE_EQ(again.volume(0), m.volume(0));
}

TEST(Topology, SeveralSurfaces) {
  MeshData a = icosphere_data(1), b = icosphere_data(2);
  const index_t na = static_cast<index_t>(a.vertex_count());
  for (std::size_t i = 0; i < b.xyz.size(); ++i) b.xyz[i] += (i % 3 == 0) ? 3.0 : 0.0;
  // b listed first so that surface numbering follows the lowest vertex.
  MeshData d;
  d.xyz = b.xyz;
  d.xyz.insert(d.xyz.end(), a.xyz.begin(), a.xyz.end());
  const index_t nb = static_cast<index_t>(b.vertex_count());
  d.tri = b.tri;
  for (index_t i : a.tri) d.tri.push_back(i + nb);
  SurfaceMesh m = SurfaceMesh::from_data(d, 100000);
  EXPECT_EQ(m.surface_count(), 2);
  EXPECT_EQ(m.surface_of(0), 0);
  EXPECT_EQ(m.surface_of(nb), 1);
  EXPECT_NEAR(m.centroid(0).x(), 3.0, 1e-12);
  EXPECT_NEAR(m.centroid(1).x(), 0.0, 1e-12);
  (void)na;
}
