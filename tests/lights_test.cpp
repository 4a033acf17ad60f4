// The lights behind the light interface (issue 13): quad and sun in the hard, rays and cone shadow modes and seen
// by camera and reflection rays, against closed forms; the rectangle sampler against a chi-square test.
#include <gtest/gtest.h>

#include <cmath>

#include "accel/ray_accel.h"
#include "chi2.h"
#include "core/rng.h"
#include "core/spherical.h"
#include "lights/light.h"
#include "lights/polygon_cosine.h"
#include "lights/spherical_rectangle.h"
#include "render/camera.h"
#include "render/renderer.h"
#include "scene/scene_json.h"
#include "test_scenes.h"

using namespace ct;
using namespace ct::test;

namespace {

Vec3d toD(const Vec3& v) { return {v.x, v.y, v.z}; }

/// Form factor from a point to a parallel rectangle at height h with one corner straight above it and sides
/// a h, b h (signed: odd in a and b), the classic closed form (Howell's catalogue, C-11):
/// F = 1/(2 pi) [a/sqrt(1+a^2) atan(b/sqrt(1+a^2)) + b/sqrt(1+b^2) atan(a/sqrt(1+b^2))].
double cornerFormFactor(double a, double b) {
  const double sa = std::sqrt(1 + a * a), sb = std::sqrt(1 + b * b);
  return (a / sa * std::atan(b / sa) + b / sb * std::atan(a / sb)) / (2 * kPiD);
}

/// Integral of cos over the directions from (px, 0, pz) (normal +y) to the rectangle [x0, x1] x [z0, z1] at
/// height h: pi times the form factor, by superposing four corner rectangles.
double parallelRectangleCosine(double px, double pz, double x0, double x1, double z0, double z1, double h) {
  auto F = [&](double x, double z) { return cornerFormFactor((x - px) / h, (z - pz) / h); };
  return kPiD * (F(x1, z1) - F(x0, z1) - F(x1, z0) + F(x0, z0));
}

/// Solid angle of the triangle a, b, c seen from the origin (Van Oosterom & Strackee 1983).
double triangleSolidAngle(const Vec3d& a, const Vec3d& b, const Vec3d& c) {
  const double la = length(a), lb = length(b), lc = length(c);
  const double num = std::fabs(dot(a, cross(b, c)));
  const double den = la * lb * lc + dot(a, b) * lc + dot(a, c) * lb + dot(b, c) * la;
  double omega = 2 * std::atan2(num, den);
  if (omega < 0) omega += 2 * kPiD;
  return omega;
}

/// A floor y = 0 of diffuse colour kd, seen straight down from `height` over [-half, half]^2.
Scene floorView(float kd, float height, float half, int size) {
  Scene s;
  s.camera = Camera{{0, height, 0}, {0, 0, 0}, {0, 0, -1}, 2.0f * std::atan(half / height) * 180.0f / kPi};
  s.render.width = s.render.height = size;
  s.render.spp = 1;
  addPlane(s, {0, 0, 0}, {0, 1, 0}, addMaterial(s, "floor", Color(kd)));
  return s;
}

Vec3 floorPoint(const Scene& s, int i, int j) {
  const Ray r = PinholeCamera(s.camera, s.render.width, s.render.height).generateRay(i + 0.5f, j + 0.5f);
  return r.origin + r.dir * (-r.origin.y / r.dir.y);
}

Image render(Scene s, ShadowMode mode, Aov aov = Aov::Color, int samples = 16) {
  s.render.shadows = mode;
  s.render.shadowSamples = samples;
  RenderOptions o;
  o.aov = aov;
  return renderScene(s, o).image;
}

/// Cosine integral from a point to a parallel disc of radius R centred at lateral offset rho and height h: pi
/// times the classic form factor 1/2 (1 - (h^2 + rho^2 - R^2) / sqrt((h^2 + rho^2 + R^2)^2 - 4 rho^2 R^2)).
double parallelDiskCosine(double rho, double h, double R) {
  const double a = h * h + rho * rho;
  return kPiD * 0.5 * (1 - (a - R * R) / std::sqrt((a + R * R) * (a + R * R) - 4 * rho * rho * R * R));
}

constexpr ShadowMode kModes[] = {ShadowMode::Hard, ShadowMode::Rays, ShadowMode::Cone};

/// Largest relative error over the image of a floorView scene against exact(floor point).
template <class Exact>
double maxRelativeError(const Scene& s, const Image& img, const Exact& exact) {
  double worst = 0;
  for (int j = 0; j < s.render.height; ++j)
    for (int i = 0; i < s.render.width; ++i) {
      const double e = exact(floorPoint(s, i, j));
      worst = std::max(worst, std::fabs(img.at(i, j).r - e) / e);
    }
  return worst;
}

}  // namespace

