// The visible share of a light weighted by a highlight's Phong lobe (LightEstimate::highlightVisible), which scales
// the lobe's exact mass over the light: in every shadow mode against a brute-force quadrature of the lobe over the
// unblocked directions of the light's cap, in the penumbra of a sphere in front of a sphere light; the sphere an
// object, or a second light (which hides the first in reflections, and casts no shadow).
#include <gtest/gtest.h>

#include <cmath>

#include "accel/ray_accel.h"
#include "estimators/shadow_estimator.h"
#include "test_scenes.h"

using namespace ct;
using namespace ct::test;

namespace {

/// What stands in front of the light: an object, or a second light (a sphere light, or a spot light with an
/// emitting sphere), which hides the first in reflections but not in shadows.
enum class Occluder { Object, SphereLight, SpotLight };

/// A floor y = 0 under a sphere light (centre (0, 3, -2), radius 0.8) half hidden by a sphere of radius 0.4 in
/// front of it.
Scene penumbraScene(Occluder occluder = Occluder::Object) {
  Scene s;
  const uint32_t floor = addMaterial(s, "floor", Color(0.5f), Color(0.5f), 30);
  addPlane(s, {0, 0, 0}, {0, 1, 0}, floor);
  addSphereLight(s, {0, 3, -2}, 0.8f, Color(1));
  const Vec3 c{0.45f, 1.5f, -1.0f};
  if (occluder == Occluder::Object) addSphere(s, c, 0.4f, floor);
  if (occluder == Occluder::SphereLight) addSphereLight(s, c, 0.4f, Color(1));
  if (occluder == Occluder::SpotLight) {
    Light spot;
    spot.type = Light::Type::Spot;
    spot.position = c;
    spot.radius = 0.4f;
    spot.power = Color(1);
    spot.angleDeg = 40;
    pushLight(s, spot);
  }
  return s;
}

/// The lobe-weighted visible share from p by a polar grid over the light's cap (cells of their solid angle), each
/// direction tested against the occluder sphere in closed form; directions below the floor weigh nothing.
double exactShare(const Scene& s, const Vec3& p, const HighlightLobe& lobe) {
  const Vec3d c{0, 3, -2}, o{0.45, 1.5, -1.0}, pd{p.x, p.y, p.z};
  const Vec3d toC = c - pd;
  const double a = std::asin(0.8 / length(toC));
  const Vec3d z = normalize(toC);
  const Vec3d x = normalize(std::fabs(z.x) < 0.9 ? cross(z, Vec3d{1, 0, 0}) : cross(z, Vec3d{0, 1, 0}));
  const Vec3d y = cross(z, x);
  const Vec3d r{lobe.axis.x, lobe.axis.y, lobe.axis.z};
  const int nt = 600, np = 600;
  double visible = 0, total = 0;
  for (int i = 0; i < nt; ++i) {
    // Uniform in cos(theta) over [cos a, 1]: equal solid angle per ring.
    const double ct = 1 - (1 - std::cos(a)) * (i + 0.5) / nt, st = std::sqrt(1 - ct * ct);
    for (int j = 0; j < np; ++j) {
      const double phi = 2 * kPiD * (j + 0.5) / np;
      const Vec3d w = x * (st * std::cos(phi)) + y * (st * std::sin(phi)) + z * ct;
      const double cw = dot(w, r);
      if (!(cw > 0) || !(w.y > 0)) continue;
      const double weight = std::pow(cw, lobe.exponent);
      total += weight;
      // The occluder lies between p and the light: blocked where the ray meets it.
      const Vec3d po = o - pd;
      const double b = dot(po, w), d2 = dot(po, po) - b * b;
      if (!(b > 0 && d2 < 0.16)) visible += weight;
    }
  }
  (void)s;
  return total > 0 ? visible / total : 1.0;
}

// Floor points across the penumbra, each with two lobes (e 30 and 300) about axes towards the light's lit and hidden
// parts. The cone's share at N = 32, 64, 128 against the exact one: within 2.5 / N and falling with N overall;
// rays' ratio estimate at 4096 samples within 0.02; hard shadows 1 or 0 as the centre ray.
void expectSharesMatchTheExactOne(Occluder occluder) {
  const Scene s = penumbraScene(occluder);
  const bool occluderIsLight = occluder != Occluder::Object;
  const RayAccel rays(s);
  const SceneAccess access{s, rays, nullptr};
  ThreadScratch scratch;
  const Sampler sampler(3, 0, 0, 0);
  const PathContext path{&sampler, 0, 0};
  double sumError[3] = {0, 0, 0};
  int partial = 0, cases = 0;
  for (const float px : {-0.6f, -0.2f, 0.1f, 0.3f, 0.5f}) {
    const Vec3 p{px, 0, 0.2f};
    SurfaceHit hit;
    ASSERT_TRUE(rays.intersect(Ray{p + Vec3{0, 1, 0}, {0, -1, 0}, 0.0f, INFINITY}, hit));
    const ShadingPoint sp = makeShadingPoint(hit, {0, -1, 0});
    for (const Vec3 target : {Vec3{0.5f, 3.2f, -2}, Vec3{-0.5f, 2.8f, -2}})
      for (const double e : {30.0, 300.0}) {
        LightQuery query;
        query.highlight = HighlightLobe{normalize(target - p), e};
        const double exact = exactShare(s, p, *query.highlight);
        partial += exact > 0.05 && exact < 0.95;
        ++cases;
        for (int k = 0; k < 3; ++k) {
          const int n = 32 << k;
          const auto cone = makeShadowEstimator(ShadowMode::Cone, access, n, ConeSilhouettes::Auto);
          const double v = cone->estimate(sp, 0, 1, query, path, scratch).highlightVisible;
          std::printf("x %.1f, e %.0f, axis y %.1f: exact %.4f, cone N=%d %.4f\n", px, e, target.y, exact, n, v);
          EXPECT_NEAR(v, exact, 2.5 / n) << "x " << px << ", e " << e << ", N " << n;
          sumError[k] += std::fabs(v - exact);
        }
        const auto ray = makeShadowEstimator(ShadowMode::Rays, access, 64);
        const double vr = ray->estimate(sp, 0, 4096, query, path, scratch).highlightVisible;
        EXPECT_NEAR(vr, exact, 0.02) << "rays, x " << px << ", e " << e;
        // Hard shadows: the light's centre ray decides, for the highlight as for everything else.
        const auto hard = makeShadowEstimator(ShadowMode::Hard, access, 64);
        const Vec3 toCentre = Vec3{0, 3, -2} - sp.spawn;
        const Ray centre{sp.spawn, normalize(toCentre), 0.0f, length(toCentre) - 0.8f};
        const bool centreLit = !rays.occluded(centre) && !(occluderIsLight && rays.light(1).intersect(centre) > 0);
        EXPECT_EQ(hard->estimate(sp, 0, 1, query, path, scratch).highlightVisible, centreLit ? 1.0 : 0.0);
      }
  }
  std::printf("mean |error| of the cone's share at N = 32, 64, 128: %.4f, %.4f, %.4f over %d cases (%d in the "
              "penumbra)\n", sumError[0] / cases, sumError[1] / cases, sumError[2] / cases, cases, partial);
  EXPECT_GE(partial, 8);
  EXPECT_LT(sumError[2], sumError[0]);
}

/// The diffuse term (and the visibility AOV) of light 0 is the same with the light in front as without it.
void expectNoShadowFromTheLightInFront(Occluder occluder) {
  const Scene withLight = penumbraScene(occluder);
  Scene alone = withLight;
  alone.lights.pop_back();
  const RayAccel a(withLight), b(alone);
  const SceneAccess accessA{withLight, a, nullptr}, accessB{alone, b, nullptr};
  ThreadScratch scratch;
  const Sampler sampler(3, 0, 0, 0);
  const PathContext path{&sampler, 0, 0};
  for (const float px : {-0.2f, 0.1f, 0.3f}) {
    SurfaceHit hit;
    ASSERT_TRUE(a.intersect(Ray{Vec3{px, 1, 0.2f}, {0, -1, 0}, 0.0f, INFINITY}, hit));
    const ShadingPoint sp = makeShadingPoint(hit, {0, -1, 0});
    LightQuery query;
    query.visibility = true;
    query.highlight = HighlightLobe{normalize(Vec3{0.5f, 3.2f, -2} - sp.p), 30.0};
    for (const ShadowMode mode : {ShadowMode::Cone, ShadowMode::Rays, ShadowMode::Hard}) {
      const LightEstimate withOther = makeShadowEstimator(mode, accessA, 64)->estimate(sp, 0, 256, query, path, scratch);
      const LightEstimate without = makeShadowEstimator(mode, accessB, 64)->estimate(sp, 0, 256, query, path, scratch);
      EXPECT_DOUBLE_EQ(withOther.cosIntegral, without.cosIntegral) << toString(mode) << ", x " << px;
      EXPECT_DOUBLE_EQ(withOther.visibleFraction, without.visibleFraction) << toString(mode) << ", x " << px;
      EXPECT_GT(without.cosIntegral, 0);
    }
  }
}

}  // namespace

