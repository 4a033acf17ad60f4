// glTF scenes: a file made here (camera and lights in a node hierarchy, three materials) renders with the file's
// camera, light and colours.
#include "scene/gltf_scene.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstring>

#include "cli_support.h"
#include "io/image_io.h"
#include "render/camera.h"
#include "render/renderer.h"
#include "scene/mesh_topology.h"
#include "scene/scene_json.h"

using namespace ct;
using namespace ct::test;
using Json = nlohmann::json;

namespace {

constexpr double kDeg = kPiD / 180;

/// Quads and a triangle in one binary buffer; accessors for positions (VEC3 float) and indices (SCALAR u16).
struct BufferBuilder {
  std::string bytes;
  Json bufferViews = Json::array(), accessors = Json::array();
  int add(const std::vector<float>& v, bool vec3) {
    const size_t offset = bytes.size();
    if (vec3) {
      bytes.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(float));
    } else {
      for (float f : v) {
        const auto i = static_cast<uint16_t>(f);
        bytes.append(reinterpret_cast<const char*>(&i), 2);
      }
      while (bytes.size() % 4) bytes.push_back('\0');
    }
    bufferViews.push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", bytes.size() - offset}});
    Json a = {{"bufferView", bufferViews.size() - 1}, {"count", vec3 ? v.size() / 3 : v.size()},
              {"componentType", vec3 ? 5126 : 5123}, {"type", vec3 ? "VEC3" : "SCALAR"}};
    if (vec3) {
      std::vector<float> lo(3, INFINITY), hi(3, -INFINITY);
      for (size_t i = 0; i < v.size(); ++i) lo[i % 3] = std::min(lo[i % 3], v[i]), hi[i % 3] = std::max(hi[i % 3], v[i]);
      a["min"] = lo;
      a["max"] = hi;
    }
    accessors.push_back(a);
    return int(accessors.size() - 1);
  }
};

Json quatX(double deg) { return {std::sin(deg * kDeg / 2), 0, 0, std::cos(deg * kDeg / 2)}; }

/// The test file: floor (y = 0, red), wall (z = -3 via a parent node, green, emissive), a gold chip out of view
/// (an unnamed material: assimp gives it no name property);
/// camera at (0, 2, 6) pitched down 15 degrees (a child of a node at (0, 1, 0)); a point light at (0, 3, -1)
/// (same parent); a directional light (node rotated -60 degrees about x) and a spot light at (1, 3, 0).
void writeTestGltf(const fs::path& dir, bool withCamera) {
  BufferBuilder b;
  Json meshes = Json::array();
  auto addMesh = [&](const std::vector<float>& p, const std::vector<float>& idx, int material) {
    const int pos = b.add(p, true), ind = b.add(idx, false);
    meshes.push_back({{"primitives", {{{"attributes", {{"POSITION", pos}}}, {"indices", ind}, {"material", material}}}}});
  };
  addMesh({-4, 0, -4, 4, 0, -4, 4, 0, 4, -4, 0, 4}, {0, 3, 2, 0, 2, 1}, 0);  // floor
  addMesh({-4, 0, -2, 4, 0, -2, 4, 4, -2, -4, 4, -2}, {0, 1, 2, 0, 2, 3}, 1);  // wall, moved to z = -3 by its parent
  addMesh({0, 0, 20, 0.1f, 0, 20, 0, 0.1f, 20}, {0, 1, 2}, 2);               // chip behind the camera
  std::ofstream(dir / "scene.bin", std::ios::binary) << b.bytes;

  Json nodes = Json::array();
  nodes.push_back({{"name", "rig"}, {"translation", {0, 1, 0}}, {"children", {1, 2}}});
  nodes.push_back({{"name", "cam"}, {"translation", {0, 1, 6}}, {"rotation", quatX(-15)}});
  nodes.push_back({{"name", "lamp"}, {"translation", {0, 2, -1}}, {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}});
  nodes.push_back({{"name", "sunNode"}, {"rotation", quatX(-60)}, {"extensions", {{"KHR_lights_punctual", {{"light", 1}}}}}});
  nodes.push_back({{"name", "spotNode"}, {"translation", {1, 3, 0}}, {"extensions", {{"KHR_lights_punctual", {{"light", 2}}}}}});
  nodes.push_back({{"name", "floorNode"}, {"mesh", 0}});
  nodes.push_back({{"name", "wallParent"}, {"translation", {0, 0, -1}}, {"children", {7}}});
  nodes.push_back({{"name", "wallNode"}, {"mesh", 1}});
  nodes.push_back({{"name", "chipNode"}, {"mesh", 2}});
  if (withCamera) nodes[1]["camera"] = 0;

  Json gltf = {
      {"asset", {{"version", "2.0"}}},
      {"extensionsUsed", {"KHR_lights_punctual"}},
      {"scene", 0},
      {"scenes", {{{"nodes", {0, 3, 4, 5, 6, 8}}}}},
      {"nodes", nodes},
      {"meshes", meshes},
      {"buffers", {{{"uri", "scene.bin"}, {"byteLength", b.bytes.size()}}}},
      {"bufferViews", b.bufferViews},
      {"accessors", b.accessors},
      {"materials",
       {{{"name", "floorRed"}, {"pbrMetallicRoughness", {{"baseColorFactor", {0.8, 0.2, 0.1, 1}}, {"metallicFactor", 0}, {"roughnessFactor", 1}}}},
        {{"name", "wallGreen"}, {"pbrMetallicRoughness", {{"baseColorFactor", {0.2, 0.6, 0.3, 1}}, {"metallicFactor", 0}}},
         {"emissiveFactor", {0.5, 0.25, 0}}},
        {{"pbrMetallicRoughness", {{"baseColorFactor", {0.9, 0.8, 0.5, 1}}, {"metallicFactor", 1}, {"roughnessFactor", 0.5}}}}}},
      {"extensions",
       {{"KHR_lights_punctual",
         {{"lights",
           {{{"name", "lamp"}, {"type", "point"}, {"color", {1, 0.5, 0.25}}, {"intensity", 20}},
            {{"name", "sun"}, {"type", "directional"}, {"intensity", 3}},
            {{"name", "spot"}, {"type", "spot"}, {"intensity", 5}, {"spot", {{"outerConeAngle", 0.6}}}}}}}}}}};
  if (withCamera)
    gltf["cameras"] = {{{"name", "cam"}, {"type", "perspective"},
                        {"perspective", {{"yfov", 0.7}, {"aspectRatio", 1.5}, {"znear", 0.1}}}}};
  std::ofstream(dir / "scene.gltf") << gltf.dump(1);
}