// Lambert's edge formula against the parallel-rectangle closed form, and with the horizon cutting the rectangle
// against a brute-force area integral of cos_r cos_l / d^2.
TEST(PolygonCosine, MatchesClosedFormAndClipsAtTheHorizon) {
  const Vec3d rect[4] = {{-0.5, 2, -1}, {1.5, 2, -1}, {1.5, 2, 0.5}, {-0.5, 2, 0.5}};
  for (const Vec3d p : {Vec3d{0, 0, 0}, Vec3d{3, 0, -2}, Vec3d{0.2, 1.9, 0.1}}) {
    Vec3d v[4];
    for (int i = 0; i < 4; ++i) v[i] = rect[i] - p;
    const double exact = parallelRectangleCosine(p.x, p.z, -0.5, 1.5, -1, 0.5, 2 - p.y);
    EXPECT_NEAR(polygonCosineIntegral(v, 4, {0, 1, 0}), exact, 1e-12 * (1 + exact));
  }
  // A receiver tilted so that its horizon cuts the rectangle.
  const Vec3d p{2.5, 1.2, 0}, n = normalize(Vec3d{-1, 0.3, 0.2});
  Vec3d v[4];
  for (int i = 0; i < 4; ++i) v[i] = rect[i] - p;
  double brute = 0;
  const int K = 1000;
  for (int a = 0; a < K; ++a)
    for (int b = 0; b < K; ++b) {
      const Vec3d q{-0.5 + 2.0 * (a + 0.5) / K, 2, -1 + 1.5 * (b + 0.5) / K};
      const Vec3d d = q - p;
      const double r2 = dot(d, d), cr = dot(d, n) / std::sqrt(r2), cl = std::fabs(d.y) / std::sqrt(r2);
      if (cr > 0) brute += cr * cl / r2;
    }
  brute *= 2.0 * 1.5 / (double(K) * K);
  const double clipped = polygonCosineIntegral(v, 4, n);
  EXPECT_GT(clipped, 0.05);
  EXPECT_NEAR(clipped, brute, 2e-4 * brute);
  EXPECT_EQ(polygonCosineIntegral(v, 4, {0, -1, 0}), 0.0);  // wholly below the horizon
}

// Ureña et al.'s sampler: uniform in solid angle over the rectangle (cells of the rectangle hit with the
// probability of their own solid angle, from an independent formula), with its solid angle right.
TEST(SphericalRectangle, SamplesUniformlyInSolidAngle) {
  const Vec3d corner{-0.7, 1.5, -0.4}, ex{1.6, 0, 0}, ey{0, 0.3, 1.1};  // tilted out of every axis plane
  for (const Vec3d p : {Vec3d{0, 0, 0}, Vec3d{2, 0.5, 1}, Vec3d{0.1, 1.45, 0.2}}) {
    const SphericalRectangle rect(p, corner, ex, ey);
    const int G = 12;
    std::vector<double> expected(G * G), observed(G * G, 0.0);
    double total = 0;
    for (int a = 0; a < G; ++a)
      for (int b = 0; b < G; ++b) {
        const Vec3d c00 = corner + ex * (double(a) / G) + ey * (double(b) / G) - p;
        const Vec3d c10 = c00 + ex * (1.0 / G), c11 = c10 + ey * (1.0 / G), c01 = c00 + ey * (1.0 / G);
        expected[a * G + b] = triangleSolidAngle(c00, c10, c11) + triangleSolidAngle(c00, c11, c01);
        total += expected[a * G + b];
      }
    EXPECT_NEAR(rect.solidAngle(), total, 1e-9 * total);
    const int n = 200000;
    Rng rng(7);
    for (int k = 0; k < n; ++k) {
      const Vec3d q = rect.sample(rng.nextFloat(), rng.nextFloat()) - corner;
      const double s = dot(q, ex) / dot(ex, ex), t = dot(q, ey) / dot(ey, ey);
      ASSERT_TRUE(s >= -1e-9 && s <= 1 + 1e-9 && t >= -1e-9 && t <= 1 + 1e-9) << s << " " << t;
      observed[std::min(G - 1, int(s * G)) * G + std::min(G - 1, int(t * G))] += 1;
    }
    for (double& e : expected) e *= n / total;
    const chi2::Result r = chi2::testCounts(observed, expected);
    EXPECT_TRUE(r.passes(chi2::sidakSignificance(0.01, 3))) << r.message << " p = " << r.pValue;
  }
}

