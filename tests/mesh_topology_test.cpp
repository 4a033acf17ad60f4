// Mesh edges with their faces, and the topology cache that builds them once per mesh.
#include <gtest/gtest.h>

#include <atomic>
#include <array>
#include <set>
#include <stdexcept>
#include <thread>

#include <tbb/parallel_for.h>

#include "scene/mesh_topology.h"
#include "scene/procedural.h"

using namespace ct;

TEST(MeshEdges, PairsFacesAndFlagsBoundaryAndNonManifoldEdges) {
  const Mesh ico = makeIcosphere({0, 0, 0}, 1, 1);
  const MeshEdges e = buildMeshEdges(ico);
  EXPECT_EQ(e.edges.size(), ico.triangles.size() * 3 / 2);
  for (const auto& ed : e.edges) {
    EXPECT_EQ(ed.faceCount, 2u);
    EXPECT_FALSE(ed.special);
  }
  Mesh fin = ico;  // a third face on edge (t0[0], t0[1]), and an open quad
  const auto t0 = fin.triangles[0];
  fin.positions.push_back({3, 3, 3});
  fin.triangles.push_back({t0[0], t0[1], uint32_t(fin.positions.size() - 1)});
  const MeshEdges f = buildMeshEdges(fin);
  int special = 0, owners = 0;
  for (const auto& ed : f.edges) {
    special += ed.special;
    for (uint32_t k = 0; k < ed.faceCount; ++k) owners += (f.faceRefs[ed.firstFace + k] & MeshEdges::kOwner) != 0;
  }
  EXPECT_EQ(special, 3);  // the shared edge (3 faces) and the fin's two boundary edges
  EXPECT_EQ(owners, int(fin.triangles.size()));
}

TEST(MeshEdges, ATriangleNamingAMissingVertexIsRefused) {
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  EXPECT_THROW(buildMeshEdges(m), std::out_of_range);
  m.triangles.pop_back();
  EXPECT_EQ(buildMeshEdges(m).edges.size(), 3u);
}

// Files split vertices where normals or texture coordinates jump: the faces on both sides still share the edge.
TEST(MeshEdges, VerticesSplitPerFaceShareTheirEdgesByPosition) {
  const Mesh ico = makeBumpySphere({0.1f, 0, 0}, 1, 3, 0.2f, 5);
  const Mesh split = splitVerticesPerFace(ico);
  ASSERT_EQ(split.positions.size(), 3 * split.triangles.size());
  const MeshEdges welded = buildMeshEdges(ico), e = buildMeshEdges(split);
  ASSERT_EQ(e.edges.size(), welded.edges.size());
  std::set<std::pair<std::array<float, 3>, std::array<float, 3>>> ends, weldedEnds;
  const auto key = [](const Mesh& m, const MeshEdges::Edge& ed) {
    const Vec3 &a = m.positions[ed.a], &b = m.positions[ed.b];
    std::array<float, 3> pa{a.x, a.y, a.z}, pb{b.x, b.y, b.z};
    return pa < pb ? std::pair(pa, pb) : std::pair(pb, pa);
  };
  for (const auto& ed : e.edges) {
    EXPECT_EQ(ed.faceCount, 2u);
    EXPECT_FALSE(ed.special);
    ends.insert(key(split, ed));
  }
  for (const auto& ed : welded.edges) weldedEnds.insert(key(ico, ed));
  EXPECT_EQ(ends, weldedEnds);
  EXPECT_TRUE(MeshTopology(split).closed());
  // Each vertex maps to the first at its position; -0 and +0 are one place.
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {-0.0f, 0, -0.0f}, {1, 0, 0}, {0, 1, 0.5f}};
  m.triangles = {{0, 1, 2}, {3, 4, 5}};
  EXPECT_EQ(weldedVertices(m), (std::vector<uint32_t>{0, 1, 2, 0, 1, 5}));
  EXPECT_EQ(buildMeshEdges(m).edges.size(), 5u);  // (0, 1) shared by both triangles
}

// A triangle with two corners at one place has no area and covers nothing: left out, it leaves a closed mesh closed.
TEST(MeshEdges, TrianglesWithTwoCornersAtOnePlaceAreLeftOut) {
  Mesh m = makeIcosphere({0, 0, 0}, 1, 1);
  const size_t edges = buildMeshEdges(m).edges.size();
  // A sliver from vertex 0 to its antipode whose first two corners are distinct vertices at one position, and one
  // naming vertex 3 twice: kept, their edges would add edges or give existing ones more than two faces.
  uint32_t far = 0;
  for (uint32_t v = 0; v < m.positions.size(); ++v)
    if (dot(m.positions[v], m.positions[0]) < dot(m.positions[far], m.positions[0])) far = v;
  const uint32_t twin = uint32_t(m.positions.size());
  m.positions.push_back(m.positions[0]);
  m.triangles.push_back({0, twin, far});
  m.triangles.push_back({3, 3, 4});
  EXPECT_EQ(buildMeshEdges(m).edges.size(), edges);
  const MeshTopology topology(m);
  EXPECT_TRUE(topology.closed());
  const std::vector<uint8_t>& closed = topology.closedFaces();
  for (size_t t = 0; t < m.triangles.size(); ++t) EXPECT_EQ(closed[t], t + 2 < m.triangles.size() ? 1 : 0) << t;
  Mesh slivers;  // nothing but slivers: no edges, and not closed
  slivers.positions = {{0, 0, 0}, {0, 0, 0}, {1, 0, 0}};
  slivers.triangles = {{0, 1, 2}, {1, 0, 2}, {2, 0, 1}, {0, 2, 1}};
  EXPECT_TRUE(buildMeshEdges(slivers).edges.empty());
  EXPECT_FALSE(MeshTopology(slivers).closed());
}