class GltfScene : public CliTest {};

/// Unoccluded radiance of a diffuse point p (normal n) under the test's light: kd/pi * I cos / d^2, plus L_e.
Color expectedRadiance(const Vec3& p, const Vec3& n, const Color& kd, const Color& emission) {
  const Vec3 toLight = Vec3{0, 3, -1} - p;
  const float d2 = lengthSquared(toLight);
  const float cosine = dot(n, toLight) / std::sqrt(d2);
  return emission + kd * Color(20, 10, 5) * (kInvPi * cosine / d2);
}

void expectNear(const Color& got, const Color& want, double rel, const std::string& what) {
  EXPECT_NEAR(got.r, want.r, rel * want.maxComponent()) << what;
  EXPECT_NEAR(got.g, want.g, rel * want.maxComponent()) << what;
  EXPECT_NEAR(got.b, want.b, rel * want.maxComponent()) << what;
}

}  // namespace

TEST_F(GltfScene, TakesTheFilesCameraLightsAndMaterials) {
  writeTestGltf(m_dir, true);
  const Scene s = loadGltfScene(file("scene.gltf"), {});
  // Camera: the child node's translation after its parent's, looking down -z pitched by -15 degrees.
  EXPECT_NEAR(s.camera.eye.x, 0, 1e-5);
  EXPECT_NEAR(s.camera.eye.y, 2, 1e-5);
  EXPECT_NEAR(s.camera.eye.z, 6, 1e-5);
  const Vec3 forward = normalize(s.camera.lookAt - s.camera.eye);
  EXPECT_NEAR(forward.y, -std::sin(15 * kDeg), 1e-5);
  EXPECT_NEAR(forward.z, -std::cos(15 * kDeg), 1e-5);
  EXPECT_NEAR(s.camera.fovDeg, 0.7 / kDeg, 1e-3);
  EXPECT_EQ(s.render.width, 640);
  EXPECT_EQ(s.render.height, 427);  // 640 / 1.5

  // The point light, as a small sphere light of the same intensity; the directional light as a sun, the spot as a
  // spot of the same radius (assimp names lights after their nodes).
  ASSERT_EQ(s.lights.size(), 3u);
  const Light& l = s.lights[0];
  EXPECT_EQ(l.type, Light::Type::Sphere);
  EXPECT_NEAR(l.position.y, 3, 1e-5);
  EXPECT_NEAR(l.position.z, -1, 1e-5);
  EXPECT_NEAR(l.power.r * kPi * l.radius * l.radius, 20, 1e-3);
  EXPECT_NEAR(l.power.b * kPi * l.radius * l.radius, 5, 1e-3);
  const Light& sun = s.lights[1];
  EXPECT_EQ(sun.type, Light::Type::Sun);
  EXPECT_NEAR(sun.direction.y, -std::sin(60 * kDeg), 1e-5);  // glTF's -z turned by the node
  EXPECT_NEAR(sun.direction.z, -std::cos(60 * kDeg), 1e-5);
  EXPECT_EQ(sun.angleDeg, kGltfSunAngularDiameterDeg);
  EXPECT_NEAR(sun.power.g, 3, 1e-5);
  const Light& spot = s.lights[2];
  EXPECT_EQ(spot.type, Light::Type::Spot);
  EXPECT_NEAR(spot.position.x, 1, 1e-5);
  EXPECT_NEAR(spot.direction.z, -1, 1e-5);
  EXPECT_NEAR(spot.angleDeg, 0.6 / kDeg, 1e-3);
  EXPECT_NEAR(spot.falloffDeg, 0.6 / kDeg, 1e-3);  // innerConeAngle 0: the falloff spans the whole cone
  EXPECT_EQ(spot.radius, l.radius);
  EXPECT_NEAR(spot.power.r, 5, 1e-4);
  EXPECT_TRUE(s.warnings.empty()) << s.warnings[0];

  // Materials, one object per material; the wall is moved by its parent node.
  ASSERT_EQ(s.meshes.size(), 3u);
  const Material& floor = s.materials[s.meshes[0].material];
  const Material& wall = s.materials[s.meshes[1].material];
  const Material& gold = s.materials[s.meshes[2].material];
  EXPECT_EQ(floor.name, "scene.gltf:floorRed");
  EXPECT_EQ(floor.diffuse, Color(0.8f, 0.2f, 0.1f));
  EXPECT_EQ(floor.type(), Material::Type::Lambert);
  EXPECT_EQ(wall.emission, Color(0.5f, 0.25f, 0));
  EXPECT_EQ(gold.diffuse, Color(0));
  EXPECT_EQ(gold.specular, Color(0.9f, 0.8f, 0.5f));
  EXPECT_FLOAT_EQ(*gold.exponent, 30);  // 2 / 0.5^4 - 2
  for (const Vec3& p : s.meshes[1].positions) EXPECT_EQ(p.z, -3.0f);
}

