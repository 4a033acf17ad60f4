// libFuzzer target for the whole pipeline: parse a scene, build the accelerators and render 16x16 with cone
// shadows and cone reflections (sample counts capped, so that one input takes milliseconds). Bad input must be
// a SceneError (or the renderer's std::invalid_argument); every pixel of a rendered image must be finite.
// Mesh `file` paths resolve against tests/data.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "render/renderer.h"
#include "scene/scene_json.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  ct::Scene scene;
  try {
    scene = ct::parseSceneText(std::string(reinterpret_cast<const char*>(data), size), "fuzz.json",
                               CONETRACE_FUZZ_MESH_DIR);
  } catch (const ct::SceneError&) {
    return 0;
  }
  ct::RenderSettings& r = scene.render;
  r.width = r.height = 16;
  r.spp = std::min(r.spp, 2);
  r.shadowSamples = std::min(r.shadowSamples, 4);
  r.glossySamples = std::min(r.glossySamples, 4);
  r.coneBuffer = std::min(r.coneBuffer, 32);
  r.maxDepth = std::min(r.maxDepth, 3);
  r.shadows = ct::ShadowMode::Cone;
  r.reflections = ct::ReflectionMode::Cone;
  ct::RenderOptions options;
  options.threads = 1;
  ct::RenderResult result;
  try {
    result = ct::renderScene(scene, options);
  } catch (const std::invalid_argument&) {
    return 0;
  }
  for (const ct::Color& c : result.image.pixels)
    if (!std::isfinite(c.r) || !std::isfinite(c.g) || !std::isfinite(c.b)) std::abort();  // a finding
  return 0;
}
