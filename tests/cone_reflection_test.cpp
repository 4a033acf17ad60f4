// The reflection cone tracer (issue 5) against exact answers: a glossy floor reflecting a sphere light (the Phong
// lobe's mass over the light's cap), a uniform background (ks times the background, less the below-horizon share),
// a very sharp lobe (the mirror image), and the spread of secondary cones.
#include <gtest/gtest.h>

#include "accel/cone_bvh.h"
#include "accel/ray_accel.h"
#include "core/spherical.h"
#include "estimators/cone_reflection.h"
#include "render/camera.h"
#include "render/renderer.h"
#include "test_scenes.h"

using namespace ct;
using namespace ct::test;

namespace {

struct Errors {
  double mean = 0, max = 0;
  int pixels = 0;
};

/// Glossy floor (kd 0, ks 0.9, exponent e) under one sphere light, cone reflections with buffer N: the relative
/// error of every highlight pixel (lobe mass over the cap > 5 % of the largest) against ks L_e phongLobeOverCap.
Errors glossyFloorErrors(float e, int n, int width, int height) {
  Scene s;
  s.camera = Camera{{0, 2, 4}, {0, 0, 0}, {0, 1, 0}, 40};
  s.render.width = width;
  s.render.height = height;
  s.render.spp = 1;
  s.render.shadows = ShadowMode::Cone;
  s.render.reflections = ReflectionMode::Cone;
  s.render.coneBuffer = n;
  const float ks = 0.9f, Le = 5.0f;
  addPlane(s, {0, 0, 0}, {0, 1, 0}, addMaterial(s, "glossy", Color(0), Color(ks), e));
  const Vec3 c{0, 1.5f, -3};
  const float R = 0.6f;
  addSphereLight(s, c, R, Color(Le));
  const Image img = renderScene(s, RenderOptions{}).image;
  const PinholeCamera cam(s.camera, width, height);
  std::vector<double> exact(size_t(width) * height, -1);
  double peak = 0;
  for (int j = 0; j < height; ++j)
    for (int i = 0; i < width; ++i) {
      const Ray ray = cam.generateRay(i + 0.5f, j + 0.5f);
      if (ray.dir.y >= 0 || intersectSphere(ray.origin, ray.dir, c, R, 0, INFINITY) > 0) continue;
      const Vec3 p = ray.origin + ray.dir * (-ray.origin.y / ray.dir.y);
      const Vec3 rr = reflect(ray.dir, {0, 1, 0});
      const Vec3 toL = normalize(c - p);
      const double r3[3] = {rr.x, rr.y, rr.z}, l3[3] = {toL.x, toL.y, toL.z}, n3[3] = {0, 1, 0};
      const double v = ks * Le * phongLobeOverCap(r3, e, l3, std::asin(R / length(c - p)), n3);
      exact[size_t(j) * width + i] = v;
      peak = std::max(peak, v);
    }
  Errors err;
  for (int j = 0; j < height; ++j)
    for (int i = 0; i < width; ++i) {
      const double x = exact[size_t(j) * width + i];
      if (x < 0.05 * peak) continue;
      const double rel = std::fabs(img.at(i, j).r - x) / x;
      err.mean += rel;
      err.max = std::max(err.max, rel);
      ++err.pixels;
    }
  err.mean /= std::max(1, err.pixels);
  return err;
}

}  // namespace

// Issue 5's first accuracy target: every highlight pixel within 3 % (mean) of the exact lobe integral.
TEST(ConeReflection, GlossyFloorMatchesLobeIntegralOverTheLight) {
  for (int n : {32, 64, 128}) {
    const Errors e = glossyFloorErrors(40.0f, n, 48, 28);
    std::printf("glossy floor e=40, N=%d: %d highlight pixels, mean rel error %.4f, max %.4f\n", n, e.pixels,
                e.mean, e.max);
    EXPECT_GT(e.pixels, 40);
    if (n >= 64) EXPECT_LT(e.mean, 0.03) << "N " << n;
    EXPECT_LT(e.mean, 0.06) << "N " << n;
  }
}
