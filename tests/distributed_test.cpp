// Distributed ray tracing against exact answers (issue 3): the unoccluded sphere light, the visible fraction behind
// a sphere, a glossy floor reflecting a sphere light, and the convergence rate of the stratified estimator.
#include <gtest/gtest.h>

#include "accel/ray_accel.h"
#include "core/spherical.h"
#include "render/camera.h"
#include "render/renderer.h"
#include "test_scenes.h"

using namespace ct;
using namespace ct::test;

namespace {

Vec3d toD(const Vec3& v) { return {v.x, v.y, v.z}; }

/// A camera looking straight down at the floor y = 0 over the square [-half, half]^2.
Scene floorScene(int size, float half, ShadowMode mode, int samples) {
  Scene s;
  const float height = 10.0f;
  s.camera = Camera{{0, height, 0}, {0, 0, 0}, {0, 0, -1}, 2.0f * std::atan(half / height) * 180.0f / kPi};
  s.render.width = s.render.height = size;
  s.render.spp = 1;
  s.render.shadows = mode;
  s.render.reflections = ReflectionMode::Rays;
  s.render.shadowSamples = samples;
  return s;
}

/// Where the centre ray of pixel (i, j) meets the floor y = 0.
Vec3 floorPoint(const Scene& s, int i, int j) {
  const PinholeCamera cam(s.camera, s.render.width, s.render.height);
  const Ray r = cam.generateRay(i + 0.5f, j + 0.5f);
  const float t = -r.origin.y / r.dir.y;
  return r.origin + r.dir * t;
}

/// Visible-fraction AOV of a floor under a sphere light, behind a sphere occluder, against the exact cap overlap.
struct OccluderSetup {
  Vec3 light{0.0f, 6.0f, 0.0f};
  float lightRadius = 1.0f;
  Vec3 occluder{0.3f, 2.0f, 0.1f};
  float occluderRadius = 0.6f;
};

Scene occluderScene(const OccluderSetup& o, int size, ShadowMode mode, int samples) {
  Scene s = floorScene(size, 3.0f, mode, samples);
  s.camera.eye = {0, 1.2f, 0};  // below the occluder, so no pixel sees it: every pixel is a floor point
  s.camera.fovDeg = 2.0f * std::atan(3.0f / 1.2f) * 180.0f / kPi;
  addPlane(s, {0, 0, 0}, {0, 1, 0}, addMaterial(s, "floor", Color(1)));
  addSphere(s, o.occluder, o.occluderRadius, 0);
  addSphereLight(s, o.light, o.lightRadius, Color(1));
  return s;
}

double exactVisibility(const OccluderSetup& o, const Vec3& p) {
  return visibleFractionBehindSphere(toD(p), toD(o.light), o.lightRadius, toD(o.occluder), o.occluderRadius);
}

double visibilityRmse(const OccluderSetup& o, int size, int samples, uint64_t seed) {
  Scene s = occluderScene(o, size, ShadowMode::Rays, samples);
  s.render.seed = seed;
  RenderOptions opt;
  opt.aov = Aov::Visibility;
  const Image img = renderScene(s, opt).image;
  double se = 0;
  for (int j = 0; j < size; ++j)
    for (int i = 0; i < size; ++i) {
      const double d = img.at(i, j).r - exactVisibility(o, floorPoint(s, i, j));
      se += d * d;
    }
  return std::sqrt(se / (size * size));
}

}  // namespace

// L = kd/pi * L_e * (pi sin^2 a cos theta) where the cap is above the horizon, Snyder's clipped form where not.
TEST(Distributed, UnoccludedSphereLightMatchesClosedForm) {
  // High (outside the view), and low enough for the horizon to cut the cap.
  for (const Vec3 lightPos : {Vec3{3.0f, 3.0f, -0.2f}, Vec3{4.0f, 0.4f, 0.0f}}) {
    for (ShadowMode mode : {ShadowMode::Rays, ShadowMode::Hard}) {
      Scene s = floorScene(12, 2.0f, mode, 256);
      addPlane(s, {0, 0, 0}, {0, 1, 0}, addMaterial(s, "floor", Color(0.8f)));
      const float R = 0.5f;
      const Color Le(2.0f, 1.0f, 0.5f);
      addSphereLight(s, lightPos, R, Le);
      const Image img = renderScene(s, RenderOptions{}).image;
      double maxRel = 0;
      for (int j = 0; j < 12; ++j)
        for (int i = 0; i < 12; ++i) {
          const Vec3 p = floorPoint(s, i, j);
          const Vec3 v = lightPos - p;
          const double d = length(v);
          const double exact = 0.8 / kPiD * 2.0 * sphereLightCosineIntegral(R / d, v.y / d);
          if (exact < 1e-4) continue;
          maxRel = std::max(maxRel, std::fabs(img.at(i, j).r - exact) / exact);
          EXPECT_NEAR(img.at(i, j).b / img.at(i, j).r, 0.25, 1e-5);
        }
      // Hard shadows use the closed form directly; 256 stratified rays over an unoccluded cap only see the
      // cosine's variation, which is largest where the horizon cuts the cap.
      EXPECT_LT(maxRel, mode == ShadowMode::Hard ? 2e-4 : 0.02) << "light y " << lightPos.y;
    }
  }
}