// A rectangle light over a floor, nothing in between: every mode gives kd/pi L times the closed form (rays to
// their noise); the camera sees its front, not its back.
TEST(QuadLight, UnoccludedFloorMatchesClosedFormInEveryMode) {
  Scene s = floorView(0.5f, 1.5f, 3.0f, 24);
  addQuadLight(s, {-0.5f, 2, -1}, {2, 0, 0}, {0, 0, 1.5f}, Color(4));  // cross(e1, e2) = -y: emits down
  for (const ShadowMode mode : kModes) {
    const double maxRel = maxRelativeError(s, render(s, mode, Aov::Color, 256), [](const Vec3& p) {
      return 0.5 / kPiD * 4 * parallelRectangleCosine(p.x, p.z, -0.5, 1.5, -1, 0.5, 2);
    });
    EXPECT_LT(maxRel, mode == ShadowMode::Rays ? 0.02 : 1e-4) << toString(mode);
  }
  // Seen from below it shows its radiance; from above (its back) it is not there: the floor under it shows.
  Scene up = s;
  up.camera = Camera{{0.5f, 0.5f, -0.25f}, {0.5f, 2, -0.25f}, {0, 0, -1}, 10};
  EXPECT_FLOAT_EQ(render(up, ShadowMode::Cone).at(up.render.width / 2, up.render.height / 2).r, 4.0f);
  Scene back = s;
  back.camera = Camera{{0.5f, 3, -0.25f}, {0.5f, 0, -0.25f}, {0, 0, -1}, 10};
  const double under = 0.5 / kPiD * 4 * parallelRectangleCosine(0.5, -0.25, -0.5, 1.5, -1, 0.5, 2);
  EXPECT_NEAR(render(back, ShadowMode::Cone).at(12, 12).r, under, 1e-4 * under);
  // Turned to emit up, away from the floor: the floor is dark in every mode, and the camera above sees its front.
  Scene down = s;
  down.lights[0].position.y = 0.5f;
  down.lights[0].edge1 = {0, 0, 1.5f};
  down.lights[0].edge2 = {2, 0, 0};
  for (const ShadowMode mode : kModes) {
    const Image img = render(down, mode);
    EXPECT_EQ(img.at(1, 1).r, 0.0f) << toString(mode);  // a floor point beside it
    EXPECT_FLOAT_EQ(img.at(12, 12).r, 4.0f) << toString(mode);
  }
}

// The sun on a plane: E cos(theta) in every mode, and seen in its own direction with radiance E / (pi sin^2 a).
TEST(SunLight, PlaneGetsIrradianceTimesCosineInEveryMode) {
  Scene s = floorView(0.5f, 1.5f, 3.0f, 8);
  const Vec3 travel = normalize(Vec3{1, -2, 0.5f});
  addSunLight(s, travel, Color(3));
  const double exact = 0.5 / kPiD * 3 * dot(Vec3{0, 1, 0}, -travel);
  for (const ShadowMode mode : kModes) {
    const Image img = render(s, mode, Aov::Color, 16);
    for (int j = 0; j < 8; ++j)
      for (int i = 0; i < 8; ++i)
        EXPECT_NEAR(img.at(i, j).r, exact, (mode == ShadowMode::Rays ? 3e-4 : 1e-5) * exact) << toString(mode);
  }
  Scene look = s;
  look.camera = Camera{{0, 1, 0}, Vec3{0, 1, 0} - travel, {0, 1, 0}, 0.1f};
  const double a = 0.5 * 0.53 * kPiD / 180;
  EXPECT_NEAR(render(look, ShadowMode::Cone).at(4, 4).r, 3 / (kPiD * std::sin(a) * std::sin(a)), 1.0);
}

