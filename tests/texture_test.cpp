#include <gtest/gtest.h>

#include <cmath>
#include <optional>

#include "cli_support.h"
#include "io/image_io.h"
#include "materials/texture.h"
#include "render/renderer.h"
#include "scene/obj_reader.h"
#include "scene/scene_json.h"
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

TEST(TexturePlugin, SearchIsBesideTheBinaryThenTheBuildThenTheInstallFolder) {
  TexturePluginLocations where{"", "/opt/ct/bin", "../lib/conetrace/p.so", "/build/plugins/p.so", "/usr/lib/conetrace/p.so"};
  EXPECT_EQ(texturePluginSearchPath(where),
            (std::vector<fs::path>{"/opt/ct/bin/../lib/conetrace/p.so", "/build/plugins/p.so", "/usr/lib/conetrace/p.so"}));
  where.binaryDir.clear();  // dladdr could not name the binary
  EXPECT_EQ(texturePluginSearchPath(where), (std::vector<fs::path>{"/build/plugins/p.so", "/usr/lib/conetrace/p.so"}));
  where.override = "/elsewhere/p.so";
  EXPECT_EQ(texturePluginSearchPath(where), (std::vector<fs::path>{"/elsewhere/p.so"}));
}

// The search as the process runs it: the environment's plugin replaces the search, a file that is no plugin is named
// with the loader's reason, and the build folder's plugin named that way works.
TEST_F(TextureTest, PluginNamedByTheEnvironmentReplacesTheSearch) {
  writeChecker(file("good.png"), 8);
  std::ofstream(file("s.json")) << R"({
  "camera": {"eye": [0, 0, 3], "look_at": [0, 0, 0], "fov": 40}, "image": {"width": 4, "height": 4},
  "materials": {"wood": {"diffuse_texture": "good.png"}}, "ambient": [1, 1, 1],
  "objects": [{"type": "quad", "origin": [-1, -1, 0], "edge1": [2, 0, 0], "edge2": [0, 2, 0], "material": "wood"}]
})";
  auto render = [&](const std::string& plugin) {
    return run("render " + quoted(file("s.json")) + " -o " + quoted(file("out.png")) + " --quiet",
               std::string("export ") + kTexturePluginEnv + "=" + quoted(plugin) + "; ");
  };
  RunResult r = render(file("none.so"));
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("tried '" + file("none.so") + "' (missing)"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("plugins/conetrace_oiio"), std::string::npos) << r.err;  // nothing else was tried
  std::ofstream(file("text.so")) << "not a shared object";
  r = render(file("text.so"));
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("tried '" + file("text.so") + "' ("), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(file("out.png")));
  const fs::path built = fs::path(CONETRACE_BINARY).parent_path() / "plugins" / "conetrace_oiio.so";
  ASSERT_TRUE(fs::exists(built)) << built;
  r = render(built.string());
  EXPECT_EQ(r.exitCode, 0) << r.err;
}

namespace {

/// A 4 x 4 PNG of one colour.
void writeSolid(const std::string& path, Color c) { writeImage(path, Image(4, 4, c)); }

std::string base64(const std::string& in) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  auto byte = [&](size_t i) { return i < in.size() ? uint32_t(uint8_t(in[i])) : 0u; };
  std::string out;
  for (size_t i = 0; i < in.size(); i += 3) {
    const uint32_t v = byte(i) << 16 | byte(i + 1) << 8 | byte(i + 2);
    const size_t chars = std::min<size_t>(in.size() - i, 3) + 1;
    for (size_t c = 0; c < 4; ++c) out += c < chars ? k[(v >> (18 - 6 * c)) & 63] : '=';
  }
  return out;
}

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

/// A scene lit by ambient 1 alone, looking at the two unit quads x in [-1, 0] and [0, 1] (y in [-0.5, 0.5]) of `mesh`.
std::string ambientMeshScene(const std::string& mesh) {
  return std::string(R"({
  "camera": {"eye": [0, 0, 3], "look_at": [0, 0, 0], "fov": 40}, "image": {"width": 8, "height": 4},
  "render": {"spp": 1}, "ambient": [1, 1, 1],
  "objects": [{"type": "mesh", "file": ")") + mesh + R"("}]
})";
}