TEST_F(GltfScene, RendersWithTheFilesCameraLightAndColours) {
  writeTestGltf(m_dir, true);
  Scene s = loadGltfScene(file("scene.gltf"), {99, std::nullopt});
  ASSERT_EQ(s.render.height, 66);
  s.render.spp = 4;
  ASSERT_EQ(s.lights.size(), 3u);
  s.lights.resize(1);  // the point light alone: the file's sun and spot (lights 1, 2) are checked as data above
  const PinholeCamera cam(s.camera, s.render.width, s.render.height);
  // The centre pixel's ray meets the floor; a pixel higher up meets the wall (z = -3).
  const Ray toFloor = cam.generateRay(49.5f, 33.5f);
  const Vec3 floorHit = toFloor.origin + toFloor.dir * (-toFloor.origin.y / toFloor.dir.y);
  const Ray toWall = cam.generateRay(49.5f, 6.5f);
  const Vec3 wallHit = toWall.origin + toWall.dir * ((-3 - toWall.origin.z) / toWall.dir.z);
  ASSERT_GT(wallHit.y, 0.5f);
  const Color wantFloor = expectedRadiance(floorHit, {0, 1, 0}, {0.8f, 0.2f, 0.1f}, {});
  const Color wantWall = expectedRadiance(wallHit, {0, 0, 1}, {0.2f, 0.6f, 0.3f}, {0.5f, 0.25f, 0});
  for (ShadowMode mode : {ShadowMode::Hard, ShadowMode::Cone, ShadowMode::Rays}) {
    s.render.shadows = mode;
    const Image img = renderScene(s, RenderOptions{}).image;
    // Nothing blocks the light: hard and cone are exact up to the pixel's footprint, rays converge. Measured
    // relative errors: floor -0.065 % (hard, cone), -0.074 % (rays); wall below 0.015 %.
    const double tolerance = mode == ShadowMode::Rays ? 0.005 : 0.002;
    expectNear(img.at(49, 33), wantFloor, tolerance, std::string("floor, ") + toString(mode));
    expectNear(img.at(49, 6), wantWall, tolerance, std::string("wall, ") + toString(mode));
  }
}

