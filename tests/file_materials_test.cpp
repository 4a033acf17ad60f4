// Materials from model files: the roughness mapping, an OBJ with an MTL rendered with its per-group colours.
#include "scene/file_materials.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "render/renderer.h"
#include "scene/mesh_topology.h"
#include "scene/scene_json.h"

using namespace ct;
namespace fs = std::filesystem;

TEST(FileMaterials, RoughnessToPhongExponentFollowsWalter2007) {
  EXPECT_FALSE(phongExponentFromRoughness(0).has_value());  // a mirror
  EXPECT_FLOAT_EQ(*phongExponentFromRoughness(0.5f), 2 / 0.0625f - 2);  // alpha = r^2 = 0.25: 30
  EXPECT_NEAR(*phongExponentFromRoughness(0.3f), 2 / (0.09 * 0.09) - 2, 1e-2);
  EXPECT_FLOAT_EQ(*phongExponentFromRoughness(1), 1);  // 2/1 - 2 = 0, raised to the smallest exponent, 1
  EXPECT_FLOAT_EQ(*phongExponentFromRoughness(7), 1);  // clamped to [0, 1]
}

namespace {

class ObjWithMtl : public ::testing::Test {
 protected:
  void SetUp() override {
    m_dir = fs::temp_directory_path() / ("conetrace_mtl_" + std::to_string(::getpid()));
    fs::create_directories(m_dir);
    // Two unit squares in z = 0, side by side: x in [-1, 0] uses 'red', x in [0, 1] 'blue'.
    std::ofstream(m_dir / "two.mtl") << "newmtl red\nKd 0.8 0.1 0.1\nKs 0 0 0\n"
                                        "newmtl blue\nKd 0.1 0.2 0.7\nKs 0.3 0.3 0.3\nNs 50\n";
    std::ofstream(m_dir / "two.obj") << "mtllib two.mtl\n"
                                        "v -1 -0.5 0\nv 0 -0.5 0\nv 0 0.5 0\nv -1 0.5 0\nv 1 -0.5 0\nv 1 0.5 0\n"
                                        "g left\nusemtl red\nf 1 2 3\nf 1 3 4\n"
                                        "g right\nusemtl blue\nf 2 5 6\nf 2 6 3\n";
  }
  void TearDown() override { fs::remove_all(m_dir); }

  /// Lit by ambient light only, against a black background: a pixel is exactly kd (reflections see black).
  Scene scene(const std::string& materialKey) const {
    return parseSceneText(R"({"camera": {"eye": [0, 0, 4], "look_at": [0, 0, 0], "fov": 30},
      "image": {"width": 16, "height": 8}, "render": {"spp": 1}, "ambient": [1, 1, 1],
      "materials": {"grey": {"diffuse": [0.5, 0.5, 0.5]}},
      "objects": [{"type": "mesh", "file": "two.obj")" + materialKey + "}]}",
                          "s.json", m_dir.string());
  }
  fs::path m_dir;
};

}  // namespace

TEST_F(ObjWithMtl, PerGroupMaterialsAreMapped) {
  const Scene s = scene("");
  ASSERT_EQ(s.meshes.size(), 2u);  // one object per material used
  ASSERT_EQ(s.materials.size(), 3u);  // grey, then the file's two
  const Material& red = s.materials[s.meshes[0].material];
  const Material& blue = s.materials[s.meshes[1].material];
  EXPECT_EQ(red.name, "two.obj:red");
  EXPECT_EQ(red.diffuse, Color(0.8f, 0.1f, 0.1f));
  EXPECT_EQ(red.type(), Material::Type::Lambert);
  EXPECT_EQ(blue.diffuse, Color(0.1f, 0.2f, 0.7f));
  EXPECT_EQ(blue.specular, Color(0.3f, 0.3f, 0.3f));
  EXPECT_EQ(blue.exponent, 50.0f);
  EXPECT_EQ(s.meshes[0].objectIndex, 0);
  EXPECT_EQ(s.meshes[1].objectIndex, 0);
  EXPECT_EQ(s.meshes[0].triangles.size() + s.meshes[1].triangles.size(), 4u);
  // Parts keep bit-identical copies of their shared edge's vertices, so they meet without a gap, and are parts of
  // one surface (whose shapes share its topology: the edge between them is no border).
  EXPECT_EQ(s.meshes[0].positions[1], s.meshes[1].positions[0]);
  EXPECT_GE(s.meshes[0].surface, 0);
  EXPECT_EQ(s.meshes[1].surface, s.meshes[0].surface);
  EXPECT_EQ(meshSurfaces(s), (std::vector<std::vector<size_t>>{{0, 1}}));

  // A `material` key still overrides the file's materials: one merged object.
  const Scene merged = scene(R"(, "material": "grey")");
  ASSERT_EQ(merged.meshes.size(), 1u);
  EXPECT_EQ(merged.materials.size(), 1u);
  // Two objects naming the file are two surfaces.
  const Scene twice = scene(R"(}, {"type": "mesh", "file": "two.obj")");
  ASSERT_EQ(twice.meshes.size(), 4u);
  EXPECT_EQ(meshSurfaces(twice).size(), 2u);
}