// Behind a sphere: the cone's visible fraction against 4096 shadow rays (quad) and against the exact overlap of
// two caps (sun); hard shadows against the exact test of the ray to the light's centre.
TEST(QuadAndSunLights, VisibilityBehindSphereMatchesRaysAndExact) {
  for (int which = 0; which < 2; ++which) {
    Scene s = floorView(0.5f, 1.2f, 2.0f, 20);
    s.render.coneBuffer = 64;
    const Vec3 c{0.2f, 1.6f, 0.1f};  // above the camera: every pixel sees the floor
    const float r = 0.35f;
    addSphere(s, c, r, 0);
    const Vec3 travel = normalize(Vec3{0.3f, -1, 0.2f});
    if (which == 0) addQuadLight(s, {-1, 2.5f, -0.75f}, {2, 0, 0}, {0, 0, 1.5f}, Color(2));
    else addSunLight(s, travel, Color(2), 16.0f);  // a wide sun, for a penumbra over many pixels
    const Image cone = render(s, ShadowMode::Cone, Aov::Visibility);
    const Image hard = render(s, ShadowMode::Hard, Aov::Visibility);
    const Image rays = which == 0 ? render(s, ShadowMode::Rays, Aov::Visibility, 4096) : Image();
    const RayAccel accel(s);
    double sum = 0, worst = 0;
    int penumbra = 0;
    for (int j = 0; j < 20; ++j)
      for (int i = 0; i < 20; ++i) {
        const Vec3 p = floorPoint(s, i, j);
        const Vec3 spawn = offsetRayOrigin(p, {0, 1, 0});
        double ref;
        if (which == 0) {
          ref = rays.at(i, j).r;
        } else {
          const double a1 = 8.0 * kPiD / 180, d = length(toD(c - spawn));
          const double a2 = std::asin(r / d), gamma = angleBetween(toD(-travel), toD(c - spawn));
          ref = 1 - capOverlapSolidAngle(a1, a2, gamma) / capSolidAngle(a1);
        }
        const double err = std::fabs(cone.at(i, j).r - ref);
        sum += err;
        worst = std::max(worst, err);
        penumbra += ref > 0.05 && ref < 0.95;
        const std::optional<LightSample> centre = accel.light(0).towardsCentre(spawn);
        ASSERT_TRUE(centre);
        const bool blocked = intersectSphere(spawn, centre->dir, c, r, 0.0, centre->distance) >= 0;
        EXPECT_EQ(hard.at(i, j).r, blocked ? 0.0f : 1.0f) << which << " pixel " << i << "," << j;
      }
    EXPECT_GT(penumbra, 20) << which;
    EXPECT_LT(sum / 400, which == 0 ? 6e-3 : 3e-3) << which;
    EXPECT_LT(worst, 0.05) << which;
  }
}

// Glossy and mirror floors see the new lights: the cone reflection against distributed rays, the mirror exactly.
TEST(QuadAndSunLights, SeenByReflectionRaysAndCones) {
  for (int which = 0; which < 2; ++which) {
    Scene s;
    s.camera = Camera{{0, 1, 3}, {0, 0, 0}, {0, 1, 0}, 40};
    s.render.width = 24;
    s.render.height = 16;
    s.render.spp = 1;
    s.render.glossySamples = 256;
    addPlane(s, {0, 0, 0}, {0, 1, 0}, addMaterial(s, "glossy", Color(0), Color(0.5f), 30.0f));
    if (which == 0) addQuadLight(s, {-0.5f, 1, -1.5f}, {1, 0, 0}, {0, 0.5f, -0.5f}, Color(2));
    else addSunLight(s, {0, -0.45f, 1}, Color(1), 6.0f);
    s.render.reflections = ReflectionMode::Rays;
    const Image rays = render(s, ShadowMode::Cone);
    s.render.reflections = ReflectionMode::Cone;
    const Image cone = render(s, ShadowMode::Cone);
    double sumRays = 0, sumDiff = 0;
    for (int j = 0; j < 16; ++j)
      for (int i = 0; i < 24; ++i) {
        sumRays += rays.at(i, j).r;
        sumDiff += std::fabs(cone.at(i, j).r - rays.at(i, j).r);
      }
    EXPECT_GT(sumRays, 0.5) << which;  // the highlight is in view
    EXPECT_LT(sumDiff / sumRays, 0.1) << which;
  }
}

