// The coordinate limit (docs/scene-format.md, "Limits"): geometry at +-1e9 is really held by Embree and by the
// cone tracer. Beyond ~1.8e18 Embree silently dropped geometry that the cone tracer still used.
#include <gtest/gtest.h>

#include <string>

#include "render/renderer.h"
#include "scene/scene_json.h"

using namespace ct;

namespace {

// A triangle, a sphere and a point light near x = 9e8 (floats there are 64 units apart: the scene is 1e4 wide).
const char* kFarScene = R"({
  "camera": {"eye": [9e8, 0, 20000], "look_at": [9e8, 0, 0], "fov": 60},
  "image": {"width": 16, "height": 16},
  "render": {"spp": 1, "shadow_samples": 4},
  "materials": {"m": {"diffuse": [0.5, 0.5, 0.5]}},
  "lights": [{"type": "point", "position": [9e8, 0, 15000], "intensity": [1e8, 1e8, 1e8]}],
  "objects": [
    {"type": "triangles", "vertices": [[899990000, -10000, 0], [900010000, -10000, 0], [900000000, 10000, 0]],
     "indices": [[0, 1, 2]], "material": "m"},
    {"type": "sphere", "center": [900000000, 0, 5000], "radius": 1000, "material": "m"}
  ]
})";

}  // namespace

TEST(CoordinateLimit, GeometryNearTheLimitRendersInEveryMode) {
  Scene scene = parseSceneText(kFarScene, "far.json", "");
  for (ShadowMode mode : {ShadowMode::Hard, ShadowMode::Rays, ShadowMode::Cone}) {
    SCOPED_TRACE(toString(mode));
    scene.render.shadows = mode;
    const Image img = renderScene(scene, {}).image;
    const Color sphere = img.at(8, 8), triangle = img.at(8, 13), corner = img.at(0, 0);
    EXPECT_GT(sphere.r, 0.01f);    // the sphere, lit from the front
    EXPECT_GT(triangle.r, 0.01f);  // the triangle below the sphere, lit
    EXPECT_EQ(corner.r, 0.0f);     // the background beside the triangle
  }
}