TEST_F(GltfScene, WithoutACameraTheViewFramesTheBounds) {
  writeTestGltf(m_dir, false);
  const Scene s = loadGltfScene(file("scene.gltf"), {200, 100});
  // Bounds: x in [-4, 4], y in [0, 4], z in [-4, 20]; centre (0, 2, 8).
  EXPECT_NEAR(s.camera.lookAt.y, 2, 1e-5);
  EXPECT_NEAR(s.camera.lookAt.z, 8, 1e-5);
  const float radius = 0.5f * length(Vec3{8, 4, 24});
  const float distance = length(s.camera.eye - s.camera.lookAt);
  EXPECT_NEAR(distance, radius / std::sin(20 * kDeg), 1e-3 * distance);  // vertical half-angle 20 deg is the limit
  EXPECT_GT(s.camera.eye.z, s.camera.lookAt.z);  // from glTF's front, +z
}

TEST_F(GltfScene, SizeFlagsKeepTheCamerasAspectAlsoThroughAJsonImport) {
  writeTestGltf(m_dir, true);
  std::ofstream(file("imports.json")) << R"({"import": "scene.gltf"})";
  std::ofstream(file("sized.json")) << R"({"import": "scene.gltf", "image": {"width": 30, "height": 30}})";
  const auto size = [&](const std::string& scene, const std::string& flags) {
    const RunResult r = run("render " + quoted(file(scene)) + flags + " -q --spp 1 -o " + quoted(file("s.png")));
    EXPECT_EQ(r.exitCode, 0) << r.err;
    const Image img = readImage(file("s.png"));
    return std::pair(img.width, img.height);
  };
  EXPECT_EQ(size("imports.json", " --width 60"), std::pair(60, 40));  // the camera's aspect ratio 1.5
  EXPECT_EQ(size("imports.json", " --height 20"), std::pair(30, 20));
  EXPECT_EQ(size("scene.gltf", " --height 20"), std::pair(30, 20));
  EXPECT_EQ(size("sized.json", " --width 60"), std::pair(60, 30));  // the JSON's size: one side changes
}