// A closed model and an open floor in one mesh: the model's part stays closed (its faces towards an apex may be
// culled), the floor's is open, and so is a part touched by one non-manifold edge.
TEST(MeshTopology, ClosednessIsTakenPerPart) {
  const Mesh ball = makeIcosphere({0, 1, 0}, 0.5f, 2);
  Mesh floor;
  floor.positions = {{-2, 0, -2}, {2, 0, -2}, {2, 0, 2}, {-2, 0, 2}};
  floor.triangles = {{0, 2, 1}, {0, 3, 2}};
  Mesh finned = makeIcosphere({3, 1, 0}, 0.5f, 1);  // closed but for a fin on one edge
  finned.positions.push_back({3, 3, 0});
  finned.triangles.push_back({finned.triangles[0][0], finned.triangles[0][1], uint32_t(finned.positions.size() - 1)});
  const Mesh all = joinMeshes({&ball, &floor, &finned});
  const MeshTopology topology(all);
  EXPECT_FALSE(topology.closed());
  const std::vector<uint8_t>& closed = topology.closedFaces();
  ASSERT_EQ(closed.size(), all.triangles.size());
  for (size_t t = 0; t < all.triangles.size(); ++t)
    EXPECT_EQ(closed[t], t < ball.triangles.size() ? 1 : 0) << t;
  EXPECT_TRUE(MeshTopology(ball).closed());
  EXPECT_EQ(MeshTopology(ball).closedFaces(), std::vector<uint8_t>(ball.triangles.size(), 1));
}

// Many tasks ask one topology at once while its build sorts in parallel: none may wait on the lock it holds.
TEST(MeshTopology, BuiltOnceUnderManyTbbTasks) {
  const Mesh sphere = makeBumpySphere({0, 0, 0}, 1, 4, 0.2f, 3);  // 2562 vertices: a parallel sort
  for (int round = 0; round < 4; ++round) {
    const MeshTopology topology(sphere);
    std::atomic<int> closed{0};
    tbb::parallel_for(0, 256, [&](int) { closed += topology.closed(); });
    EXPECT_EQ(closed.load(), 256);
  }
}

// A file's meshes (one per material) are one surface: grouped by their surface id, joined in order.
TEST(MeshSurfaces, GroupedBySurfaceIdAndJoinedInOrder) {
  Scene scene;
  for (const int surface : {-1, 7, -1, 7, 2}) {
    scene.meshes.push_back(makeIcosphere({float(scene.meshes.size()), 0, 0}, 0.4f, 0));
    scene.meshes.back().surface = surface;
  }
  EXPECT_EQ(meshSurfaces(scene), (std::vector<std::vector<size_t>>{{0}, {1, 3}, {2}, {4}}));
  const Mesh joined = joinMeshes({&scene.meshes[1], &scene.meshes[3]});
  ASSERT_EQ(joined.positions.size(), 24u);
  ASSERT_EQ(joined.triangles.size(), 40u);
  EXPECT_TRUE(joined.positions[12] == scene.meshes[3].positions[0]);
  EXPECT_EQ(joined.triangles[20][0], scene.meshes[3].triangles[0][0] + 12);
  EXPECT_EQ(joined.surface, 7);
  const MeshTopology topology(joined);  // two closed spheres
  EXPECT_TRUE(topology.closed());
  EXPECT_EQ(topology.edges().edges.size(), 60u);
  Mesh bad = scene.meshes[1];  // a vertex of its own beyond its positions, though the joined list is longer
  bad.triangles[0][2] = 12;
  EXPECT_THROW(joinMeshes({&bad, &scene.meshes[3]}), std::out_of_range);
}

TEST(MeshTopology, BuiltOnceFromAnyThreadAndRetriedAfterAFailure) {
  const Mesh ico = makeBumpySphere({0, 0, 0}, 1, 4, 0.2f, 3);
  const MeshTopology topology(ico);
  // Both threads ask at once; one builds, and both read the same storage (a second build would be a new vector).
  const MeshEdges::Edge* seen[2] = {nullptr, nullptr};
  bool closed[2] = {false, false};
  std::thread other([&] {
    seen[1] = topology.edges().edges.data();
    closed[1] = topology.closed();
  });
  seen[0] = topology.edges().edges.data();
  closed[0] = topology.closed();
  other.join();
  EXPECT_EQ(seen[0], seen[1]);
  EXPECT_EQ(topology.edges().edges.data(), seen[0]);  // and later calls too
  EXPECT_TRUE(closed[0] && closed[1]);
  const MeshEdges fresh = buildMeshEdges(ico);
  const MeshEdges& built = topology.edges();
  ASSERT_EQ(built.edges.size(), fresh.edges.size());
  EXPECT_EQ(built.faceRefs, fresh.faceRefs);
  for (size_t e = 0; e < fresh.edges.size(); ++e)
    EXPECT_TRUE(built.edges[e].a == fresh.edges[e].a && built.edges[e].b == fresh.edges[e].b) << e;
  EXPECT_EQ(&topology.mesh(), &ico);
  // A mesh naming a missing vertex: every call throws (nothing half built is kept), and an open one is not closed.
  Mesh bad;
  bad.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  bad.triangles = {{0, 1, 2}, {0, 2, 3}};
  const MeshTopology broken(bad);
  EXPECT_THROW(broken.edges(), std::out_of_range);
  EXPECT_THROW(broken.closed(), std::out_of_range);
  bad.triangles.pop_back();
  EXPECT_EQ(broken.edges().edges.size(), 3u);
  EXPECT_FALSE(broken.closed());
}