/// The two quads as 8 positions with texture coordinates and 4 triangles.
const float kQuadPositions[8][3] = {{-1, -0.5f, 0}, {0, -0.5f, 0}, {0, 0.5f, 0}, {-1, 0.5f, 0},
                                    {0, -0.5f, 0},  {1, -0.5f, 0}, {1, 0.5f, 0}, {0, 0.5f, 0}};

/// The rendered colours of the left and right quad of a scene made by ambientMeshScene.
void expectQuadColours(const Scene& s, Color left, Color right) {
  const Image img = renderScene(s, RenderOptions{}).image;
  for (const auto& [seen, expected] : {std::pair{img.at(3, 2), left}, std::pair{img.at(4, 2), right}}) {
    EXPECT_NEAR(seen.r, expected.r, 1e-3);
    EXPECT_NEAR(seen.g, expected.g, 1e-3);
    EXPECT_NEAR(seen.b, expected.b, 1e-3);
  }
}

}  // namespace

// Per-group colours from the MTL (Kd) and the map_Kd texture (times Kd) of the other group.
TEST_F(TextureTest, ObjWithMtlGetsGroupColoursAndItsTexture) {
  writeSolid(file("green.png"), Color(0, 1, 0));
  std::ofstream(file("m.mtl")) << "newmtl red\nKd 1 0 0\nnewmtl tex\nKd 0.5 0.5 0.5\nmap_Kd green.png\n";
  std::ofstream obj(file("m.obj"));
  obj << "mtllib m.mtl\n";
  for (const auto& p : kQuadPositions) obj << "v " << p[0] << " " << p[1] << " " << p[2] << "\n";
  obj << "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n";
  obj << "g left\nusemtl red\nf 1/1 2/2 3/3 4/4\ng right\nusemtl tex\nf 5/1 6/2 7/3 8/4\n";
  obj.close();
  std::ofstream(file("s.json")) << ambientMeshScene("m.obj");
  const Scene s = loadSceneFile(file("s.json"));
  ASSERT_EQ(s.textures.size(), 1u);
  expectQuadColours(s, Color(1, 0, 0), Color(0, 0.5f, 0));
}

// A glTF file with two materials: a base colour factor, and a base colour texture embedded as a data URI (read
// from memory). metallic 0: kd is the base colour.
TEST_F(TextureTest, GltfMaterialsRenderWithTheirColoursAndEmbeddedTexture) {
  writeSolid(file("green.png"), Color(0, 1, 0));
  std::string buffer;
  auto put = [&](const void* p, size_t n) { buffer.append(static_cast<const char*>(p), n); };
  put(kQuadPositions, sizeof kQuadPositions);
  const float uvs[8][2] = {{0, 1}, {1, 1}, {1, 0}, {0, 0}, {0, 1}, {1, 1}, {1, 0}, {0, 0}};
  put(uvs, sizeof uvs);
  const uint16_t indices[6] = {0, 1, 2, 0, 2, 3};
  put(indices, sizeof indices);
  std::ofstream(file("m.gltf")) << R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0, 1]}],
  "nodes": [{"mesh": 0}, {"mesh": 1}],
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 2}, "indices": 4, "material": 0}]},
             {"primitives": [{"attributes": {"POSITION": 1, "TEXCOORD_0": 3}, "indices": 4, "material": 1}]}],
  "materials": [{"pbrMetallicRoughness": {"baseColorFactor": [0, 0, 1, 1], "metallicFactor": 0}},
                {"pbrMetallicRoughness": {"baseColorFactor": [0.5, 0.5, 0.5, 1], "metallicFactor": 0,
                                          "baseColorTexture": {"index": 0}}}],
  "textures": [{"source": 0}],
  "images": [{"uri": "data:image/png;base64,)" << base64(readAll(file("green.png"))) << R"("}],
  "buffers": [{"byteLength": )" << buffer.size() << R"(, "uri": "data:application/octet-stream;base64,)"
                                << base64(buffer) << R"("}],
  "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 96}, {"buffer": 0, "byteOffset": 96, "byteLength": 64},
                  {"buffer": 0, "byteOffset": 160, "byteLength": 12}],
  "accessors": [
    {"bufferView": 0, "byteOffset": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [-1, -0.5, 0], "max": [0, 0.5, 0]},
    {"bufferView": 0, "byteOffset": 48, "componentType": 5126, "count": 4, "type": "VEC3", "min": [0, -0.5, 0], "max": [1, 0.5, 0]},
    {"bufferView": 1, "byteOffset": 0, "componentType": 5126, "count": 4, "type": "VEC2"},
    {"bufferView": 1, "byteOffset": 32, "componentType": 5126, "count": 4, "type": "VEC2"},
    {"bufferView": 2, "byteOffset": 0, "componentType": 5123, "count": 6, "type": "SCALAR"}]
})";
  std::ofstream(file("s.json")) << ambientMeshScene("m.gltf");
  const Scene s = loadSceneFile(file("s.json"));
  ASSERT_EQ(s.textures.size(), 1u);
  EXPECT_TRUE(s.textures[0].bytes != nullptr);
  expectQuadColours(s, Color(0, 0, 1), Color(0, 0.5f, 0));
}