// A disc light over a floor, nothing in between: every mode gives kd/pi L times the parallel-disc closed form;
// tilted receivers (the horizon cutting the disc) against a brute-force area integral.
TEST(DiskLight, UnoccludedFloorMatchesClosedFormInEveryMode) {
  Scene s = floorView(0.5f, 1.5f, 3.0f, 24);
  addDiskLight(s, {0.3f, 2, -0.2f}, {0, -1, 0}, 0.8f, Color(4));
  for (const ShadowMode mode : kModes) {
    const double maxRel = maxRelativeError(s, render(s, mode, Aov::Color, 256), [](const Vec3& p) {
      return 0.5 / kPiD * 4 * parallelDiskCosine(std::hypot(p.x - 0.3, p.z + 0.2), 2, 0.8);
    });
    EXPECT_LT(maxRel, mode == ShadowMode::Rays ? 0.03 : 1e-4) << toString(mode);
  }
  const RayAccel accel(s);
  const LightSource& disk = accel.light(0);
  for (const Vec3 n : {normalize(Vec3{1, 0.2f, 0}), normalize(Vec3{-0.5f, 0.1f, 1}), Vec3{0, 1, 0}}) {
    const Vec3 p{1.1f, 1.6f, 0.3f};
    double brute = 0;
    const int K = 1200;
    for (int a = 0; a < K; ++a)
      for (int b = 0; b < K; ++b) {
        const double x = -0.8 + 1.6 * (a + 0.5) / K, z = -0.8 + 1.6 * (b + 0.5) / K;
        if (x * x + z * z > 0.64) continue;
        const Vec3d d{0.3 + x - p.x, 2.0 - p.y, -0.2 + z - p.z};
        const double r2 = dot(d, d), cr = dot(d, toD(n)) / std::sqrt(r2), cl = d.y / std::sqrt(r2);
        if (cr > 0) brute += cr * cl / r2;
      }
    brute *= 1.6 * 1.6 / (double(K) * K);
    EXPECT_NEAR(disk.unoccludedCosine(p, n), brute, 2e-3 * brute + 1e-6) << n.x;
  }
}

// The disc's area sampler: its hit points uniform over the disc (polar cells of equal area), and its solid-angle
// pdf integrating to 1 over the directions (midpoint rule over the sampler's own unit square, where the pdf times
// the Jacobian sr per unit square must be 1 everywhere).
TEST(DiskLight, SamplerIsUniformInAreaWithAConsistentPdf) {
  Scene s;
  addDiskLight(s, {0.2f, 1.5f, -0.3f}, normalize(Vec3{0.3f, -1, 0.2f}), 0.7f, Color(1));
  const RayAccel accel(s);
  const LightSource& disk = accel.light(0);
  const Vec3 p{0.5f, 0, 0.4f};
  const Vec3 c{0.2f, 1.5f, -0.3f}, n = normalize(Vec3{0.3f, -1, 0.2f});
  const Frame f = Frame::fromZ(n);
  const int R = 8, P = 16, samples = 100000;
  std::vector<double> observed(R * P, 0.0), expected(R * P, double(samples) / (R * P));
  Rng rng(11);
  double invPdfSum = 0;
  for (int k = 0; k < samples; ++k) {
    const std::optional<LightSample> ls = disk.sample(p, {rng.nextFloat(), rng.nextFloat()});
    ASSERT_TRUE(ls);
    const Vec3 q = p + ls->dir * ls->distance - c;
    const double u = dot(q, f.s) / 0.7, v = dot(q, f.t) / 0.7;
    ASSERT_LT(std::fabs(dot(q, n)), 1e-4);
    const double r2 = u * u + v * v;
    ASSERT_LE(r2, 1 + 1e-4);
    double phi = std::atan2(v, u);
    if (phi < 0) phi += 2 * kPiD;
    observed[std::min(R - 1, int(r2 * R)) * P + std::min(P - 1, int(phi / (2 * kPiD) * P))] += 1;
    EXPECT_NEAR(disk.pdf(p, ls->dir), ls->pdf, 1e-3 * ls->pdf);
    invPdfSum += 1 / ls->pdf;
  }
  const chi2::Result r = chi2::testCounts(observed, expected);
  EXPECT_TRUE(r.passes(0.01)) << r.message << " p = " << r.pValue;
  // E[1 / pdf] is the disc's solid angle, by the independent cosine-free closed form of a disc seen off-axis
  // (here: the brute-force area integral of cos_l / d^2).
  double omega = 0;
  const int K = 800;
  for (int a = 0; a < K; ++a)
    for (int b = 0; b < K; ++b) {
      const double x = -1 + 2.0 * (a + 0.5) / K, y = -1 + 2.0 * (b + 0.5) / K;
      if (x * x + y * y > 1) continue;
      const Vec3 q = c + (f.s * float(x) + f.t * float(y)) * 0.7f - p;
      omega += -dot(q, n) / std::pow(length(q), 3.0f);
    }
  omega *= 0.49 * 4.0 / (double(K) * K);
  EXPECT_NEAR(invPdfSum / samples, omega, 0.01 * omega);
}