TEST_F(GltfScene, RenderCommandTakesGltfAndWarnsOnce) {
  writeTestGltf(m_dir, true);
  {  // an extension we do not read, for the warning
    std::ifstream in(file("scene.gltf"));
    Json g = Json::parse(in);
    g["extensionsUsed"].push_back("KHR_xmp_json_ld");
    std::ofstream(file("scene.gltf")) << g.dump(1);
  }
  const RunResult r = run("render " + quoted(file("scene.gltf")) + " --width 60 --spp 1 -o " + quoted(file("out.png")));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const Image img = readImage(file("out.png"));
  EXPECT_EQ(img.width, 60);
  EXPECT_EQ(img.height, 40);  // the camera's aspect ratio 1.5
  EXPECT_NE(r.err.find("warning: '"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("KHR_xmp_json_ld"), std::string::npos) << r.err;
  const RunResult quiet = run("render " + quoted(file("scene.gltf")) + " --width 60 -q --spp 1 -o " + quoted(file("q.png")));
  ASSERT_EQ(quiet.exitCode, 0) << quiet.err;
  EXPECT_EQ(quiet.err, "");  // --quiet prints nothing but errors, warnings included

  std::ofstream(file("broken.gltf")) << "{\"asset\": {\"version\": \"2.0\"}, \"meshes\": 3}";
  const RunResult bad = run("render " + quoted(file("broken.gltf")) + " -q -o " + quoted(file("bad.png")));
  EXPECT_EQ(bad.exitCode, 2) << bad.err;
  EXPECT_NE(bad.err.find("broken.gltf"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(file("bad.png")));
}

TEST_F(GltfScene, JsonImportStartsFromTheFilesSceneAndAddsItsOwnKeys) {
  writeTestGltf(m_dir, true);
  // Only the import: the file's camera, size from its aspect ratio, its meshes and lights.
  const Scene only = parseSceneText(R"({"import": "scene.gltf"})", "s.json", m_dir.string());
  EXPECT_NEAR(only.camera.eye.y, 2, 1e-5);
  EXPECT_EQ(only.render.height, 427);
  EXPECT_EQ(only.meshes.size(), 3u);
  ASSERT_EQ(only.lights.size(), 3u);
  EXPECT_TRUE(only.warnings.empty());

  // JSON keys add objects, materials and lights after the file's, and replace camera and image.
  const Scene both = parseSceneText(R"({"import": "scene.gltf",
      "camera": {"eye": [0, 1, 9], "look_at": [0, 1, 0], "fov": 30}, "image": {"width": 32, "height": 32},
      "materials": {"white": {"diffuse": [1, 1, 1]}},
      "lights": [{"type": "point", "position": [0, 5, 0], "intensity": [1, 1, 1]}],
      "objects": [{"type": "sphere", "center": [0, 1, 0], "radius": 0.5, "material": "white"}]})",
                                    "s.json", m_dir.string());
  EXPECT_EQ(both.camera.eye.z, 9);
  EXPECT_EQ(both.render.width, 32);
  EXPECT_EQ(both.meshes.size(), 3u);
  ASSERT_EQ(both.spheres.size(), 1u);
  EXPECT_EQ(both.materials[both.spheres[0].material].name, "white");
  ASSERT_EQ(both.lights.size(), 4u);
  EXPECT_EQ(both.lights[0].type, Light::Type::Sphere);  // the file's lights are lights 0, 1, 2
  EXPECT_EQ(both.lights[3].type, Light::Type::Point);
  // The file's meshes are one surface; a JSON mesh at objects[0] (the index the import's objects carry too) is
  // another.
  const Scene withMesh = parseSceneText(R"({"import": "scene.gltf", "materials": {"white": {"diffuse": [1, 1, 1]}},
      "objects": [{"type": "triangles", "vertices": [[0, 0, 0], [1, 0, 0], [0, 1, 0]], "indices": [[0, 1, 2]],
                   "material": "white"}]})",
                                        "s.json", m_dir.string());
  ASSERT_EQ(withMesh.meshes.size(), 4u);
  EXPECT_EQ(meshSurfaces(withMesh), (std::vector<std::vector<size_t>>{{0, 1, 2}, {3}}));

  try {
    parseSceneText(R"({"import": "scene.obj"})", "s.json", m_dir.string());
    FAIL() << "imported a non-glTF file";
  } catch (const SceneError& e) {
    EXPECT_STREQ(e.what(), "s.json: import: 'scene.obj' is not a glTF file (.gltf or .glb)");
  }
  try {
    parseSceneText(R"({"import": "missing.glb"})", "s.json", m_dir.string());
    FAIL() << "imported a missing file";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("s.json: import: "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no such file"), std::string::npos) << e.what();
  }
  // Without import, camera, image and objects stay required.
  EXPECT_THROW(parseSceneText(R"({"objects": []})", "s.json", m_dir.string()), SceneError);
}

