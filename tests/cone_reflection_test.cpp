// The reflection cone tracer (issue 5) against exact answers: a glossy floor reflecting a sphere light (the Phong
// lobe's mass over the light's cap), a uniform background (ks times the background, less the below-horizon share),
// a very sharp lobe (the mirror image), the spread of secondary cones, and closed or concave reflectors that see
// themselves (a sphere and a mesh box from inside, a mesh bowl) against rays.
#include <gtest/gtest.h>

#include <algorithm>
#include <utility>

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
  double worstOfPeak = 0;  ///< largest |error| of any floor pixel, over the largest exact value
};

/// A glossy floor y = 0 (kd 0, ks, exponent e) seen from (0, 2, 4) at width x height, one sample per pixel, cone
/// shadows and cone reflections; no light.
Scene glossyFloorScene(float e, float ks, int width, int height) {
  Scene s;
  s.camera = Camera{{0, 2, 4}, {0, 0, 0}, {0, 1, 0}, 40};
  s.render.width = width;
  s.render.height = height;
  s.render.spp = 1;
  s.render.shadows = ShadowMode::Cone;
  s.render.reflections = ReflectionMode::Cone;
  addPlane(s, {0, 0, 0}, {0, 1, 0}, addMaterial(s, "glossy", Color(0), Color(ks), e));
  return s;
}

