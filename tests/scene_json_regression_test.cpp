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