// A spot: as a point, I f(theta) cos / d^2 with the smoothstep falloff, dark outside its cone; with a radius, the
// sphere light of radiance I / (pi r^2) scaled by f at the receiver, in every mode.
TEST(SpotLight, FloorGetsTheFalloffTimesThePointOrSphereTerm) {
  for (const float radius : {0.0f, 0.3f}) {
    Scene s = floorView(0.5f, 1.5f, 3.0f, 24);
    addSpotLight(s, {0.2f, 2.5f, 0}, {0.1f, -1, 0}, 30, 10, Color(6), radius);
    const Vec3 axis = normalize(Vec3{0.1f, -1, 0});
    for (const ShadowMode mode : kModes) {
      const Image img = render(s, mode, Aov::Color, 256);
      int dark = 0, ramp = 0;
      for (int j = 0; j < 24; ++j)
        for (int i = 0; i < 24; ++i) {
          const Vec3 p = floorPoint(s, i, j);
          const Vec3 v = p - Vec3{0.2f, 2.5f, 0};
          const double d = length(v), c = dot(v, axis) / d;
          const double cosOuter = std::cos(30 * kPiD / 180), cosInner = std::cos(20 * kPiD / 180);
          const double t = std::clamp((c - cosOuter) / (cosInner - cosOuter), 0.0, 1.0), f = t * t * (3 - 2 * t);
          const double cosR = -v.y / d;
          const double term = radius > 0 ? sphereLightCosineIntegral(radius / d, cosR) / (kPiD * radius * radius)
                                         : cosR / (d * d);
          const double exact = 0.5 / kPiD * 6 * f * term;
          EXPECT_NEAR(img.at(i, j).r, exact, (mode == ShadowMode::Rays && radius > 0 ? 0.02 : 1e-4) * exact + 1e-7)
              << toString(mode) << " radius " << radius << " pixel " << i << "," << j;
          dark += f == 0;
          ramp += f > 0 && f < 1;
        }
      EXPECT_GT(dark, 20);
      EXPECT_GT(ramp, 20);
    }
  }
}

// Behind a sphere, for the disc and the spot with a radius: the cone's visible fraction against 4096 rays.
TEST(DiskAndSpotLights, VisibilityBehindSphereMatchesRays) {
  for (int which = 0; which < 2; ++which) {
    Scene s = floorView(0.5f, 1.2f, 2.0f, 20);
    addSphere(s, {0.2f, 1.6f, 0.1f}, 0.35f, 0);  // above the camera: every pixel sees the floor
    if (which == 0) addDiskLight(s, {0, 2.5f, 0}, {0.2f, -1, 0}, 0.9f, Color(2));
    else addSpotLight(s, {0, 3, 0}, {0, -1, 0}, 80, 10, Color(2), 0.6f);
    const Image cone = render(s, ShadowMode::Cone, Aov::Visibility);
    const Image rays = render(s, ShadowMode::Rays, Aov::Visibility, 4096);
    double sum = 0, worst = 0;
    int penumbra = 0;
    for (int j = 0; j < 20; ++j)
      for (int i = 0; i < 20; ++i) {
        const double err = std::fabs(cone.at(i, j).r - rays.at(i, j).r);
        sum += err;
        worst = std::max(worst, err);
        penumbra += rays.at(i, j).r > 0.05 && rays.at(i, j).r < 0.95;
      }
    EXPECT_GT(penumbra, 20) << which;
    EXPECT_LT(sum / 400, 6e-3) << which;
    EXPECT_LT(worst, 0.05) << which;
  }
}

namespace {

/// A scene without objects, up to its `lights` array.
const std::string kLightsPrefix =
    R"({"camera": {"eye": [0, 1, 5], "look_at": [0, 0, 0], "fov": 40}, "image": {"width": 8, "height": 8},
        "objects": [], "lights": )";