/// glossyFloorScene (ks 0.9) under one sphere light, cone reflections with buffer N: the relative error of every
/// highlight pixel (lobe mass over the cap > 5 % of the largest) against ks L_e phongLobeOverCap.
Errors glossyFloorErrors(float e, int n, int width, int height) {
  const float ks = 0.9f, Le = 5.0f;
  Scene s = glossyFloorScene(e, ks, width, height);
  s.render.coneBuffer = 2 * n;
  s.render.glossyBuffer = n;  // the reflection buffer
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
      if (x < 0) continue;
      err.worstOfPeak = std::max(err.worstOfPeak, std::fabs(img.at(i, j).r - x) / peak);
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

// The light's highlight in a glossy surface is the lobe's exact mass over the light's cap (the cone leaves the
// light to Integrator::shade), so every pixel matches it to the fixed-order rule's and float's precision (measured
// 2e-4 relative), at every buffer size, also where the light lies in the lobe's tail outside the cone's aperture
// (e = 8: the aperture holds 99 % of the lobe, 53 deg; e = 3: capped at 65 deg, 18 % outside).
TEST(ConeReflection, GlossyFloorMatchesLobeIntegralOverTheLight) {
  for (float exponent : {40.0f, 8.0f, 3.0f})
    for (int n : {32, 64, 128}) {
      const Errors e = glossyFloorErrors(exponent, n, 48, 28);
      std::printf("glossy floor e=%g, N=%d: %d highlight pixels, mean rel error %.5f, max %.5f, worst pixel %.5f "
                  "of the peak\n", exponent, n, e.pixels, e.mean, e.max, e.worstOfPeak);
      EXPECT_GT(e.pixels, 40);
      EXPECT_LT(e.mean, 1e-3) << "e " << exponent << ", N " << n;
      EXPECT_LT(e.max, 2e-3) << "e " << exponent << ", N " << n;
      EXPECT_LT(e.worstOfPeak, 1e-3) << "e " << exponent << ", N " << n;
    }
}

// Two sphere lights one behind the other as a glossy floor sees them: the front one hides the back one in the
// reflection, as glossy rays see it (the highlight's visible share counts other lights in front as occluders).
// Image sums, cone against 1024 MIS glossy rays: measured 1.000; 1.41 while both highlights were added in full.
TEST(ConeReflection, ALightInFrontHidesTheLightBehindItInTheHighlight) {
  Scene s = glossyFloorScene(40, 0.9f, 48, 28);
  addSphereLight(s, {0, 1.5f, -3}, 0.6f, Color(5));
  addSphereLight(s, {0, 2.6f, -5.5f}, 1.0f, Color(5));
  auto sum = [&](ReflectionMode mode) {
    Scene t = s;
    t.render.reflections = mode;
    t.render.glossySamples = 1024;
    double total = 0;
    for (const Color& c : renderScene(t, RenderOptions{}).image.pixels) total += c.r;
    return total;
  };
  const double cone = sum(ReflectionMode::Cone), rays = sum(ReflectionMode::Rays);
  std::printf("two lights in line: image sum cone %.3f, rays %.3f (ratio %.4f)\n", cone, rays, cone / rays);
  EXPECT_NEAR(cone / rays, 1.0, 0.03);
}

namespace {

/// A glossy floor y = 0 (kd 0, ks, exponent e) seen by a camera at `eye` under a uniform background.
Scene backgroundFloorScene(float e, Vec3 eye, Color background) {
  Scene s;
  s.camera = Camera{eye, {0, 0, -3}, {0, 1, 0}, 50};
  s.render.width = 24;
  s.render.height = 16;
  s.render.spp = 1;
  s.render.reflections = ReflectionMode::Cone;
  s.background = background;
  addPlane(s, {0, 0, 0}, {0, 1, 0}, addMaterial(s, "glossy", Color(0), Color(0.8f), e));
  return s;
}

}  // namespace

// A uniformly bright background seen in a glossy surface: ks times the background times the lobe's mass above the
// surface (the below-horizon share brings 0). Grazing views put the horizon through the aperture. Tolerances:
// for exponents whose aperture holds 99 % of the lobe (renormalised: the tail is given the aperture's
// above-horizon share) where the horizon is outside the aperture (0.1 %), 0.8 % where it crosses it, 4 % for
// e = 3 (aperture capped at 65 deg, the 18 % tail estimated by 4 stratified rays).
TEST(ConeReflection, UniformBackgroundGivesKsTimesBackgroundAboveTheHorizon) {
  const Color bg(0.5f, 1.0f, 2.0f);
  for (float e : {3.0f, 40.0f, 400.0f})
    for (Vec3 eye : {Vec3{0, 3, 1}, Vec3{0, 0.4f, 2}}) {
      const Scene s = backgroundFloorScene(e, eye, bg);
      const Image img = renderScene(s, RenderOptions{}).image;
      const PinholeCamera cam(s.camera, s.render.width, s.render.height);
      double maxRel = 0, minMass = 1;
      int pixels = 0;
      for (int j = 0; j < s.render.height; ++j)
        for (int i = 0; i < s.render.width; ++i) {
          const Ray ray = cam.generateRay(i + 0.5f, j + 0.5f);
          if (ray.dir.y >= -1e-3f) continue;
          const Vec3 rr = reflect(ray.dir, {0, 1, 0});
          const double r3[3] = {rr.x, rr.y, rr.z}, n3[3] = {0, 1, 0};
          const double mass = phongLobeOverCap(r3, e, n3, 0.5 * kPiD, n3);
          const double exact = 0.8 * 2.0 * mass;
          maxRel = std::max(maxRel, std::fabs(img.at(i, j).b - exact) / exact);
          EXPECT_NEAR(img.at(i, j).r / img.at(i, j).b, 0.25, 1e-4);
          minMass = std::min(minMass, mass);
          ++pixels;
        }
      std::printf("uniform background e=%g eye y %.1f: %d pixels, lowest above-horizon mass %.3f, max rel error %.4f\n",
                  e, eye.y, pixels, minMass, maxRel);
      EXPECT_GT(pixels, 100);
      // Where the horizon crosses the aperture (grazing views) the weights are rescaled by the pixel area above
      // it: 0.3 % remains at N = 32 (5 % without). With e = 3 the capped aperture leaves 18 % of the lobe to 4
      // tail rays, one of which flipping across the horizon moves the answer by 4.5 %: bound 4 % (measured 1.7 %).
      EXPECT_LT(maxRel, e < 8 ? 0.04 : (minMass < 0.999 ? 0.008 : 1e-3)) << "e " << e << " eye y " << eye.y;
    }
}

// A very high exponent converges to the mirror image: a floor with e = 1e5 (aperture 0.55 deg) reflecting a lit
// diffuse sphere, against one mirror ray per pixel.
TEST(ConeReflection, VeryHighExponentConvergesToTheMirrorImage) {
  Scene s;
  s.camera = Camera{{0, 1.2f, 4}, {0, 0.3f, 0}, {0, 1, 0}, 40};
  s.render.width = 40;
  s.render.height = 30;
  s.render.spp = 1;
  s.background = Color(0.1f, 0.2f, 0.3f);
  addPlane(s, {0, 0, 0}, {0, 1, 0}, addMaterial(s, "sharp", Color(0), Color(1), 1e5f));
  addSphere(s, {0, 0.8f, 0}, 0.7f, addMaterial(s, "diffuse", Color(0.8f, 0.5f, 0.3f)));
  addSphereLight(s, {2, 4, 2}, 0.5f, Color(20));
  s.render.reflections = ReflectionMode::Mirror;
  const Image mirror = renderScene(s, RenderOptions{}).image;
  s.render.reflections = ReflectionMode::Cone;
  const Image cone = renderScene(s, RenderOptions{}).image;
  const PinholeCamera cam(s.camera, s.render.width, s.render.height);
  int pixels = 0, close = 0;
  double sumDiff = 0, sumMirror = 0;
  for (int j = 0; j < s.render.height; ++j)
    for (int i = 0; i < s.render.width; ++i) {
      const Ray ray = cam.generateRay(i + 0.5f, j + 0.5f);
      if (ray.dir.y >= 0) continue;
      const Vec3 p = ray.origin + ray.dir * (-ray.origin.y / ray.dir.y);
      if (intersectSphere(ray.origin, ray.dir, {0, 0.8f, 0}, 0.7f, 0, INFINITY) > 0) continue;  // the sphere itself
      const Vec3 r = reflect(ray.dir, {0, 1, 0});
      if (intersectSphere(p, r, {0, 0.8f, 0}, 0.7f, 0, INFINITY) < 0) continue;  // only the sphere's reflection
      // Not within 3 % of its reflected silhouette: there the 0.55 deg cone rightly mixes in the background.
      if (length(cross(Vec3{0, 0.8f, 0} - p, r)) > 0.97f * 0.7f) continue;
      const double m = mirror.at(i, j).luminance(), c = cone.at(i, j).luminance();
      sumDiff += std::fabs(c - m);
      sumMirror += m;
      close += std::fabs(c - m) < 0.05 * m + 1e-3;
      ++pixels;
    }
  std::printf("e = 1e5 vs mirror: %d reflection pixels, mean |diff| / mean %.4f, %d within 5%%\n", pixels,
              sumDiff / sumMirror, close);
  EXPECT_GT(pixels, 60);
  EXPECT_LT(sumDiff / sumMirror, 0.02);
  EXPECT_GE(close, 0.9 * pixels);
}

namespace {

Vec3 toF(const Vec3d& v) { return {float(v.x), float(v.y), float(v.z)}; }

/// Region of the surface seen by a bundle of directions (a 9 x 9 grid within `spread` radians) from `apex`
/// around `dir`: on the floor y = 0 (flat) or a sphere (convex). Returns the rms view-direction angle too.
GlossyRegion bundleRegion(const Vec3& apex, const Vec3& dir, double spread, bool sphere, const Vec3& c, float r,
                          double* rmsView, double* rmsNormal) {
  const Frame f = Frame::fromZ(dir);
  GlossyRegion g;
  double sv = 0, sn = 0, w = 0;
  Vec3 ns[81];
  int k = 0;
  for (int a = -4; a <= 4; ++a)
    for (int b = -4; b <= 4; ++b) {
      const Vec3 d = normalize(f.toWorld({float(spread * a / 4), float(spread * b / 4), 1}));
      Vec3 p, n;
      if (sphere) {
        const double t = intersectSphere(apex, d, c, r, 0, INFINITY);
        p = apex + d * float(t);
        n = normalize(p - c);
      } else {
        p = apex + d * (-apex.y / d.y);
        n = {0, 1, 0};
      }
      g.add(1.0, p, reflect(d, n), n);
      ns[k++] = n;
      sv += std::pow(std::acos(std::min(1.0f, dot(d, dir))), 2);
      w += 1;
    }
  const Vec3 meanN = normalize(toF(g.sumN));
  for (int q = 0; q < k; ++q) sn += std::pow(std::acos(std::min(1.0f, dot(ns[q], meanN))), 2);
  *rmsView = std::sqrt(sv / w);
  *rmsNormal = std::sqrt(sn / w);
  return g;
}

}  // namespace

// §5.1 spread of secondary cones: a flat surface keeps the spread of the view directions (a mirror is an
// isometry), a convex one widens it by about twice the normals' deviation, and a glossier material widens the
// aperture; the effective exponent follows 1/e' = 1/e + rho^2/2.
TEST(ConeReflection, SecondaryConeSpread) {
  const ConeReflectionOptions o;
  const Vec3 apex{0, 2, 0};
  const Vec3 dir = normalize(Vec3{0, -2, -2});
  const double spread = 0.05;
  double rvFlat, rnFlat, rvSph, rnSph;
  const GlossyRegion flat = bundleRegion(apex, dir, spread, false, {}, 0, &rvFlat, &rnFlat);
  // Sphere of radius 1 touching the floor's hit point from below, so the same bundle lands on it.
  const Vec3 top{0, 0, -2};
  const Vec3 c = top - Vec3{0, 1, 0};
  const GlossyRegion sph = bundleRegion(apex, dir, spread, true, c, 1.0f, &rvSph, &rnSph);
  const SecondaryCone sf = makeSecondaryCone(flat, 40, o);
  const SecondaryCone ss = makeSecondaryCone(sph, 40, o);
  std::printf("flat: view rms %.4f, mirror rms %.4f; sphere: view rms %.4f, normal rms %.4f, mirror rms %.4f\n",
              rvFlat, sf.rmsSpread, rvSph, rnSph, ss.rmsSpread);
  EXPECT_NEAR(sf.rmsSpread, rvFlat, 0.03 * rvFlat);                          // flat keeps the spread
  EXPECT_GT(ss.rmsSpread, rvSph + 1.5 * rnSph);                             // convex widens it by ~2x normals
  EXPECT_LT(ss.rmsSpread, rvSph + 2.5 * rnSph);
  EXPECT_NEAR(sf.exponent, 1 / (1.0 / 40 + 0.5 * sf.rmsSpread * sf.rmsSpread), 1e-6 * sf.exponent);
  EXPECT_GT(ss.halfAngle, sf.halfAngle);
  // Mirror axis of the flat region: the reflected bundle axis.
  const Vec3 r = reflect(dir, {0, 1, 0});
  EXPECT_GT(dot(sf.cone.axis, r), std::cos(0.002));
  // Glossier (lower exponent) -> wider; a single point keeps the seen lobe's own aperture.
  EXPECT_GT(makeSecondaryCone(flat, 10, o).halfAngle, sf.halfAngle);
  GlossyRegion point;
  point.add(1.0, {0, 0, -2}, r, {0, 1, 0});
  const SecondaryCone sp = makeSecondaryCone(point, 40, o);
  EXPECT_NEAR(sp.exponent, 40, 1e-3);  // float mirror directions: rho ~ 1e-4 rad
  EXPECT_NEAR(sp.halfAngle, phongHalfAngle(40, o.lobeMass), 1e-5);
  // The start disc radius is sqrt(2) times the region's rms footprint (a uniform disc's radius).
  const Vec3d cen = flat.sumP * (1.0 / flat.weight);
  const double rms = std::sqrt(flat.sumP2 / flat.weight - dot(cen, cen));
  EXPECT_NEAR(sf.cone.tMin * sf.cone.spread, std::sqrt(2.0) * rms, 1e-4 * rms);
  EXPECT_GT(rms, 0.05);
}

namespace {

/// A 24 x 16 scene, spp 1, cone reflections, ray shadows (the highlights' visibility then exact: the reflections
/// alone are judged), for the reflectors that see themselves.
Scene selfReflectionScene(const Camera& camera, int shadowSamples, int maxDepth) {
  Scene s;
  s.camera = camera;
  s.render.width = 24;
  s.render.height = 16;
  s.render.spp = 1;
  s.render.shadows = ShadowMode::Rays;
  s.render.shadowSamples = shadowSamples;
  s.render.maxDepth = maxDepth;
  s.render.reflections = ReflectionMode::Cone;
  return s;
}

/// An axis-aligned box [lo, hi] as one closed mesh of 12 triangles wound outwards.
void addBoxMesh(Scene& s, Vec3 lo, Vec3 hi, uint32_t mat) {
  Mesh m;
  for (int k = 0; k < 8; ++k) m.positions.push_back({k & 1 ? hi.x : lo.x, k & 2 ? hi.y : lo.y, k & 4 ? hi.z : lo.z});
  // Faces as corner quads (a, b, c, d) counter-clockwise seen from outside.
  const uint32_t faces[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  for (const auto& f : faces) {
    m.triangles.push_back({f[0], f[1], f[2]});
    m.triangles.push_back({f[0], f[2], f[3]});
  }
  m.material = mat;
  m.source = "box";
  s.meshes.push_back(std::move(m));
}

/// The lower half of a sphere (centre c, radius r) as an open mesh, `rings` x `segments` quads, wound outwards.
void addBowlMesh(Scene& s, Vec3 c, float r, int rings, int segments, uint32_t mat) {
  Mesh m;
  for (int i = 0; i <= rings; ++i) {
    const float th = 0.5f * float(kPiD) * float(i) / float(rings);  // 0 at the rim, pi/2 at the bottom
    for (int k = 0; k < segments; ++k) {
      const float ph = 2 * float(kPiD) * float(k) / float(segments);
      m.positions.push_back(c + Vec3{std::cos(th) * std::cos(ph), -std::sin(th), std::cos(th) * std::sin(ph)} * r);
    }
  }
  for (int i = 0; i < rings; ++i)
    for (int k = 0; k < segments; ++k) {
      const uint32_t a = uint32_t(i * segments + k), b = uint32_t(i * segments + (k + 1) % segments);
      const uint32_t cc = a + uint32_t(segments), d = b + uint32_t(segments);
      m.triangles.push_back({a, b, d});
      m.triangles.push_back({a, d, cc});
    }
  m.material = mat;
  m.source = "bowl";
  s.meshes.push_back(std::move(m));
}

double summedLuminance(const Image& img) {
  double sum = 0;
  for (const Color& c : img.pixels) sum += c.luminance();
  return sum;
}

double peakLuminance(const Image& img) {
  double peak = 0;
  for (const Color& c : img.pixels) peak = std::max(peak, double(c.luminance()));
  return peak;
}

/// Renders `s` and expects it black (peak luminance < 1e-3, mean < 1e-5), as rays render it.
void expectBlack(const Scene& s, const char* what) {
  const Image img = renderScene(s, RenderOptions{}).image;
  const double mean = summedLuminance(img) / (s.render.width * s.render.height), peak = peakLuminance(img);
  std::printf("%s: mean %.5f, peak %.5f\n", what, mean, peak);
  EXPECT_LT(peak, 1e-3) << what;
  EXPECT_LT(mean, 1e-5) << what;
}

/// Summed luminance of `s` rendered with cone reflections and with `glossySamples` MIS glossy rays.
std::pair<double, double> coneAndRays(Scene s, int glossySamples) {
  s.render.reflections = ReflectionMode::Cone;
  const double cone = summedLuminance(renderScene(s, RenderOptions{}).image);
  s.render.reflections = ReflectionMode::Rays;
  s.render.glossySamples = glossySamples;
  return {cone, summedLuminance(renderScene(s, RenderOptions{}).image)};
}

}  // namespace

// Issue 12: camera and a glossy floor inside a closed glossy sphere, the light outside. Nothing inside is lit, so
// every mode must render black; a secondary cone that leaves out the sphere it starts from (valid only for a
// convex object seen from outside) looked through the wall and found the light.
TEST(ConeReflection, ClosedSphereDoesNotLeakTheLightOutside) {
  // Ray shadows (cone shadows of a point inside a sphere are issue 12's other row); max_depth 2: the leak needs a
  // secondary cone, no more.
  Scene s = selfReflectionScene(Camera{{0, 0.5f, 3}, {0, -0.5f, 0}, {0, 1, 0}, 60}, 4, 2);
  addPlane(s, {0, -1, 0}, {0, 1, 0}, addMaterial(s, "floor", Color(0.3f), Color(0.6f), 20));
  addSphere(s, {0, 0, 0}, 5, addMaterial(s, "wall", Color(0.2f), Color(0.7f), 10));
  addSphereLight(s, {0, 8, 0}, 1.5f, Color(50));
  // Before the fix: mean 0.127, peak 0.83. What is left (peak 2e-4 at three bounces) is the highlights'
  // visibility rays where the light's cap grazes the horizon.
  expectBlack(s, "inside a closed sphere, light outside");
  // The wall still reflects what is inside: with the light inside too, the cone's image has the mean of rays'.
  s.lights[0].position = {0, 3, 0};
  s.lights[0].radius = 0.5f;
  const auto [cone, rays] = coneAndRays(s, 32);
  std::printf("light inside: summed luminance cone %.2f, rays %.2f\n", cone, rays);
  EXPECT_NEAR(cone, rays, 0.05 * rays);
}

// Issue 12: the camera inside a closed glossy mesh box, the light and a bright background outside. Nothing inside
// is lit: rays render black, and so must cones; a secondary cone that left out the mesh it starts from looked
// through the walls at the background.
TEST(ConeReflection, ClosedMeshBoxDoesNotLeakTheLightOutside) {
  Scene s = selfReflectionScene(Camera{{0.3f, 0.4f, 1.5f}, {-0.2f, -0.6f, -1}, {0, 1, 0}, 70}, 4, 2);
  s.background = Color(1.0f);
  addBoxMesh(s, {-2, -1, -2}, {2, 2, 2}, addMaterial(s, "wall", Color(0.2f), Color(0.7f), 10));
  addSphereLight(s, {0, 6, 0}, 1.5f, Color(50));
  expectBlack(s, "inside a closed mesh box, light outside");  // before: mean 0.41, peak 0.48
  // With the light inside, the walls reflect each other: the cone's image has the rays' mean.
  s.lights[0].position = {0.5f, 1.2f, -0.5f};
  s.lights[0].radius = 0.3f;
  s.render.maxDepth = 3;
  const auto [cone, rays] = coneAndRays(s, 64);
  std::printf("light inside the box: summed luminance cone %.2f, rays %.2f\n", cone, rays);
  EXPECT_NEAR(cone, rays, 0.05 * rays);
}

// A concave glossy mesh bowl reflecting itself (its inside sees its inside from the second bounce on), lit from
// above: cone reflections must give what rays give.
TEST(ConeReflection, ConcaveMeshBowlReflectsItself) {
  Scene s = selfReflectionScene(Camera{{0, 1.6f, 1.2f}, {0, -0.6f, 0}, {0, 1, 0}, 50}, 16, 3);
  addBowlMesh(s, {0, 0, 0}, 1, 12, 32, addMaterial(s, "bowl", Color(0.5f), Color(0.5f), 8));
  addSphereLight(s, {0.4f, 3, 0.3f}, 0.5f, Color(40));
  const auto [cone, rays] = coneAndRays(s, 256);
  std::printf("concave mesh bowl: summed luminance cone %.3f, rays %.3f\n", cone, rays);
  EXPECT_NEAR(cone, rays, 0.03 * rays);
}

// Glossy surfaces that see each other: every reflection cone sees glossy objects, each with its own secondary
// cone, so without a limit the cones grow geometrically with max_depth (inside this sphere about 2.2x per bounce:
// 176k cones per pixel at max_depth 11). Paths whose weight falls below ConeReflectionOptions::minPathWeight go to
// rays, which keeps the growth linear; the image keeps the rays' mean.
TEST(ConeReflection, CostGrowsLinearlyWithMaxDepthWhereGlossySurfacesSeeEachOther) {
  auto cones = [](int maxDepth) {
    Scene s = selfReflectionScene(Camera{{0, 0.5f, 3}, {0, -0.5f, 0}, {0, 1, 0}, 60}, 4, maxDepth);
    s.render.width = s.render.height = 4;
    addPlane(s, {0, -1, 0}, {0, 1, 0}, addMaterial(s, "floor", Color(0.3f), Color(0.5f), 20));
    addSphere(s, {0, 0, 0}, 5, addMaterial(s, "wall", Color(0.2f), Color(0.5f), 10));
    addSphereLight(s, {0, 3, 0}, 0.5f, Color(50));
    return renderScene(s, RenderOptions{}).counters.cones;
  };
  const double c4 = double(cones(4)), c12 = double(cones(12));
  std::printf("cones at max_depth 4: %.0f, at 12: %.0f\n", c4, c12);
  EXPECT_LT(c12, 4.0 * c4);  // linear: 3x; geometric growth at 2x per bounce: 256x
}

// A path's weight behind a mirror includes the mirror's reflectance: a glossy sphere seen only in a dark mirror
// (ks 0.01, times the sphere's 0.05: 5e-4 of the pixel, below minPathWeight) is left to rays, in a bright one (0.05)
// it traces cones.
TEST(ConeReflection, GlossySeenInADarkMirrorIsLeftToRays) {
  const auto cones = [](float mirrorKs) {
    Scene s;
    s.camera = Camera{{0, 0, 3}, {0, 0, 0}, {0, 1, 0}, 30};
    s.render.width = s.render.height = 8;
    s.render.spp = 1;
    s.render.shadows = ShadowMode::Hard;
    s.render.reflections = ReflectionMode::Cone;
    s.render.maxDepth = 2;
    s.background = Color(0.5f);
    addQuad(s, {-4, -4, 0}, {8, 0, 0}, {0, 8, 0}, addMaterial(s, "mirror", Color(0), Color(mirrorKs)));
    addSphere(s, {0, 0, 6}, 2, addMaterial(s, "gloss", Color(0.3f), Color(0.05f), 20.0f));
    addSphereLight(s, {0, 5, 3}, 0.5f, Color(20));
    return renderScene(s, RenderOptions{}).counters.cones;
  };
  EXPECT_EQ(cones(0.01f), 0u);
  EXPECT_GT(cones(1.0f), 0u);
}

// glossy_buffer / glossy_grid: the first bounce's N and M, deeper cones scaled with them; without glossy_buffer,
// 3/8 of cone_buffer.
TEST(ConeReflection, OptionsFromSettings) {
  // N, M at the first, second and deeper bounces.
  auto expect = [](const RenderSettings& rs, std::array<int, 6> want) {
    const ConeReflectionOptions o = ConeReflectionOptions::fromSettings(rs);
    const std::array<int, 6> got{o.resolution,          o.cells,         o.secondaryResolution,
                                 o.secondaryCells,      o.deepResolution, o.deepCells};
    EXPECT_EQ(got, want);
  };
  RenderSettings rs;
  expect(rs, {24, 5, 9, 2, 8, 1});
  // A cone past the first bounce gets a finer grid above a quarter of an average first-bounce cell's share.
  EXPECT_DOUBLE_EQ(ConeReflectionOptions::fromSettings(rs).finerGridWeight, 0.01);
  rs.coneBuffer = 8;
  expect(rs, {8, 5, 8, 2, 8, 1});
  rs.glossyBuffer = 128;
  rs.glossyGrid = 16;
  expect(rs, {128, 16, 48, 8, 32, 4});
}

namespace {

/// A reflection scratch whose buffer looks down the -z axis at a light and, below the axis, a floor plane; its
/// lobe table (e = 40) and row prefix sums.
struct StageSetup {
  static constexpr int kN = 32;
  ReflectionConeScratch L{kN, 1};
  std::vector<float> lobe = std::vector<float>(size_t(kN) * kN);
  std::vector<double> prefix = std::vector<double>(size_t(kN + 1) * kN);
  double mass = 0;
  StageSetup() {
    const float spread = std::tan(0.45f);
    mass = phongLobeWeights(kN, spread, 40, lobe.data());
    for (int j = 0; j < kN; ++j)
      for (int i = 0; i < kN; ++i) prefix[size_t(j) * (kN + 1) + i + 1] = prefix[size_t(j) * (kN + 1) + i] + lobe[j * kN + i];
    L.buffer.reset(Cone{{0, 0, 0}, {0, 0, -1}, spread, 0.01f, INFINITY});
    L.buffer.drawPlane({0, -1, 0}, {0, 1, 0}, {0, 0});
    L.buffer.drawLight({0.3f, 0.2f, -4}, 0.4f, SurfaceItem::ofLight(0));
    L.itemObject = {0, ReflectionConeScratch::kLightItem};
    L.lightWeight = {0};
  }
};

}  // namespace

// The horizon stage: a surface facing the cone's axis leaves all the lobe; one whose horizon passes through the
// axis keeps half of it (the lobe is symmetric), by area and not by pixel centres.
TEST(ConeReflectionStages, HorizonKeepsTheMassAboveTheSurface) {
  StageSetup s;
  const auto all = s.L.findHorizon(s.lobe.data(), s.prefix.data(), {0, 0, -1});
  EXPECT_NEAR(all.aboveTotal, s.mass, 1e-6);
  EXPECT_DOUBLE_EQ(all.scale, 1.0);
  const auto half = s.L.findHorizon(s.lobe.data(), s.prefix.data(), normalize(Vec3{0.3f, 1, 0}));
  EXPECT_NEAR(half.aboveTotal * half.scale, 0.5 * s.mass, 2e-3 * s.mass);
  EXPECT_LT(half.aboveTotal, 0.9 * s.mass);
}

// The per-cell sums: the floor's entries, the light and the background share exactly the mass above the
// horizon; the light keeps its area shares; every entry's shade pixel shows the floor inside its own cell.
TEST(ConeReflectionStages, CellSumsShareTheMassAndShadePixelsShowTheirObject) {
  for (int M : {1, 4, 8}) {
    StageSetup s;
    const auto h = s.L.findHorizon(s.lobe.data(), s.prefix.data(), {0, 0, -1});
    s.L.sumCells(s.lobe.data(), M, h.aboveTotal);
    double entries = 0;
    for (const auto& en : s.L.entries) {
      entries += en.w;
      ASSERT_GE(en.pi, 0);
      EXPECT_EQ(s.L.buffer.itemAt(en.pi, en.pj), 0u) << "shade pixel on the floor";
      const int N = StageSetup::kN;
      EXPECT_EQ(int(en.cell), (en.pj * M / N) * M + en.pi * M / N) << "inside its cell";
    }
    EXPECT_NEAR(entries + s.L.lightWeight[0] + s.L.backgroundWeight, h.aboveTotal, 1e-6);
    EXPECT_GT(entries, 0.1 * s.mass);
    EXPECT_GT(s.L.lightWeight[0], 0.0);
    EXPECT_GT(s.L.backgroundWeight, 0.0);
    // The floor fills the lower half's cells (less the corners outside the disc), one entry each.
    EXPECT_LE(s.L.entries.size(), size_t(std::max(1, M * M / 2)));
    EXPECT_GE(s.L.entries.size(), size_t(std::max(1, M * M / 2 - 4)));
  }
}

// The warped grid: its edges partition the buffer (strictly increasing, 0 .. N); warp 1 gives every column the
// same lobe mass within a pixel column's worth, warp 1/4 shrinks the middle cells below the uniform grid's; and
// the per-cell sums still share exactly the mass above the horizon.
TEST(ConeReflectionStages, WarpedGridFollowsTheLobe) {
  const int N = StageSetup::kN, M = 4;
  for (double warp : {0.25, 1.0}) {
    StageSetup s;
    const auto h = s.L.findHorizon(s.lobe.data(), s.prefix.data(), {0, 0, -1});
    s.L.sumCells(s.lobe.data(), M, h.aboveTotal, warp);
    ASSERT_EQ(s.L.cellX.size(), size_t(M + 1));
    ASSERT_EQ(s.L.cellY.size(), size_t(M + 1));
    EXPECT_EQ(s.L.cellX.front(), 0);
    EXPECT_EQ(s.L.cellX.back(), N);
    for (int k = 0; k < M; ++k) EXPECT_LT(s.L.cellX[k], s.L.cellX[k + 1]);
    EXPECT_LT(s.L.cellX[2] - s.L.cellX[1], N / M) << "middle columns narrower than uniform, warp " << warp;
    EXPECT_LT(s.L.cellY[2] - s.L.cellY[1], N / M) << "middle rows narrower than uniform, warp " << warp;
    double entries = 0;
    for (const auto& en : s.L.entries) {
      entries += en.w;
      const auto c = s.L.cellAt(en.cell);
      ASSERT_GE(en.pi, 0);
      EXPECT_TRUE(en.pi >= c.i0 && en.pi < c.i1 && en.pj >= c.j0 && en.pj < c.j1) << "shade pixel in its cell";
    }
    EXPECT_NEAR(entries + s.L.lightWeight[0] + s.L.backgroundWeight, h.aboveTotal, 1e-6);
    if (warp == 1.0) {
      // Column masses equal to within the largest single column's mass (edges fall on pixel boundaries).
      double largest = 0, col[M] = {};
      for (int i = 0; i < N; ++i) {
        double column = 0;
        for (int j = 0; j < N; ++j) column += s.lobe[size_t(j) * N + i];
        largest = std::max(largest, column);
        const int k = int(std::upper_bound(s.L.cellX.begin(), s.L.cellX.end(), i) - s.L.cellX.begin()) - 1;
        col[k] += column;
      }
      for (int k = 0; k < M; ++k) EXPECT_NEAR(col[k], s.mass / M, largest) << "column " << k;
    }
  }
}