// A texture an OBJ's MTL names outside the mesh's folder is refused; a missing one is named.
TEST_F(TextureTest, MeshTexturesStayInTheMeshFolder) {
  fs::create_directories(m_dir / "mesh");
  writeSolid(file("outside.png"), Color(1));
  std::ofstream(file("mesh/m.mtl")) << "newmtl a\nKd 1 1 1\nmap_Kd ../outside.png\nnewmtl b\nmap_Kd gone.png\n";
  std::ofstream(file("mesh/m.obj")) << "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl a\nf 1 2 3\n";
  std::ofstream(file("s.json")) << ambientMeshScene("mesh/m.obj");
  RunResult r = run("render " + quoted(file("s.json")) + " -o " + quoted(file("out.png")) + " --quiet");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("objects[0].file"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("outside the mesh's folder"), std::string::npos) << r.err;
  std::ofstream(file("mesh/m.mtl")) << "newmtl a\nKd 1 1 1\nmap_Kd gone.png\n";
  r = run("render " + quoted(file("s.json")) + " -o " + quoted(file("out.png")) + " --quiet");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("gone.png', which does not exist"), std::string::npos) << r.err;
}

namespace {

/// A 12 x 8 image at spp 1 of a scene lit by ambient 1 alone, with a checkerboard material and a glossy one (ks 1,
/// exponent 200); `raySamples` glossy rays in rays mode.
struct CheckerScene {
  Scene scene;
  uint32_t checker, glossy;
};
CheckerScene checkerSceneBase(const std::string& png, ReflectionMode mode, const Camera& camera, int raySamples,
                              int maxDepth) {
  Scene s;
  s.camera = camera;
  s.render.width = 12;
  s.render.height = 8;
  s.render.spp = 1;
  s.render.reflections = mode;
  s.render.glossySamples = mode == ReflectionMode::Rays ? raySamples : 16;
  s.render.maxDepth = maxDepth;
  s.ambient = Color(1);
  s.textures.push_back({png, nullptr, {}});
  const uint32_t checker = addMaterial(s, "checker", Color(1));
  s.materials[checker].diffuseTexture = 0;
  const uint32_t glossy = addMaterial(s, "glossy", Color(0), Color(1), 200.0f);
  return {std::move(s), checker, glossy};
}

/// A checkerboard wall seen in a glossy floor from a grazing camera.
Scene checkerInGlossyFloor(const std::string& png, ReflectionMode mode) {
  CheckerScene c = checkerSceneBase(png, mode, Camera{{0, 0.5f, 3}, {0, 0.3f, 0}, {0, 1, 0}, 30}, 1024, 1);
  addQuad(c.scene, {-2, 0, -1}, {4, 0, 0}, {0, 2, 0}, c.checker);
  addQuad(c.scene, {-4, 0, 4}, {8, 0, 0}, {0, 0, -5}, c.glossy);
  return std::move(c.scene);
}

/// The red channel of the image's rows from `firstRow` down (the floor in the checkerboard scenes), row by row.
std::vector<float> rowsFrom(const Image& img, int firstRow) {
  std::vector<float> v;
  for (int y = firstRow; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) v.push_back(img.at(x, y).r);
  return v;
}

/// The RMS difference of two lists of the same length.
double rmsDistance(const std::vector<float>& a, const std::vector<float>& b) {
  double err = 0;
  for (size_t i = 0; i < a.size(); ++i) err += (a[i] - b[i]) * (a[i] - b[i]) / a.size();
  return std::sqrt(err);
}

/// The scene with glossy_buffer and glossy_grid set where given.
Scene withGlossyCones(Scene s, std::optional<int> buffer, std::optional<int> grid) {
  if (buffer) s.render.glossyBuffer = *buffer;
  if (grid) s.render.glossyGrid = *grid;
  return s;
}

}  // namespace

