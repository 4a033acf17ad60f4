// Regression tests for scene-loader defects found by fuzzing and hand-made hostile inputs (tests/fuzz/).
// Each input must give a SceneError naming the place, never a crash, a hang or a scene that cannot render.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "render/renderer.h"
#include "scene/scene_json.h"

using namespace ct;
using Json = nlohmann::ordered_json;

namespace {

const std::string kData = CONETRACE_TEST_DATA;

Json minimalScene() {
  return Json::parse(R"({
    "camera": {"eye": [0, 0, 5], "look_at": [0, 0, 0], "fov": 40},
    "image": {"width": 8, "height": 8},
    "materials": {"m": {"diffuse": [1, 1, 1]}},
    "lights": [{"type": "sphere", "center": [0, 5, 0], "radius": 1, "radiance": [1, 1, 1]}],
    "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "m"}]
  })");
}

std::string errorOf(const Json& j) {
  try {
    parseSceneText(j.dump(), "t.json", kData);
  } catch (const SceneError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

// spp = INT_MAX was accepted and made the renderer allocate 16 GiB of sample scratch per thread.
TEST(SceneJsonRegression, SppHasTheSameUpperBoundAsTheCommandLine) {
  Json j = minimalScene();
  j["render"] = {{"spp", 2147483647}};
  EXPECT_EQ(errorOf(j), "t.json: render.spp: must be in [1, 65536], got 2147483647");
  j["render"] = {{"spp", 65536}};
  EXPECT_EQ(errorOf(j), "(no error)");
}

// Coordinates were accepted up to the float range (3.4e38): eye and look_at 6e38 apart made the camera basis NaN,
// and beyond ~1.8e18 Embree silently dropped geometry that the cone tracer still used (NaN/inf then reached
// float-to-int casts). Every coordinate is now limited to +-1e9, for every kind of object.
TEST(SceneJsonRegression, CoordinatesBeyondTheLimitAreRejected) {
  Json j = minimalScene();
  j["camera"]["eye"] = {3e38, 0, 0};
  EXPECT_EQ(errorOf(j), "t.json: camera.eye[0]: 3e+38 is beyond the coordinate limit of +-1e+09");
  j = minimalScene();
  j["camera"]["look_at"] = {0, 0, -1e9};  // at the limit: fine
  EXPECT_EQ(errorOf(j), "(no error)");
  j["camera"]["look_at"] = {0, 0, -2e18};
  EXPECT_EQ(errorOf(j), "t.json: camera.look_at[2]: -2e+18 is beyond the coordinate limit of +-1e+09");
  j = minimalScene();
  j["objects"][0]["center"] = {3e38, 0, 0};
  EXPECT_EQ(errorOf(j), "t.json: objects[0].center[0]: 3e+38 is beyond the coordinate limit of +-1e+09");
  j = minimalScene();
  j["objects"][0] = {{"type", "triangles"}, {"vertices", {{0, 0, 0}, {1, 0, 0}, {0, 2e18, 0}}},
                     {"indices", {{0, 1, 2}}}, {"material", "m"}};
  EXPECT_EQ(errorOf(j), "t.json: objects[0].vertices[2][1]: 2e+18 is beyond the coordinate limit of +-1e+09");
  j = minimalScene();
  j["objects"][0] = {{"type", "quad"}, {"origin", {0, 0, 0}}, {"edge1", {9e8, 0, 0}}, {"edge2", {0, 0, 9e8}},
                     {"material", "m"}};
  EXPECT_EQ(errorOf(j), "(no error)");
  j["objects"][0]["origin"] = {9e8, 0, 0};
  EXPECT_EQ(errorOf(j), "t.json: objects[0].edge2: a corner of the quad is beyond the coordinate limit of +-1e+09");
  j = minimalScene();
  j["objects"][0] = {{"type", "mesh"}, {"file", "tetra.obj"}, {"material", "m"},
                     {"transform", {{"scale", 1e10}}}};
  EXPECT_NE(errorOf(j).find("is beyond the coordinate limit of +-1e+09 after the transform"), std::string::npos)
      << errorOf(j);
  j = minimalScene();
  j["objects"][0] = {{"type", "plane"}, {"point", {0, -1e10, 0}}, {"normal", {0, 1, 0}}, {"material", "m"}};
  EXPECT_EQ(errorOf(j), "t.json: objects[0].point[1]: -10000000000.0 is beyond the coordinate limit of +-1e+09");
}

// A sphere whose centre + radius overflows: the loader accepted it and the render failed with exit code 1
// ("ConeBvh: non-finite primitive coordinates") instead of a bad-input message naming the object.
TEST(SceneJsonRegression, SphereAndSphereLightExtentMustBeBounded) {
  Json j = minimalScene();
  j["objects"][0]["center"] = {9e8, 0, 0};
  j["objects"][0]["radius"] = 3e38;
  EXPECT_EQ(errorOf(j), "t.json: objects[0].radius: center +- radius is beyond the coordinate limit (|center[0]| + "
                        "radius > 1e+09)");
  j = minimalScene();
  j["lights"][0]["center"] = {0, -9e8, 0};
  j["lights"][0]["radius"] = 2e8;
  EXPECT_EQ(errorOf(j).rfind("t.json: lights[0].radius: center +- radius is beyond the coordinate limit (|center[1]|", 0),
            0u)
      << errorOf(j);
  j["lights"][0]["radius"] = 1e8;  // exactly at the limit
  EXPECT_EQ(errorOf(j), "(no error)");
}

// "radiance": [3e38, ...] was accepted and the EXR held 5,835 infinite values. Light values are limited to 1e12,
// material coefficients to [0, 1].
TEST(SceneJsonRegression, LightAndMaterialValuesAreBounded) {
  Json j = minimalScene();
  j["lights"][0]["radiance"] = {3e38, 1, 1};
  EXPECT_EQ(errorOf(j), "t.json: lights[0].radiance[0]: must be <= 1e+12, got 3e+38");
  j["lights"][0]["radiance"] = {1e12, 1, 1};
  EXPECT_EQ(errorOf(j), "(no error)");
  j = minimalScene();
  j["materials"]["m"]["diffuse"] = {1, 1.5, 1};
  EXPECT_EQ(errorOf(j), "t.json: materials.m.diffuse[1]: must be <= 1, got 1.5");
  j = minimalScene();
  j["background"] = {0, 0, 2e12};
  EXPECT_EQ(errorOf(j), "t.json: background[2]: must be <= 1e+12, got 2000000000000.0");
}

// fov 1e-30 was accepted and overflowed the cone tracer's pixel footprint (a float-to-int cast of inf).
TEST(SceneJsonRegression, TinyFieldOfViewIsRejected) {
  Json j = minimalScene();
  j["camera"]["fov"] = 1e-30;
  EXPECT_EQ(errorOf(j), "t.json: camera.fov: must be in [0.001, 180), got 1e-30");
  j["camera"]["fov"] = 0.001;
  EXPECT_EQ(errorOf(j), "(no error)");
}

// A camera looking straight down without an `up` key aborted inside Embree: the default up [0, 1, 0] is parallel
// to the view and the basis was NaN. A vertical view now gets up = [0, 0, -1] (looking down) or [0, 0, 1] (up).
TEST(SceneJsonRegression, VerticalViewWithoutUpGetsAValidUp) {
  Json j = minimalScene();
  j["camera"] = {{"eye", {0, 5, 0}}, {"look_at", {0, 0, 0}}, {"fov", 40}};
  Scene s = parseSceneText(j.dump(), "t.json", kData);
  EXPECT_EQ(s.camera.up, (Vec3{0, 0, -1}));
  j["camera"]["eye"] = {0, -5, 0};
  s = parseSceneText(j.dump(), "t.json", kData);
  EXPECT_EQ(s.camera.up, (Vec3{0, 0, 1}));
  j["camera"]["up"] = {0, 1, 0};  // an explicit parallel up is still refused
  EXPECT_EQ(errorOf(j), "t.json: camera.up: must not be parallel to the view direction (look_at - eye)");
}

// A camera inside a large glossy sphere over a tilted floor made a reflection's shadow cone meet the floor's plane
// almost edge on: the plane's span in the buffer was billions of pixels beyond it, and turning that into an int
// was undefined (UBSan, pipeline fuzzer). The reproducer, rendered as the fuzzer renders it, gives finite pixels.
TEST(SceneJsonRegression, PlaneFarBeyondTheConeBufferRendersFinite) {
  const std::string path = std::string(CONETRACE_SOURCE_DIR) +
                           "/tests/fuzz/corpus/pipeline/regression_plane_span_beyond_int.json";
  std::ifstream in(path);
  ASSERT_TRUE(in) << path;
  std::stringstream text;
  text << in.rdbuf();
  Scene scene = parseSceneText(text.str(), "regression.json", kData);
  RenderSettings& r = scene.render;
  r.width = r.height = 16;
  r.spp = 2;
  r.shadowSamples = r.glossySamples = 4;
  r.coneBuffer = 32;
  r.maxDepth = 2;
  r.shadows = ShadowMode::Cone;
  r.reflections = ReflectionMode::Cone;
  RenderOptions options;
  options.threads = 1;
  const RenderResult result = renderScene(scene, options);
  ASSERT_EQ(result.image.pixels.size(), 256u);
  for (const Color& c : result.image.pixels)
    EXPECT_TRUE(std::isfinite(c.r) && std::isfinite(c.g) && std::isfinite(c.b));
}

// A folder given as the scene file was reported as "<dir>:1:1: syntax error ... unexpected end of input".
TEST(SceneJsonRegression, SceneFileThatIsAFolderSaysSo) {
  try {
    loadSceneFile(kData);
    FAIL() << "no error";
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()), kData + ": cannot open scene file: is a directory");
  }
}