TEST(HighlightVisibility, LobeWeightedShareMatchesTheExactOneInEveryMode) {
  expectSharesMatchTheExactOne(Occluder::Object);
}

// The same with the occluder a second light: lights hide one another in reflections (as glossy rays see them),
// so each mode's highlight share is the same as behind an object; the diffuse term ignores it (lights never
// shadow), exactly as without it.
TEST(HighlightVisibility, ALightInFrontHidesTheHighlightButCastsNoShadow) {
  for (const Occluder occluder : {Occluder::SphereLight, Occluder::SpotLight}) {
    expectSharesMatchTheExactOne(occluder);
    expectNoShadowFromTheLightInFront(occluder);
  }
}

// A rectangle light too thin for the buffer's pixels, with nothing of the scene in its cone: its diffuse term is the
// exact unoccluded one whether or not another light stands in its cone (which the highlight asks about), at a
// primary and at a reflected point (a 16 x 16 buffer), where the thin outline would otherwise send it to rays.
TEST(HighlightVisibility, AThinLightKeepsItsExactDiffuseTermBesideALightInFront) {
  Scene s;
  addPlane(s, {0, 0, 0}, {0, 1, 0}, addMaterial(s, "floor", Color(0.5f), Color(0.5f), 30));
  addQuadLight(s, {-1, 2, -0.001f}, {2, 0, 0}, {0, 0, 0.002f}, Color(1));  // faces down
  Scene withSphere = s;
  addSphereLight(withSphere, {0, 1, 0}, 0.1f, Color(1));  // in the thin light's cone from the origin
  const RayAccel a(s), b(withSphere);
  const SceneAccess accessA{s, a, nullptr}, accessB{withSphere, b, nullptr};
  ThreadScratch scratch;
  const Sampler sampler(3, 0, 0, 0);
  SurfaceHit hit;
  ASSERT_TRUE(a.intersect(Ray{Vec3{0, 1, 0.5f}, normalize(Vec3{0, -1, -0.5f}), 0.0f, INFINITY}, hit));
  const ShadingPoint sp = makeShadingPoint(hit, normalize(Vec3{0, -1, -0.5f}));
  LightQuery query;
  query.visibility = true;
  query.highlight = HighlightLobe{normalize(Vec3{0, 2, 0} - sp.p), 30.0};
  const double exact = a.light(0).unoccludedCosine(sp.p, sp.ns);
  ASSERT_GT(exact, 0);
  for (const int depth : {0, 1}) {
    const PathContext path{&sampler, uint64_t(depth), depth};
    const LightEstimate alone = makeShadowEstimator(ShadowMode::Cone, accessA, 64)->estimate(sp, 0, 1, query, path, scratch);
    const LightEstimate beside = makeShadowEstimator(ShadowMode::Cone, accessB, 64)->estimate(sp, 0, 1, query, path, scratch);
    EXPECT_DOUBLE_EQ(alone.cosIntegral, exact) << "depth " << depth;
    EXPECT_DOUBLE_EQ(beside.cosIntegral, exact) << "depth " << depth;
    EXPECT_EQ(beside.visibleFraction, 1.0) << "depth " << depth;
  }
}