// The floor's reflection of the checkerboard: the cone estimator filters the texture over its shading cells, the
// rays reference over each ray's footprint, both grown from the pixel's; both converge to the lobe's integral of the
// pixel-filtered texture, so the images agree, and both keep the blurred checks (neither averages the texture away
// to its mean).
TEST_F(TextureTest, CheckerboardInAGlossyFloorIsBlurredAsTheRaysReferenceBlursIt) {
  const std::string png = file("checker.png");
  writeChecker(png, 64, 16);  // 4 x 4 checks
  const Image rays = renderScene(checkerInGlossyFloor(png, ReflectionMode::Rays), RenderOptions{}).image;
  const auto floorOf = [](const Image& img) { return rowsFrom(img, img.height / 2 + 1); };
  const std::vector<float> r = floorOf(rays);
  const auto coneFloor = [&](std::optional<int> buffer, std::optional<int> grid) {
    const Scene s = withGlossyCones(checkerInGlossyFloor(png, ReflectionMode::Cone), buffer, grid);
    return floorOf(renderScene(s, RenderOptions{}).image);
  };
  const auto rmse = [&](const std::vector<float>& c) { return rmsDistance(c, r); };
  auto contrast = [](const std::vector<float>& v) {  // standard deviation over the floor
    double mean = 0, var = 0;
    for (float x : v) mean += x / v.size();
    for (float x : v) var += (x - mean) * (x - mean) / v.size();
    return std::sqrt(var);
  };
  const std::vector<float> c = coneFloor(std::nullopt, std::nullopt);
  // Measured at the defaults: 0.020 filtered per shading cell (with the camera pixel's footprint, as the rays
  // start with it); 0.047 without that footprint, 0.084 unfiltered, 0.166 filtered over the whole cone's width.
  EXPECT_LT(rmse(c), 0.03);
  EXPECT_GT(contrast(r), 0.1);  // the reflection still shows the checks
  EXPECT_NEAR(contrast(c), contrast(r), 0.1 * contrast(r));
  // Converging: 0.026 at glossy_buffer 24 / glossy_grid 4, 0.0028 at 96 / 16 (without the pixel's footprint the
  // error stayed at 0.03-0.05 for every grid).
  const double coarse = rmse(coneFloor(24, 4)), fine = rmse(coneFloor(96, 16));
  EXPECT_LT(fine, 0.3 * coarse);
  EXPECT_LT(fine, 0.006);
}

TEST(TextureCoordinates, PlyUvAndStAreReadAsSAndOneMinusT) {
  for (const char* names : {"u v", "s t"}) {
    const std::string n(names);
    const std::string ply = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                            "property float z\nproperty float " + n.substr(0, 1) + "\nproperty float " + n.substr(2) +
                            "\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                            "0 0 0 0.25 0\n1 0 0 1 0.25\n0 1 0 0 1\n3 0 1 2\n";
    const RawMesh m = parsePly(ply);
    ASSERT_EQ(m.uvs.size(), 3u) << names;
    EXPECT_FLOAT_EQ(m.uvs[0].x, 0.25f);
    EXPECT_FLOAT_EQ(m.uvs[0].y, 1.0f);
    EXPECT_FLOAT_EQ(m.uvs[1].y, 0.75f);
    EXPECT_FLOAT_EQ(m.uvs[2].y, 0.0f);
  }
}