// A FIFO as the scene file blocked forever; /dev/zero grew memory without bound. Only regular files are read.
TEST(SceneJsonRegression, SceneFileMustBeARegularFile) {
  for (const std::string path : {"/dev/zero", "/dev/null"}) {
    try {
      loadSceneFile(path);
      FAIL() << "no error for " << path;
    } catch (const SceneError& e) {
      EXPECT_EQ(std::string(e.what()), path + ": cannot open scene file: is not a regular file (a FIFO, device or socket)");
    }
  }
  const std::string fifo = (std::filesystem::temp_directory_path() / ("conetrace_fifo_" + std::to_string(::getpid()))).string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::string message = "(no error)";
  try {
    loadSceneFile(fifo);  // would block in open() without O_NONBLOCK: the test would hang
  } catch (const SceneError& e) {
    message = e.what();
  }
  std::filesystem::remove(fifo);
  EXPECT_EQ(message, fifo + ": cannot open scene file: is not a regular file (a FIFO, device or socket)");
}

// A 10-million-triangle mesh in cone mode took 397 s at 64x48 without a word. Above 1 million triangles a cone
// mode gets a warning with the count.
TEST(SceneJsonRegression, DenseMeshesInConeModesGetAWarning) {
  Scene s;
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.triangles.assign(kConeTriangleWarning + 1, {0, 1, 2});
  s.meshes.push_back(m);
  s.render.shadows = ShadowMode::Cone;
  s.render.reflections = ReflectionMode::Mirror;
  EXPECT_EQ(coneDensityWarning(s).rfind("warning: 1000001 triangles with cone shadows or reflections", 0), 0u)
      << coneDensityWarning(s);
  s.render.shadows = ShadowMode::Rays;
  EXPECT_EQ(coneDensityWarning(s), "");
  s.render.reflections = ReflectionMode::Cone;
  EXPECT_NE(coneDensityWarning(s), "");
  s.meshes[0].triangles.resize(kConeTriangleWarning);
  EXPECT_EQ(coneDensityWarning(s), "");
}