TEST(Distributed, VisibleFractionBehindSphereWithinMonteCarloError) {
  const OccluderSetup o;
  const int n = 256, size = 24;
  Scene s = occluderScene(o, size, ShadowMode::Rays, n);
  RenderOptions opt;
  opt.aov = Aov::Visibility;
  const Image img = renderScene(s, opt).image;
  int penumbra = 0, umbra = 0, lit = 0;
  for (int j = 0; j < size; ++j)
    for (int i = 0; i < size; ++i) {
      const double exact = exactVisibility(o, floorPoint(s, i, j));
      const double got = img.at(i, j).r;
      // Binomial standard error of N independent rays, 4 sigma; stratification only makes it smaller.
      const double sigma = std::sqrt(std::max(exact * (1 - exact), 1.0 / n) / n);
      EXPECT_NEAR(got, exact, 4 * sigma + 1e-6) << i << "," << j;
      if (exact > 0.999) ++lit;
      else if (exact < 0.001) ++umbra;
      else ++penumbra;
    }
  EXPECT_GT(penumbra, 50);  // the setup really spans lit, penumbra and umbra
  EXPECT_GT(umbra, 5);
  EXPECT_GT(lit, 50);
}

// From 16 to 256 shadow rays the RMSE must fall by 4x (independent samples) to about 8x (stratified, N^-3/4).
TEST(Distributed, ConvergenceFrom16To256Samples) {
  const OccluderSetup o;
  double e16 = 0, e256 = 0;
  for (uint64_t seed = 0; seed < 3; ++seed) {
    e16 += visibilityRmse(o, 32, 16, seed);
    e256 += visibilityRmse(o, 32, 256, seed);
  }
  const double ratio = e16 / e256;
  std::printf("RMSE of the visible fraction: %.5f at 16 rays, %.5f at 256 rays: %.2fx\n", e16 / 3, e256 / 3, ratio);
  EXPECT_GT(ratio, 3.0);
  EXPECT_LT(ratio, 12.0);
}

// A glossy floor (kd 0, ks, exponent e) reflecting one sphere light: ks * L_e * (lobe mass over the light's cap).
TEST(Distributed, GlossyFloorMatchesLobeIntegralOverTheLight) {
  for (float e : {10.0f, 40.0f}) {
    Scene s;
    s.camera = Camera{{0, 2, 4}, {0, 0, 0}, {0, 1, 0}, 40};
    s.render.width = 20;
    s.render.height = 12;
    s.render.spp = 1;
    s.render.shadows = ShadowMode::Hard;
    s.render.reflections = ReflectionMode::Rays;
    s.render.glossySamples = 400;
    const float ks = 0.7f;
    addPlane(s, {0, 0, 0}, {0, 1, 0}, addMaterial(s, "glossy", Color(0), Color(ks), e));
    const Vec3 c{0, 1.5f, -3};
    const float R = 0.6f;
    addSphereLight(s, c, R, Color(5));
    const Image img = renderScene(s, RenderOptions{}).image;
    const PinholeCamera cam(s.camera, s.render.width, s.render.height);
    int highlight = 0;
    for (int j = 0; j < s.render.height; ++j)
      for (int i = 0; i < s.render.width; ++i) {
        const Ray ray = cam.generateRay(i + 0.5f, j + 0.5f);
        if (ray.dir.y >= 0 || intersectSphere(ray.origin, ray.dir, c, R, 0, INFINITY) > 0) continue;  // sky, light
        const Vec3 p = ray.origin + ray.dir * (-ray.origin.y / ray.dir.y);
        const Vec3 rr = reflect(ray.dir, {0, 1, 0});
        const Vec3 toL = normalize(c - p);
        const double r3[3] = {rr.x, rr.y, rr.z}, l3[3] = {toL.x, toL.y, toL.z}, n3[3] = {0, 1, 0};
        const double mass = phongLobeOverCap(r3, e, l3, std::asin(R / length(c - p)), n3);
        const double exact = ks * 5.0 * mass;
        // Each glossy ray hits the light or not: binomial error of 400 rays, 4 sigma.
        const double sigma = ks * 5.0 * std::sqrt(std::max(mass * (1 - mass), 1.0 / 400) / 400);
        EXPECT_NEAR(img.at(i, j).r, exact, 4 * sigma + 1e-6) << "e " << e << " pixel " << i << "," << j;
        highlight += mass > 0.05;
      }
    EXPECT_GT(highlight, 3) << "the highlight must be in view";
  }
}
