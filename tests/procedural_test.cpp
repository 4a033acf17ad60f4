// Meshes made in code.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "scene/procedural.h"

using namespace ct;

TEST(Procedural, RoughenMovesEachVertexAlongItsNormalWithinTheAmount) {
  const Mesh ico = makeIcosphere({0, 0, 0}, 1, 3);
  double edge = 0;
  for (const auto& t : ico.triangles)
    for (int k = 0; k < 3; ++k) edge += length(ico.positions[t[(k + 1) % 3]] - ico.positions[t[k]]);
  edge /= 3.0 * ico.triangles.size();
  const Mesh r = roughen(ico, 0.4f, 5);
  ASSERT_EQ(r.positions.size(), ico.positions.size());
  EXPECT_EQ(r.triangles, ico.triangles);
  double largest = 0;
  int outward = 0, inward = 0;
  for (size_t v = 0; v < ico.positions.size(); ++v) {
    // On an icosphere every vertex normal lies within a few degrees of the radial direction.
    const Vec3 &a = ico.positions[v], &b = r.positions[v];
    const double moved = length(b - a);
    if (moved > 1e-6) {
      EXPECT_LT(length(cross(normalize(b - a), normalize(a))), 0.1f) << v;
    }
    EXPECT_LE(moved, 0.4 * edge * (1 + 1e-4)) << v;
    largest = std::max(largest, moved);
    const float along = dot(b - a, a);
    outward += along > 0;
    inward += along < 0;
  }
  // Both ways, about as often.
  EXPECT_GT(outward, int(ico.positions.size()) / 3);
  EXPECT_GT(inward, int(ico.positions.size()) / 3);
  EXPECT_GT(largest, 0.3 * edge);  // the amounts spread over the range
  const Mesh again = roughen(ico, 0.4f, 5), other = roughen(ico, 0.4f, 6);
  int same = 0, differ = 0;
  for (size_t v = 0; v < r.positions.size(); ++v) {
    same += again.positions[v].x == r.positions[v].x && again.positions[v].y == r.positions[v].y &&
            again.positions[v].z == r.positions[v].z;
    differ += length(other.positions[v] - r.positions[v]) > 1e-3f * float(edge);
  }
  EXPECT_EQ(same, int(r.positions.size()));  // the same seed, the same mesh
  EXPECT_GT(differ, int(r.positions.size()) / 2);  // another seed, another one
}

TEST(Procedural, RoughenDropsVertexNormalsAndLeavesEmptyMeshesAlone) {
  Mesh m = makeIcosphere({0, 0, 0}, 1, 1);
  for (const Vec3& p : m.positions) m.normals.push_back(normalize(p));
  const Mesh r = roughen(m, 0.3f, 2);
  EXPECT_TRUE(r.normals.empty());  // they no longer fit the moved surface
  EXPECT_EQ(r.positions.size(), m.positions.size());
  const Mesh empty = roughen(Mesh{}, 0.3f, 2);
  EXPECT_TRUE(empty.positions.empty() && empty.triangles.empty());
}

TEST(Procedural, SplitVerticesPerFaceKeepsEveryCornersAttributes) {
  Mesh m = makeIcosphere({0, 0, 0}, 1, 1);
  for (const Vec3& p : m.positions) {
    m.normals.push_back(normalize(p));
    m.uvs.push_back({p.x, p.y});
  }
  m.material = 3;
  m.surface = 5;
  const Mesh s = splitVerticesPerFace(m);
  ASSERT_EQ(s.triangles.size(), m.triangles.size());
  ASSERT_EQ(s.positions.size(), 3 * m.triangles.size());
  ASSERT_EQ(s.normals.size(), s.positions.size());
  ASSERT_EQ(s.uvs.size(), s.positions.size());
  EXPECT_EQ(s.material, 3u);
  EXPECT_EQ(s.surface, 5);
  std::vector<int> uses(s.positions.size(), 0);
  for (size_t t = 0; t < m.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = s.triangles[t][k], w = m.triangles[t][k];
      ++uses[v];
      EXPECT_TRUE(s.positions[v] == m.positions[w] && s.normals[v] == m.normals[w]) << t;
      EXPECT_TRUE(s.uvs[v].x == m.uvs[w].x && s.uvs[v].y == m.uvs[w].y) << t;
    }
  EXPECT_TRUE(std::all_of(uses.begin(), uses.end(), [](int u) { return u == 1; }));  // no vertex shared
}
