#include <gtest/gtest.h>

#include "render/camera.h"
#include "render/renderer.h"
#include "test_scenes.h"

using namespace ct;
using namespace ct::test;

namespace {

Scene lambertPlaneUnderPointLight() {
  Scene s;
  s.camera = Camera{{0.3f, 4, 0.2f}, {0, 0, 0}, {0, 0, -1}, 50};
  s.render.width = 5;
  s.render.height = 4;
  s.render.spp = 1;
  s.render.shadows = ShadowMode::Hard;
  s.render.reflections = ReflectionMode::Mirror;
  addPlane(s, {0, 0, 0}, {0, 1, 0}, addMaterial(s, "white", Color(1)));
  addPointLight(s, {0.5f, 2, -0.25f}, Color(10, 5, 2));
  return s;
}

}  // namespace

// L = albedo / pi * I * cos(theta) / d^2 at every pixel centre, computed here from the camera convention.
TEST(Render, LambertianPlaneUnderPointLightIsExact) {
  const Scene s = lambertPlaneUnderPointLight();
  const RenderResult r = renderScene(s, RenderOptions{});
  const PinholeCamera cam(s.camera, s.render.width, s.render.height);
  const Vec3 lp = s.lights[0].position;
  for (int j = 0; j < s.render.height; ++j) {
    for (int i = 0; i < s.render.width; ++i) {
      const Ray ray = cam.generateRay(i + 0.5f, j + 0.5f);
      const double t = -double(ray.origin.y) / ray.dir.y;
      const double px = ray.origin.x + t * ray.dir.x, pz = ray.origin.z + t * ray.dir.z;
      const double dx = lp.x - px, dy = lp.y, dz = lp.z - pz;
      const double d2 = dx * dx + dy * dy + dz * dz;
      const double g = (dy / std::sqrt(d2)) / d2 / kPiD;  // cos(theta) / d^2 / pi
      const Color c = r.image.at(i, j);
      EXPECT_NEAR(c.r, 10 * g, 1e-5 * 10 * g) << i << "," << j;
      EXPECT_NEAR(c.g, 5 * g, 1e-5 * 5 * g);
      EXPECT_NEAR(c.b, 2 * g, 1e-5 * 2 * g);
    }
  }
  EXPECT_EQ(r.counters.primaryRays, 20u);
  EXPECT_EQ(r.counters.shadowRays, 20u);
}

TEST(Render, PointLightShadowIsBlack) {
  Scene s = lambertPlaneUnderPointLight();
  s.camera = Camera{{0, 4, 0.001f}, {0, 0, 0}, {0, 1, 0}, 1};
  s.render.width = s.render.height = 1;
  addSphere(s, {0.25f, 1, -0.125f}, 0.2f, 0);  // on the segment from (0,0,0) to the light
  const RenderResult r = renderScene(s, RenderOptions{});
  EXPECT_EQ(r.image.at(0, 0), Color(0));
}

// A mirror floor (ks 0.8) shows 0.8 * background where the reflection escapes, and 0.8 * (what it hits) elsewhere.
TEST(Render, MirrorReflectsKnownColours) {
  Scene s;
  s.camera = Camera{{0, 1, 0}, {0, 0, -1}, {0, 1, 0}, 0.5f};  // looks down at 45 degrees
  s.render.width = s.render.height = 1;
  s.render.spp = 1;
  s.render.shadows = ShadowMode::Hard;
  s.render.reflections = ReflectionMode::Mirror;
  s.background = {0.2f, 0.4f, 0.6f};
  s.ambient = {0.5f, 0.5f, 0.5f};
  addPlane(s, {0, 0, 0}, {0, 1, 0}, addMaterial(s, "mirror", Color(0), Color(0.8f)));
  {
    const RenderResult r = renderScene(s, RenderOptions{});
    EXPECT_NEAR(r.image.at(0, 0).r, 0.8f * 0.2f, 1e-6);
    EXPECT_NEAR(r.image.at(0, 0).g, 0.8f * 0.4f, 1e-6);
    EXPECT_NEAR(r.image.at(0, 0).b, 0.8f * 0.6f, 1e-6);
    EXPECT_EQ(r.counters.reflectionRays, 1u);
  }
  // The reflected ray from (0,0,-1) goes up at 45 degrees through (0,1,-2): a red sphere there, lit by ambient only.
  addSphere(s, {0, 1, -2}, 0.3f, addMaterial(s, "red", Color(1, 0, 0)));
  {
    const RenderResult r = renderScene(s, RenderOptions{});
    EXPECT_NEAR(r.image.at(0, 0).r, 0.8f * 0.5f, 1e-6);
    EXPECT_NEAR(r.image.at(0, 0).g, 0.0f, 1e-6);
  }
  // max_depth 0: no specular bounce at all.
  s.render.maxDepth = 0;
  EXPECT_EQ(renderScene(s, RenderOptions{}).image.at(0, 0), Color(0));
}

TEST(Render, SphereLightSeenDirectlyIsItsRadiance) {
  Scene s;
  s.camera = Camera{{0, 0, 5}, {0, 0, 0}, {0, 1, 0}, 1};
  s.render.width = s.render.height = 1;
  s.render.shadows = ShadowMode::Hard;
  addSphereLight(s, {0, 0, 0}, 1, Color(3, 2, 1));
  s.materials.push_back(Material{"unused", Color(1), Color(0), std::nullopt, Color(0), std::nullopt});
  EXPECT_EQ(renderScene(s, RenderOptions{}).image.at(0, 0), Color(3, 2, 1));
}

// Every pixel is computed from its own seeded streams, so the thread count cannot change a bit.
TEST(Render, IdenticalImagesForOneTwoAndThreeThreads) {
  Scene s;
  s.camera = Camera{{0, 2, 6}, {0, 0.5f, 0}, {0, 1, 0}, 40};
  s.render.width = 48;
  s.render.height = 40;  // not a multiple of the tile size
  s.render.spp = 3;
  s.render.shadows = ShadowMode::Rays;
  s.render.reflections = ReflectionMode::Rays;
  s.render.shadowSamples = 5;
  s.render.glossySamples = 3;
  addPlane(s, {0, 0, 0}, {0, 1, 0}, addMaterial(s, "floor", Color(0.5f), Color(0.3f), 20.0f));
  addSphere(s, {0, 0.7f, 0}, 0.7f, addMaterial(s, "ball", Color(0.7f, 0.3f, 0.2f), Color(0.2f), 5.0f));
  addSphereLight(s, {2, 4, 2}, 0.8f, Color(20));
  RenderOptions o;
  o.threads = 1;
  const RenderResult a = renderScene(s, o);
  o.threads = 2;
  const RenderResult b = renderScene(s, o);
  o.threads = 3;
  const RenderResult c = renderScene(s, o);
  ASSERT_EQ(a.image.pixels.size(), b.image.pixels.size());
  EXPECT_TRUE(a.image.pixels == b.image.pixels);
  EXPECT_TRUE(a.image.pixels == c.image.pixels);
  EXPECT_EQ(a.counters.shadowRays, c.counters.shadowRays);
  // A different seed changes the noise (so the comparison above is not vacuous).
  s.render.seed = 1;
  o.threads = 2;
  EXPECT_FALSE(renderScene(s, o).image.pixels == a.image.pixels);
}

TEST(Render, VisibilityAovNeedsALight) {
  Scene s = lambertPlaneUnderPointLight();
  s.lights.clear();
  RenderOptions o;
  o.aov = Aov::Visibility;
  EXPECT_THROW(renderScene(s, o), std::invalid_argument);
}