/// The message loading `lights` (a JSON array text) gives, or "" when it loads.
std::string lightsError(const std::string& lights) {
  try {
    parseSceneText(kLightsPrefix + lights + "}", "t.json", ".");
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

// The scene format's keys of the new lights, exactly as the issue names them, and located messages for bad values.
TEST(LightsJson, KeysAreReadAndBadValuesNamed) {
  const Scene s = parseSceneText(kLightsPrefix + R"([
      {"type": "quad", "origin": [0, 2, 0], "edge1": [1, 0, 0], "edge2": [0, 0, 2], "radiance": [1, 2, 3]},
      {"type": "disk", "center": [0, 3, 0], "normal": [0, -2, 0], "radius": 0.5, "radiance": [4, 4, 4]},
      {"type": "sun", "direction": [0, -1, -1], "irradiance": [2, 2, 2]},
      {"type": "sun", "direction": [1, -1, 0], "angular_diameter": 2, "irradiance": [1, 1, 1]},
      {"type": "spot", "position": [1, 4, 0], "direction": [0, -1, 0], "cone_angle": 30, "falloff_angle": 5,
       "intensity": [9, 9, 9], "radius": 0.1}]})",
                                 "t.json", ".");
  ASSERT_EQ(s.lights.size(), 5u);
  EXPECT_EQ(s.lights[0].type, Light::Type::Quad);
  EXPECT_EQ(s.lights[0].edge2, (Vec3{0, 0, 2}));
  EXPECT_EQ(s.lights[0].power, (Color{1, 2, 3}));
  EXPECT_EQ(s.lights[1].type, Light::Type::Disk);
  EXPECT_EQ(s.lights[1].direction, (Vec3{0, -1, 0}));
  EXPECT_EQ(s.lights[1].radius, 0.5f);
  EXPECT_EQ(s.lights[2].type, Light::Type::Sun);
  EXPECT_EQ(s.lights[2].angleDeg, 0.53f);  // the default
  EXPECT_NEAR(s.lights[2].direction.z, -std::sqrt(0.5f), 1e-6);
  EXPECT_EQ(s.lights[3].angleDeg, 2.0f);
  EXPECT_EQ(s.lights[4].type, Light::Type::Spot);
  EXPECT_EQ(s.lights[4].angleDeg, 30.0f);
  EXPECT_EQ(s.lights[4].falloffDeg, 5.0f);
  EXPECT_EQ(s.lights[4].radius, 0.1f);
  EXPECT_EQ(s.lights[4].objectIndex, 4);

  EXPECT_EQ(lightsError(R"([{"type": "quad", "origin": [0, 2, 0], "edge1": [1, 0, 0], "edge2": [1, 0, 2],
      "radiance": [1, 1, 1]}])").rfind("t.json: lights[0].edge2: must be perpendicular to edge1", 0), 0u);
  EXPECT_NE(lightsError(R"([{"type": "point", "position": [0, 1, 0], "intensity": [1, 1, 1]},
      {"type": "disk", "center": [0, 3, 0], "normal": [0, 0, 0], "radius": 1, "radiance": [1, 1, 1]}])")
                .find("lights[1].normal: must be a non-zero"),
            std::string::npos);
  EXPECT_EQ(lightsError(R"([{"type": "sun", "direction": [0, -1, 0], "angular_diameter": 120,
      "irradiance": [1, 1, 1]}])"),
            "t.json: lights[0].angular_diameter: must be <= 90 degrees, got 120");
  EXPECT_EQ(lightsError(R"([{"type": "spot", "position": [0, 1, 0], "direction": [0, -1, 0], "cone_angle": 20,
      "falloff_angle": 25, "intensity": [1, 1, 1]}])"),
            "t.json: lights[0].falloff_angle: must be in [0, cone_angle = 20] degrees, got 25");
  EXPECT_NE(lightsError(R"([{"type": "spot", "position": [0, 1, 0], "direction": [0, -1, 0], "falloff_angle": 5,
      "intensity": [1, 1, 1]}])").find("lights[0].cone_angle: missing required key"),
            std::string::npos);
  EXPECT_NE(lightsError(R"([{"type": "sun", "direction": [0, -1, 0], "irradiance": [1, 1, 1], "radius": 2}])")
                .find("lights[0].radius"),
            std::string::npos);
}
