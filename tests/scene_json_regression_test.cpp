// Regression tests for scene-loader defects found by fuzzing and hand-made hostile inputs (tests/fuzz/).
// Each input must give a SceneError naming the place, never a crash, a hang or a scene that cannot render.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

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

// eye and look_at 6e38 apart: the difference overflowed to infinity and the camera's basis became NaN; the scene
// loaded and rendered a background-only image.
TEST(SceneJsonRegression, CameraLookAtBeyondFloatRangeOfEyeIsRejected) {
  Json j = minimalScene();
  j["camera"]["eye"] = {3e38, 0, 0};
  j["camera"]["look_at"] = {-3e38, 0, 0};
  EXPECT_EQ(errorOf(j), "t.json: camera.look_at: is too far from camera.eye (|look_at - eye| must stay below 1e19)");
  j["camera"]["eye"] = {0, 0, 0};
  j["camera"]["look_at"] = {1e18, 0, 0};  // far, but its squared length still fits a float
  EXPECT_EQ(errorOf(j), "(no error)");
}

// A sphere whose centre + radius overflows: the loader accepted it and the render failed with exit code 1
// ("ConeBvh: non-finite primitive coordinates") instead of a bad-input message naming the object.
TEST(SceneJsonRegression, SphereAndSphereLightExtentMustBeFinite) {
  Json j = minimalScene();
  j["objects"][0]["center"] = {3e38, 0, 0};
  j["objects"][0]["radius"] = 3e38;
  EXPECT_EQ(errorOf(j).rfind("t.json: objects[0].radius: center +- radius overflows a 32-bit float", 0), 0u)
      << errorOf(j);
  j = minimalScene();
  j["lights"][0]["center"] = {0, -3e38, 0};
  j["lights"][0]["radius"] = 1e38;
  EXPECT_EQ(errorOf(j).rfind("t.json: lights[0].radius: center +- radius overflows a 32-bit float (|center[1]|", 0),
            0u)
      << errorOf(j);
  j["lights"][0]["radius"] = 1e37;  // 3.1e38 still fits
  EXPECT_EQ(errorOf(j), "(no error)");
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