TEST(TextureCoordinates, ObjVtIsReadPerCornerAndABadIndexIsLocated) {
  const RawMesh m = parseObj("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0.5 0.25\nvt 1\nf 1/1 2/2 3/1\n");
  ASSERT_EQ(m.uvs.size(), 3u);
  EXPECT_FLOAT_EQ(m.uvs[0].x, 0.5f);
  EXPECT_FLOAT_EQ(m.uvs[0].y, 0.75f);
  EXPECT_FLOAT_EQ(m.uvs[1].x, 1.0f);
  EXPECT_FLOAT_EQ(m.uvs[1].y, 1.0f);  // v defaults to 0
  EXPECT_TRUE(parseObj("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2 3\n").uvs.empty());  // not every corner has one
  try {
    parseObj("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/2 2/1 3/1\n");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "line 5: texture coordinate index 2 out of range (1 defined before this line)");
  }
}

namespace {

/// The checkerboard behind the camera, seen in a glossy floor through a glossy wall in front: the floor's pixels show
/// it at the second bounce.
Scene checkerTwoBouncesAway(const std::string& png, ReflectionMode mode) {
  CheckerScene c = checkerSceneBase(png, mode, Camera{{0, 0.5f, 3}, {0, 0.2f, 0}, {0, 1, 0}, 30}, 8192, 2);
  addQuad(c.scene, {-3, 0, 5}, {0, 3, 0}, {6, 0, 0}, c.checker);
  addQuad(c.scene, {-4, 0, 4}, {8, 0, 0}, {0, 0, -5}, c.glossy);
  addQuad(c.scene, {-4, 0, -1}, {8, 0, 0}, {0, 4, 0}, c.glossy);
  return std::move(c.scene);
}

}  // namespace

// The same at the second bounce: a secondary cone's cells add the footprint of the region it starts from, as the
// second ray's footprint grows from the first's (each second ray filtering over its share of the lobe among all the
// first bounce's paths), so the floor's image of the checks converges to the rays'.
TEST_F(TextureTest, CheckerboardTwoGlossyBouncesAwayConvergesToTheRays) {
  const std::string png = file("checker.png");
  writeChecker(png, 64, 16);
  const auto floorOf = [](const Image& img) { return rowsFrom(img, img.height / 2 + 2); };
  const auto rays = [&](uint64_t seed) {
    Scene s = checkerTwoBouncesAway(png, ReflectionMode::Rays);
    s.render.seed = seed;
    return floorOf(renderScene(s, RenderOptions{}).image);
  };
  const std::vector<float> r = rays(0), r2 = rays(1);
  const auto rmse = [&](std::optional<int> buffer, std::optional<int> grid) {
    const Scene s = withGlossyCones(checkerTwoBouncesAway(png, ReflectionMode::Cone), buffer, grid);
    return rmsDistance(floorOf(renderScene(s, RenderOptions{}).image), r);
  };
  // The reference's own noise: two seeds are sqrt(2) times it apart.
  const double noise = rmsDistance(r, r2) / std::sqrt(2.0);
  const double coarse = rmse(16, 2), dflt = rmse(std::nullopt, std::nullopt), fine = rmse(96, 16);
  std::printf("floor RMSE against 8192 rays (their own noise %.4f): grid 16/2 %.4f, defaults %.4f, 96/16 %.4f\n",
              noise, coarse, dflt, fine);
  EXPECT_LT(dflt, coarse);
  EXPECT_LT(fine, 0.3 * coarse);
  // What is left beside the reference's noise, sqrt(fine^2 - noise^2), stays below 1.7 times that noise (0.0045
  // against 0.0044 measured).
  EXPECT_LT(fine, 2 * noise);
}