TEST_F(GltfScene, DegenerateCameraOrLightTransformsAreBadInput) {
  writeTestGltf(m_dir, true);
  std::ifstream in(file("scene.gltf"));
  const Json good = Json::parse(in);
  auto expectError = [&](const Json& g, const std::string& what) {
    std::ofstream(file("bad.gltf")) << g.dump();
    try {
      loadGltfScene(file("bad.gltf"), {});
      FAIL() << "accepted: " << what;
    } catch (const SceneError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  Json g = good;
  g["nodes"][1]["scale"] = {0, 0, 0};
  expectError(g, "camera 'cam': its node transform is not finite or is degenerate");
  g = good;
  g["nodes"][0]["translation"] = {0, 1e38, 0};
  g["nodes"][2]["translation"] = {0, 3e38, 0};
  expectError(g, "light 'lamp': its node transform is not finite");
}

TEST_F(GltfScene, UnsupportedExtensionsAreNamed) {
  writeTestGltf(m_dir, true);
  std::ifstream in(file("scene.gltf"));
  Json g = Json::parse(in);
  g["extensionsUsed"].push_back("KHR_materials_emissive_strength");
  g["materials"][1]["extensions"] = {{"KHR_materials_emissive_strength", {{"emissiveStrength", 4}}}};
  std::ofstream(file("ext.gltf")) << g.dump();
  const Scene s = loadGltfScene(file("ext.gltf"), {});
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_NE(s.warnings[0].find("extensions KHR_materials_emissive_strength"), std::string::npos) << s.warnings[0];
  EXPECT_EQ(s.warnings[0].find("KHR_lights_punctual"), std::string::npos) << s.warnings[0];
}

TEST_F(GltfScene, NoLightsWarningOnlyWhenTheFinalSceneHasNoLights) {
  writeTestGltf(m_dir, true);
  std::ifstream in(file("scene.gltf"));
  Json g = Json::parse(in);
  g.erase("extensions");
  g.erase("extensionsUsed");
  for (Json& node : g["nodes"]) node.erase("extensions");
  std::ofstream(file("unlit.gltf")) << g.dump();
  const auto warnsUnlit = [](const Scene& s) {
    for (const std::string& w : s.warnings)
      if (w.find("holds no point, spot or directional lights") != std::string::npos) return true;
    return false;
  };
  EXPECT_TRUE(warnsUnlit(loadGltfScene(file("unlit.gltf"), {})));
  const Scene imported = parseSceneText(R"({"import": "unlit.gltf"})", "s.json", m_dir.string());
  EXPECT_TRUE(warnsUnlit(imported));
  ASSERT_FALSE(imported.warnings.empty());
  EXPECT_EQ(imported.warnings.back().rfind("import: ", 0), 0u) << imported.warnings.back();
  const Scene lit = parseSceneText(
      R"({"import": "unlit.gltf", "lights": [{"type": "point", "position": [0, 5, 0], "intensity": [1, 1, 1]}]})",
      "s.json", m_dir.string());
  ASSERT_EQ(lit.lights.size(), 1u);
  EXPECT_FALSE(warnsUnlit(lit));
}

TEST_F(GltfScene, BinaryGlbLoadsLikeTheTextFile) {
  // The same scene packed as .glb: header, JSON chunk (padded with spaces), BIN chunk (padded with zeros).
  writeTestGltf(m_dir, true);
  std::ifstream in(file("scene.gltf"));
  Json g = Json::parse(in);
  g["buffers"][0].erase("uri");
  g["extensionsUsed"].push_back("KHR_materials_sheen");
  std::ifstream binIn(file("scene.bin"), std::ios::binary);
  std::string bin((std::istreambuf_iterator<char>(binIn)), std::istreambuf_iterator<char>());
  std::string json = g.dump();
  while (json.size() % 4) json += ' ';
  while (bin.size() % 4) bin += '\0';
  auto u32 = [](uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
  const uint32_t total = uint32_t(12 + 8 + json.size() + 8 + bin.size());
  std::ofstream(file("scene.glb"), std::ios::binary)
      << "glTF" << u32(2) << u32(total) << u32(uint32_t(json.size())) << "JSON" << json << u32(uint32_t(bin.size()))
      << std::string("BIN\0", 4) << bin;
  const Scene text = loadGltfScene(file("scene.gltf"), {});
  const Scene glb = loadGltfScene(file("scene.glb"), {});
  EXPECT_EQ(glb.camera.eye, text.camera.eye);
  EXPECT_EQ(glb.camera.fovDeg, text.camera.fovDeg);
  ASSERT_EQ(glb.lights.size(), 3u);
  EXPECT_EQ(glb.lights[0].position, text.lights[0].position);
  ASSERT_EQ(glb.meshes.size(), 3u);
  EXPECT_EQ(glb.meshes[1].positions, text.meshes[1].positions);
  ASSERT_EQ(glb.warnings.size(), 1u);
  EXPECT_NE(glb.warnings[0].find("extensions KHR_materials_sheen"), std::string::npos) << glb.warnings[0];
}

TEST_F(GltfScene, AsAMeshObjectItsCamerasAndLightsAreNamedAsIgnored) {
  writeTestGltf(m_dir, true);
  const Scene s = parseSceneText(R"({"camera": {"eye": [0, 1, 9], "look_at": [0, 1, 0], "fov": 30},
      "image": {"width": 8, "height": 8}, "objects": [{"type": "mesh", "file": "scene.gltf"}]})", "s.json", m_dir.string());
  EXPECT_EQ(s.meshes.size(), 3u);
  EXPECT_TRUE(s.lights.empty());
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_NE(s.warnings[0].find("objects[0].file: "), std::string::npos) << s.warnings[0];
  EXPECT_NE(s.warnings[0].find("ignored 1 camera(s), 3 light(s)"), std::string::npos) << s.warnings[0];
}