TEST_F(ObjWithMtl, RendersEachGroupInItsColourInEveryMode) {
  for (ShadowMode shadows : {ShadowMode::Hard, ShadowMode::Rays, ShadowMode::Cone})
    for (ReflectionMode reflections : {ReflectionMode::Mirror, ReflectionMode::Rays, ReflectionMode::Cone}) {
      Scene s = scene("");
      s.render.shadows = shadows;
      s.render.reflections = reflections;
      const Image img = renderScene(s, RenderOptions{}).image;
      const Color left = img.at(5, 4), right = img.at(10, 4);
      const std::string mode = std::string(toString(shadows)) + "/" + toString(reflections);
      EXPECT_NEAR(left.r, 0.8f, 1e-6) << mode;
      EXPECT_NEAR(left.g, 0.1f, 1e-6) << mode;
      EXPECT_NEAR(left.b, 0.1f, 1e-6) << mode;
      EXPECT_NEAR(right.r, 0.1f, 1e-6) << mode;
      EXPECT_NEAR(right.g, 0.2f, 1e-6) << mode;
      EXPECT_NEAR(right.b, 0.7f, 1e-6) << mode;
    }
}

TEST_F(ObjWithMtl, GlossyFileMaterialReflectsTheOtherPartAlikeInConeAndRayModes) {
  // A glossy floor part reflecting an orange wall part of the same file, under ambient light and a grey sky.
  std::ofstream(m_dir / "room.mtl") << "newmtl shiny\nKd 0.1 0.1 0.1\nKs 0.6 0.6 0.6\nNs 40\n"
                                       "newmtl orange\nKd 0.7 0.4 0.1\n";
  std::ofstream(m_dir / "room.obj") << "mtllib room.mtl\n"
                                       "v -3 0 -3\nv 3 0 -3\nv 3 0 3\nv -3 0 3\nv -3 3 -3\nv 3 3 -3\n"
                                       "g floor\nusemtl shiny\nf 1 4 3\nf 1 3 2\n"
                                       "g wall\nusemtl orange\nf 1 2 6\nf 1 6 5\n";
  auto render = [&](ReflectionMode mode) {
    Scene s = parseSceneText(R"({"camera": {"eye": [0, 1.5, 4], "look_at": [0, 0.5, -1], "fov": 45},
      "image": {"width": 24, "height": 16}, "render": {"spp": 4, "glossy_samples": 256},
      "background": [0.2, 0.2, 0.2], "ambient": [1, 1, 1],
      "objects": [{"type": "mesh", "file": "room.obj"}]})", "s.json", m_dir.string());
    s.render.reflections = mode;
    return renderScene(s, RenderOptions{}).image;
  };
  const Image rays = render(ReflectionMode::Rays), cone = render(ReflectionMode::Cone);
  // Floor pixels (bottom rows): kd * ambient = 0.1 plus ks times the reflected wall (orange) and sky (grey).
  double sumRays = 0, sumCone = 0, worst = 0;
  int n = 0;
  for (int y = 12; y < 16; ++y)
    for (int x = 4; x < 20; ++x) {
      const Color r = rays.at(x, y), c = cone.at(x, y);
      EXPECT_GT(r.r, r.b + 0.05f) << "the orange wall is not seen in the floor at " << x << "," << y;
      sumRays += r.r, sumCone += c.r, ++n;
      worst = std::max(worst, double(std::fabs(r.r - c.r)));
    }
  // Measured: red means 0.4166 (rays, 256 glossy samples) and 0.4177 (cone), worst pixel difference 0.0043.
  EXPECT_NEAR(sumCone / n, sumRays / n, 0.01 * sumRays / n);
  EXPECT_LT(worst, 0.02);
}

TEST_F(ObjWithMtl, FilesWithoutMaterialsAreGreyDiffuse) {
  // PLY has no materials; assimp's stand-in for it is white diffuse and white specular, replaced by grey 0.6.
  fs::copy_file(fs::path(CONETRACE_TEST_DATA) / "square_normals.ply", m_dir / "square.ply");
  const Scene s = parseSceneText(R"({"camera": {"eye": [0, 0, 4], "look_at": [0, 0, 0], "fov": 30},
      "image": {"width": 4, "height": 4}, "objects": [{"type": "mesh", "file": "square.ply"}]})", "s.json", m_dir.string());
  ASSERT_EQ(s.meshes.size(), 1u);
  const Material& m = s.materials[s.meshes[0].material];
  EXPECT_EQ(m.diffuse, Color(kFileDefaultDiffuse));
  EXPECT_EQ(m.type(), Material::Type::Lambert);
}
