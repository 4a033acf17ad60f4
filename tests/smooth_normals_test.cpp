// Smooth normals: a coarse icosphere against the analytic sphere normal, crease angles on a cube, the JSON key.
#include "scene/smooth_normals.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "core/rng.h"
#include "scene/procedural.h"
#include "scene/scene_json.h"

using namespace ct;

namespace {

/// Angle between two vectors in degrees, in double (atan2 of |a x b| and a.b stays accurate near 0).
double angleDeg(const Vec3& a, const Vec3& b) {
  const double ax = a.x, ay = a.y, az = a.z, bx = b.x, by = b.y, bz = b.z;
  const double cx = ay * bz - az * by, cy = az * bx - ax * bz, cz = ax * by - ay * bx;
  return std::atan2(std::sqrt(cx * cx + cy * cy + cz * cz), ax * bx + ay * by + az * bz) * 180 / kPiD;
}

/// Largest angle between the mesh's shading normal and the true sphere normal over random surface points.
double worstSphereError(const Mesh& m, const Vec3& centre) {
  Rng rng(7);
  double worst = 0;
  for (size_t t = 0; t < m.triangles.size(); ++t) {
    const auto& tri = m.triangles[t];
    const Vec3 &a = m.positions[tri[0]], &b = m.positions[tri[1]], &c = m.positions[tri[2]];
    const Vec3 face = normalize(cross(b - a, c - a));
    for (int s = 0; s < 16; ++s) {
      float u = rng.nextFloat(), v = rng.nextFloat();
      if (u + v > 1) u = 1 - u, v = 1 - v;
      const Vec3 p = a * (1 - u - v) + b * u + c * v;
      worst = std::max(worst, angleDeg(m.shadingNormal(t, u, v, face), p - centre));
    }
  }
  return worst;
}

Mesh cube() {
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  m.triangles = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                 {3, 6, 2}, {3, 7, 6}, {0, 4, 7}, {0, 7, 3}, {1, 2, 6}, {1, 6, 5}};  // outward, counter-clockwise
  return m;
}

}  // namespace

TEST(SmoothNormals, CoarseSphereMatchesTheAnalyticNormal) {
  const Vec3 centre{1, -2, 3};
  Mesh m = makeIcosphere(centre, 2.0f, 1);  // 80 triangles: facets about 20 degrees apart
  const double faceted = worstSphereError(m, centre);
  computeSmoothNormals(m, kSmoothAllDeg);
  ASSERT_EQ(m.normals.size(), m.positions.size());
  EXPECT_EQ(m.positions.size(), 42u);  // no vertex split when everything is smoothed
  double atVertices = 0;
  for (size_t v = 0; v < m.positions.size(); ++v) {
    EXPECT_NEAR(length(m.normals[v]), 1.0f, 1e-6f);
    atVertices = std::max(atVertices, angleDeg(m.normals[v], m.positions[v] - centre));
  }
  const double smooth = worstSphereError(m, centre);
  // Measured: faceted 20.6 deg; smooth 0.0000 deg (the level-1 vertex fans are symmetric about the radius).
  EXPECT_GT(faceted, 15.0);
  EXPECT_LT(smooth, 0.5) << "faceted " << faceted;
  EXPECT_LT(atVertices, 0.5);
  // Level 3 (1280 triangles): less symmetric vertex fans, still far below the facet error.
  Mesh fine = makeIcosphere(centre, 2.0f, 3);
  const double finerFaceted = worstSphereError(fine, centre);
  computeSmoothNormals(fine, kSmoothAllDeg);
  const double finerSmooth = worstSphereError(fine, centre);
  // Measured: faceted 5.3 deg, smooth 0.30 deg.
  EXPECT_LT(finerSmooth, finerFaceted / 5);
}

TEST(SmoothNormals, CreaseAngleKeepsSharpEdges) {
  Mesh sharp = cube();
  computeSmoothNormals(sharp, 30);  // cube faces meet at 90 degrees: every corner keeps its face normal
  EXPECT_EQ(sharp.positions.size(), 24u);
  for (size_t t = 0; t < sharp.triangles.size(); ++t) {
    const auto& tri = sharp.triangles[t];
    const Vec3 face = normalize(cross(sharp.positions[tri[1]] - sharp.positions[tri[0]],
                                      sharp.positions[tri[2]] - sharp.positions[tri[0]]));
    for (uint32_t v : tri) EXPECT_LT(angleDeg(sharp.normals[v], face), 1e-3) << t;
  }
  Mesh round = cube();
  computeSmoothNormals(round, kSmoothAllDeg);  // each corner: the mean of its three faces, the diagonal
  EXPECT_EQ(round.positions.size(), 8u);
  for (size_t v = 0; v < 8; ++v) EXPECT_LT(angleDeg(round.normals[v], round.positions[v] - Vec3{0.5f, 0.5f, 0.5f}), 1e-3);
}

TEST(SmoothNormals, MeshObjectKey) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("conetrace_smooth_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  {
    std::ofstream obj(dir / "tet.obj");
    obj << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
  }
  auto scene = [](const std::string& smooth) {
    return R"({"camera": {"eye": [0, 0, 5], "look_at": [0, 0, 0], "fov": 40}, "image": {"width": 4, "height": 4},
      "materials": {"m": {"diffuse": [1, 1, 1]}},
      "objects": [{"type": "mesh", "file": "tet.obj", "material": "m")" + smooth + "}]}";
  };
  EXPECT_TRUE(parseSceneText(scene(""), "s.json", dir.string()).meshes[0].normals.empty());
  EXPECT_TRUE(parseSceneText(scene(R"(, "smooth_normals": false)"), "s.json", dir.string()).meshes[0].normals.empty());
  EXPECT_EQ(parseSceneText(scene(R"(, "smooth_normals": true)"), "s.json", dir.string()).meshes[0].normals.size(), 4u);
  // The corner tetrahedron's face normals are 90 or 125 degrees apart: a 60 degree crease splits every vertex.
  EXPECT_EQ(parseSceneText(scene(R"(, "smooth_normals": 60)"), "s.json", dir.string()).meshes[0].normals.size(), 12u);
  try {
    parseSceneText(scene(R"(, "smooth_normals": 0)"), "s.json", dir.string());
    FAIL() << "accepted a zero crease angle";
  } catch (const SceneError& e) {
    EXPECT_STREQ(e.what(), "s.json: objects[0].smooth_normals: must be in (0, 180] degrees, got 0");
  }
  EXPECT_THROW(parseSceneText(scene(R"(, "smooth_normals": "yes")"), "s.json", dir.string()), SceneError);
  fs::remove_all(dir);
}
