// The glossy rays estimator (issue 10, item 0): lobe and light sampling combined by multiple importance sampling
// (power heuristic). Known answers: a glossy floor reflecting a sphere light (the lobe's mass over the light's cap,
// phongLobeOverCap), unbiased at the first and deeper bounces, with a variance light sampling alone makes small,
// and an occluder in front of the light whose share only the lobe strategy may count.
#include <gtest/gtest.h>

#include <cmath>

#include "accel/ray_accel.h"
#include "core/spherical.h"
#include "estimators/ray_reflection.h"
#include "render/integrator.h"
#include "test_scenes.h"

using namespace ct;
using namespace ct::test;

namespace {

/// A glossy floor (kd 0, ks 1, exponent e) under a sphere light of radiance 1, seen from `eye` at the origin.
struct FloorSetup {
  float exponent = 10;
  Vec3 light{0, 1.5f, -3};
  float radius = 0.6f;
  Vec3 eye{0, 1, 2};
  Vec3 occluder;  ///< a black sphere of this radius on the segment towards the light (0 = none)
  float occluderRadius = 0;
};

struct Stats {
  double mean = 0, sd = 0;  ///< of one estimate
  double exact = 0;
  int trials = 0;
  double se() const { return sd / std::sqrt(double(trials)); }
};

/// `trials` independent estimates with `samples` glossy samples each (path depth `depth`: 0 takes `samples`,
/// deeper bounces take one) at the floor's origin, against Le * (lobe mass over the light's cap, less the
/// occluder's cap when it lies inside it).
Stats estimate(const FloorSetup& f, int samples, int depth, int trials) {
  Scene s;
  s.render.glossySamples = samples;
  s.render.shadows = ShadowMode::Hard;
  s.render.reflections = ReflectionMode::Rays;
  addPlane(s, {0, 0, 0}, {0, 1, 0}, addMaterial(s, "glossy", Color(0), Color(1), f.exponent));
  addSphereLight(s, f.light, f.radius, Color(1));
  if (f.occluderRadius > 0) addSphere(s, f.occluder, f.occluderRadius, addMaterial(s, "black", Color(0)));
  const RayAccel rays(s);
  const SceneAccess access{s, rays, nullptr};
  const Integrator integrator(access, s.render);
  const RayReflectionEstimator est(access, samples);
  const Vec3 dir = normalize(Vec3{0, 0, 0} - f.eye);
  SurfaceHit hit;
  EXPECT_TRUE(rays.intersect(Ray{f.eye, dir, 0.0f, INFINITY}, hit));
  const ShadingPoint sp = makeShadingPoint(hit, dir);
  ThreadScratch scratch;
  Stats st;
  double sum = 0, sum2 = 0;
  for (int t = 0; t < trials; ++t) {
    const Sampler sampler(7, uint32_t(t), 0, 0);
    const PathContext path{&sampler, depth == 0 ? 0 : uint64_t(t) + 1, depth};
    const double v = est.incoming(sp, integrator, path, scratch).r;
    sum += v;
    sum2 += v * v;
  }
  st.trials = trials;
  st.mean = sum / trials;
  st.sd = std::sqrt(std::max(0.0, sum2 / trials - st.mean * st.mean));
  const Vec3 r = reflect(dir, {0, 1, 0});
  const double r3[3] = {r.x, r.y, r.z}, n3[3] = {0, 1, 0};
  auto capMass = [&](const Vec3& c, float radius) {
    const Vec3 d = c - sp.spawn;
    const Vec3 u = normalize(d);
    const double l3[3] = {u.x, u.y, u.z};
    return phongLobeOverCap(r3, f.exponent, l3, std::asin(radius / length(d)), n3);
  };
  st.exact = capMass(f.light, f.radius) - (f.occluderRadius > 0 ? capMass(f.occluder, f.occluderRadius) : 0.0);
  return st;
}

}  // namespace

// Unbiased: the mean of many estimates is the lobe's mass over the cap, within 4 standard errors, for wide and
// narrow lobes against a large and a small light, at the first bounce (M samples) and deeper (one sample each).
TEST(RayReflection, MisIsUnbiasedOnAGlossyFloorUnderASphereLight) {
  for (float e : {2.0f, 10.0f, 300.0f})
    for (float radius : {0.6f, 0.05f})
      for (int depth : {0, 1}) {
        FloorSetup f;
        f.exponent = e;
        f.radius = radius;
        // Off the mirror direction for the wide lobes, so both strategies see the light at different pdfs.
        if (e < 100) f.light = {0.8f, 1.5f, -3};
        const Stats st = estimate(f, 8, depth, 3000);
        ASSERT_GT(st.exact, 1e-4) << "the light must be in the lobe";
        EXPECT_NEAR(st.mean, st.exact, 4 * st.se() + 1e-4 * st.exact)
            << "e " << e << " radius " << radius << " depth " << depth;
      }
}

// Light sampling makes a small bright light cheap: the spread of one 16-sample estimate stays below 5 % of the
// answer where the lobe alone (hit-or-miss of a 0.5 % share) would spread by over 300 %.
TEST(RayReflection, MisKeepsTheVarianceOfASmallLightLow) {
  FloorSetup f;
  f.exponent = 10;
  f.radius = 0.1f;
  const Stats st = estimate(f, 16, 0, 400);
  const double lobeOnly = std::sqrt((1 - st.exact) / (st.exact * 16));
  std::printf("mass %.5f: MIS relative sd %.4f, lobe sampling alone %.2f\n", st.exact, st.sd / st.exact, lobeOnly);
  EXPECT_LT(st.sd / st.exact, 0.05);
  EXPECT_GT(lobeOnly, 3.0);
  EXPECT_NEAR(st.mean, st.exact, 4 * st.se());
}

// A black sphere in front of the light: its cap is dark. Light samples that hit it must bring 0 (the lobe's
// share of the rest), not the light: the answer is the mass over the light's cap less that over the occluder's.
TEST(RayReflection, MisCountsOnlyTheVisiblePartOfTheLight) {
  FloorSetup f;
  f.exponent = 10;
  f.light = {0, 1.5f, -3};
  f.radius = 0.6f;
  f.occluder = f.light * 0.5f;  // half way: its cap (half-angle ~ asin(0.2 / 1.68)) lies inside the light's
  f.occluderRadius = 0.2f;
  const Stats st = estimate(f, 8, 0, 3000);
  FloorSetup open = f;
  open.occluderRadius = 0;
  const double unoccluded = estimate(open, 8, 0, 1).exact;
  std::printf("visible mass %.5f of %.5f, estimate %.5f +- %.5f\n", st.exact, unoccluded, st.mean, st.se());
  ASSERT_LT(st.exact, 0.9 * unoccluded);
  EXPECT_NEAR(st.mean, st.exact, 4 * st.se() + 1e-4 * st.exact);
}
