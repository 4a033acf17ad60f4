#include <gtest/gtest.h>

#include <cmath>

#include "cli_support.h"
#include "io/image_io.h"
#include "materials/texture.h"
#include "render/renderer.h"
#include "test_scenes.h"

using namespace ct;
using namespace ct::test;

namespace {

/// An n x n PNG of one-texel black and white checks (sRGB 0 and 255: linear 0 and 1, mean 0.5).
void writeChecker(const std::string& path, int n, int check = 1) {
  Image img(n, n);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) img.at(x, y) = Color(((x / check + y / check) % 2) ? 1.0f : 0.0f);
  writeImage(path, img);
}

class TextureTest : public CliTest {};

/// A scene lit only by ambient 1: every pixel shows kd, the filtered texture.
Scene ambientQuad(const std::string& texture, Camera camera) {
  Scene s;
  s.camera = camera;
  s.render.width = s.render.height = 16;
  s.render.spp = 1;
  s.ambient = Color(1);
  s.textures.push_back({texture, nullptr, {}});
  const uint32_t m = addMaterial(s, "checker", Color(1));
  s.materials[m].diffuseTexture = 0;
  addQuad(s, {-1, -1, 0}, {2, 0, 0}, {0, 2, 0}, m);
  return s;
}

double meanAbsDeviation(const Image& img, float target) {
  double sum = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) sum += std::fabs(img.at(x, y).r - target);
  return sum / (img.width * img.height);
}

}  // namespace

TEST_F(TextureTest, PointLookupGivesTheTexelAndAWideFootprintTheMean) {
  const std::string png = file("checker.png");
  writeChecker(png, 64);
  const std::vector<TextureSource> sources{{png, nullptr, {}}};
  ASSERT_EQ(textureProblem(sources[0]), "");
  const TextureLookup lookup(sources);
  const float c = 0.5f / 64;  // centre of texel (0, 0): black; texel (1, 0): white
  EXPECT_NEAR(lookup.lookup(0, {{c, c}, {}, {}}).r, 0.0f, 1e-4);
  EXPECT_NEAR(lookup.lookup(0, {{3 * c, c}, {}, {}}).g, 1.0f, 1e-4);
  // Periodic outside [0, 1].
  EXPECT_NEAR(lookup.lookup(0, {{1 + 3 * c, c}, {}, {}}).b, 1.0f, 1e-4);
  // A footprint of 8 x 8 texels averages linear values: 0.5, not the 0.214 of averaging sRGB codes.
  EXPECT_NEAR(lookup.lookup(0, {{0.5f, 0.5f}, {8.0f / 64, 0}, {0, 8.0f / 64}}).r, 0.5f, 0.01);
  EXPECT_NEAR(lookup.lookup(0, {{0.5f, 0.5f}, {1, 0}, {0, 1}}).r, 0.5f, 0.01);
}

// 256 one-texel checks across a quad that fills 16 pixels: each pixel covers 16 x 16 texels. Filtered by the
// pixel's footprint every pixel is the mean 0.5; a point sample per pixel would give 0 or 1 (aliasing).
TEST_F(TextureTest, CheckerboardAtADistanceConvergesToItsMeanWithoutAliasing) {
  const std::string png = file("checker.png");
  writeChecker(png, 256);
  const float halfFov = std::atan(1.0f / 3);  // the quad (2 wide) exactly fills the view from 3 away
  Scene s = ambientQuad(png, Camera{{0, 0, 3}, {0, 0, 0}, {0, 1, 0}, 2 * halfFov * 180 / kPi});
  for (Vec3& p : s.meshes[0].positions) p += Vec3(1.0f / 256, 1.0f / 256, 0);  // pixel centres on texel centres
  const Image img = renderScene(s, RenderOptions{}).image;
  EXPECT_LT(meanAbsDeviation(img, 0.5f), 0.02);
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) EXPECT_NEAR(img.at(x, y).r, 0.5f, 0.06) << x << "," << y;
}

// The same checkerboard as a floor seen at a grazing angle: the footprint is long along the view (anisotropic),
// and still every pixel is near the mean, with no moire.
TEST_F(TextureTest, ObliqueCheckerboardIsFilteredAnisotropically) {
  const std::string png = file("checker.png");
  writeChecker(png, 256);
  Scene s = ambientQuad(png, Camera{{0, 0.6f, 2.2f}, {0, 0, -0.2f}, {0, 1, 0}, 40});
  s.meshes[0] = {};
  addQuad(s, {-4, 0, 4}, {8, 0, 0}, {0, 0, -8}, 0);
  std::swap(s.meshes.front(), s.meshes.back());
  s.meshes.pop_back();
  const Image img = renderScene(s, RenderOptions{}).image;
  double worst = 0;
  for (int y = img.height / 2; y < img.height; ++y)  // the floor's half of the image
    for (int x = 0; x < img.width; ++x) worst = std::max(worst, double(std::fabs(img.at(x, y).r - 0.5f)));
  EXPECT_LT(worst, 0.1);
}

// Supersampling without filtering converges to the same mean: the footprint shrinks with the strata (1/sqrt(spp)).
TEST_F(TextureTest, MoreSamplesPerPixelKeepTheMean) {
  const std::string png = file("checker.png");
  writeChecker(png, 256, 4);
  const float halfFov = std::atan(1.0f / 3);
  Scene s = ambientQuad(png, Camera{{0, 0, 3}, {0, 0, 0}, {0, 1, 0}, 2 * halfFov * 180 / kPi});
  s.render.width = s.render.height = 4;  // 64 x 64 texels (16 x 16 checks) per pixel
  s.render.spp = 64;
  const Image img = renderScene(s, RenderOptions{}).image;
  EXPECT_LT(meanAbsDeviation(img, 0.5f), 0.01);
}

TEST_F(TextureTest, BadTexturesGiveLocatedMessagesAndExit2) {
  auto scene = [&](const std::string& texture) {
    std::ofstream(file("s.json")) << R"({
  "camera": {"eye": [0, 0, 3], "look_at": [0, 0, 0], "fov": 40}, "image": {"width": 4, "height": 4},
  "materials": {"plain": {"diffuse": [0.5, 0.5, 0.5]}, "wood": {"diffuse_texture": ")" << texture << R"("}},
  "lights": [{"type": "point", "position": [0, 0, 3], "intensity": [1, 1, 1]}],
  "objects": [{"type": "quad", "origin": [-1, -1, 0], "edge1": [2, 0, 0], "edge2": [0, 2, 0], "material": "wood"}]
})";
    return run("render " + quoted(file("s.json")) + " -o " + quoted(file("out.png")) + " --quiet");
  };
  RunResult r = scene("missing.png");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("materials.wood.diffuse_texture"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("missing.png': no such file"), std::string::npos) << r.err;
  std::ofstream(file("notimage.png")) << "this is not a PNG";
  r = scene("notimage.png");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("is not a readable image"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(file("out.png")));
  writeChecker(file("good.png"), 8);
  r = scene("good.png");
  EXPECT_EQ(r.exitCode, 0) << r.err;
}
