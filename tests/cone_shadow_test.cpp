// The shadow-occlusion cone tracer in the renderer (issue 4): against exact answers and against many shadow rays.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "accel/ray_accel.h"
#include "core/spherical.h"
#include "render/camera.h"
#include "render/renderer.h"
#include "io/image_compare.h"
#include "scene/mesh_import.h"
#include "scene/procedural.h"
#include "scene/scene_json.h"
#include "test_scenes.h"

using namespace ct;
using namespace ct::test;

namespace {

Vec3d toD(const Vec3& v) { return {v.x, v.y, v.z}; }

/// An empty scene seen from eye towards lookAt (y up) at width x height pixels, one sample per pixel.
Scene smallView(const Vec3& eye, const Vec3& lookAt, float fovDeg, int width, int height) {
  Scene s;
  s.camera = Camera{eye, lookAt, {0, 1, 0}, fovDeg};
  s.render.width = width;
  s.render.height = height;
  s.render.spp = 1;
  return s;
}

Image render(Scene s, ShadowMode mode, Aov aov, int samples = 16) {
  s.render.shadows = mode;
  s.render.shadowSamples = samples;
  RenderOptions o;
  o.aov = aov;
  return renderScene(s, o).image;
}

/// Floor y = 0 seen from below an occluder (so every pixel is a floor point), a sphere light above.
Scene occluderScene(int size, int buffer) {
  Scene s;
  s.camera = Camera{{0, 1.2f, 0}, {0, 0, 0}, {0, 0, -1}, 2.0f * std::atan(3.0f / 1.2f) * 180.0f / kPi};
  s.render.width = s.render.height = size;
  s.render.spp = 1;
  s.render.coneBuffer = buffer;
  addPlane(s, {0, 0, 0}, {0, 1, 0}, addMaterial(s, "floor", Color(1)));
  addSphere(s, {0.3f, 2.0f, 0.1f}, 0.6f, 0);
  addSphereLight(s, {0, 6, 0}, 1.0f, Color(1));
  return s;
}

Vec3 floorPoint(const Scene& s, int i, int j) {
  const Ray r = PinholeCamera(s.camera, s.render.width, s.render.height).generateRay(i + 0.5f, j + 0.5f);
  return r.origin + r.dir * (-r.origin.y / r.dir.y);
}

struct Errors {
  double mean = 0, max = 0;
};

Errors visibilityErrors(int size, int buffer) {
  const Scene s = occluderScene(size, buffer);
  const Image img = render(s, ShadowMode::Cone, Aov::Visibility);
  Errors e;
  for (int j = 0; j < size; ++j)
    for (int i = 0; i < size; ++i) {
      const double exact = visibleFractionBehindSphere(toD(floorPoint(s, i, j)), toD(s.lights[0].position), 1.0,
                                                       toD(s.spheres[0].center), 0.6);
      const double d = std::fabs(img.at(i, j).r - exact);
      e.mean += d;
      e.max = std::max(e.max, d);
    }
  e.mean /= size * size;
  return e;
}

/// A flat ring of `segments` quads in the plane y = height about the y axis, radii r0 < r1 (both windings drawn).
Mesh ringMesh(float height, float r0, float r1, int segments, uint32_t material) {
  Mesh m;
  for (int k = 0; k < segments; ++k) {
    const float phi = 2 * kPi * k / segments, c = std::cos(phi), s = std::sin(phi);
    m.positions.push_back({r0 * c, height, r0 * s});
    m.positions.push_back({r1 * c, height, r1 * s});
  }
  for (uint32_t k = 0; k < uint32_t(segments); ++k) {
    const uint32_t a = 2 * k, b = 2 * ((k + 1) % segments);
    m.triangles.push_back({a, a + 1, b + 1});
    m.triangles.push_back({a, b + 1, b});
  }
  m.material = material;
  m.source = "ring";
  return m;
}

/// The scene seen from (0, 1.2, 0) straight down at size x size pixels over the floor's [-1.5, 1.5]^2.
Scene floorFromBelow(Scene s, int size) {
  s.camera = Camera{{0, 1.2f, 0}, {0, 0, 0}, {0, 0, -1}, 2.0f * std::atan(1.5f / 1.2f) * 180.0f / kPi};
  s.render.width = s.render.height = size;
  s.render.spp = 1;
  return s;
}

/// Visibility AOV of floorFromBelow: cone at buffer N against `rays` (its render with 4096 shadow rays); the mean
/// and largest per-pixel difference, and how many pixels the rays see partly shadowed.
struct RayDifference {
  double mean = 0, max = 0;
  int partial = 0;
  double blocked = 0;  ///< the rays' mean blocked share
};
RayDifference coneAgainstRays(Scene s, const Image& rays, int buffer, ConeSilhouettes silhouettes) {
  s.render.coneBuffer = buffer;
  s.render.coneSilhouettes = silhouettes;
  const Image cone = render(s, ShadowMode::Cone, Aov::Visibility);
  RayDifference r;
  for (size_t k = 0; k < cone.pixels.size(); ++k) {
    const double d = std::fabs(cone.pixels[k].r - rays.pixels[k].r);
    r.mean += d;
    r.max = std::max(r.max, d);
    r.partial += rays.pixels[k].r > 0.02f && rays.pixels[k].r < 0.98f;
    r.blocked += 1 - rays.pixels[k].r;
  }
  r.mean /= cone.pixels.size();
  r.blocked /= cone.pixels.size();
  return r;
}

/// coneAgainstRays with silhouettes off and on at N = 32 and 64: the mean difference below 1/N and the largest
/// below 4/N; `check` adds the caller's own expectations on each difference.
template <typename Check>
void expectConeMatchesRaysAsNGrows(const Scene& s, const Image& rays, const std::string& what, const Check& check) {
  for (const ConeSilhouettes sil : {ConeSilhouettes::Off, ConeSilhouettes::On}) {
    for (const int n : {32, 64}) {
      const RayDifference d = coneAgainstRays(s, rays, n, sil);
      std::printf("%s, silhouettes %s, N=%d: mean %.2e, max %.2e over %d partly lit (rays' mean blocked share "
                  "%.3f)\n", what.c_str(), sil == ConeSilhouettes::On ? "on" : "off", n, d.mean, d.max, d.partial,
                  d.blocked);
      check(d);
      EXPECT_LT(d.mean, 1.0 / n);
      EXPECT_LT(d.max, 4.0 / n);
    }
  }
}

}  // namespace

// Through the whole pipeline (shading point offset, horizon, BVH, buffer), over lit, penumbra and umbra.
TEST(ConeShadows, VisibleFractionBehindSphereMatchesExactAndConverges) {
  const Errors e16 = visibilityErrors(24, 16), e32 = visibilityErrors(24, 32), e64 = visibilityErrors(24, 64);
  std::printf("visible fraction vs exact, mean/max abs error: N=16 %.2e/%.2e, N=32 %.2e/%.2e, N=64 %.2e/%.2e\n",
              e16.mean, e16.max, e32.mean, e32.max, e64.mean, e64.max);
  EXPECT_LT(e64.mean, 1.5e-3);
  EXPECT_LT(e64.max, 5e-3);
  EXPECT_LT(e32.mean, e16.mean);
  EXPECT_LT(e64.mean, e32.mean);
}

// With nothing else in the way the cone must not darken anything: the result is the closed form, exactly as hard
// shadows give it — also where the horizon cuts the light's cap (the receiver hides that part; it must not count
// twice). Each receiver alone: a floor, a sphere (its terminator in view), a flat-shaded convex mesh.
TEST(ConeShadows, NoSelfShadowingOnPlanesAndCurvedReceivers) {
  for (int receiver = 0; receiver < 3; ++receiver) {
    for (const Vec3 lightPos : {Vec3{1, 5, 1}, Vec3{6, 0.3f, 0}, Vec3{-2, 1.0f, 4}}) {
      Scene s = smallView({0, 3, 6}, {0, 0.5f, 0}, 45, 40, 30);
      const uint32_t m = addMaterial(s, "white", Color(0.8f));
      if (receiver == 0) addPlane(s, {0, 0, 0}, {0, 1, 0}, m);
      if (receiver == 1) addSphere(s, {0, 1, 0}, 1.0f, m);
      if (receiver == 2) {
        Mesh pyramid;
        pyramid.positions = {{-1, 0, -1}, {1, 0, -1}, {1, 0, 1}, {-1, 0, 1}, {0, 1.6f, 0}};
        pyramid.triangles = {{0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}, {0, 2, 1}, {0, 3, 2}};
        pyramid.material = m;
        s.meshes.push_back(pyramid);
      }
      addSphereLight(s, lightPos, 0.7f, Color(5));
      // The exact answer per pixel: kd/pi * L_e * (horizon-clipped cosine integral over the cap).
      const Image cone = render(s, ShadowMode::Cone, Aov::Color);
      const RayAccel rays(s);
      const PinholeCamera cam(s.camera, s.render.width, s.render.height);
      int lit = 0, horizonCut = 0;
      for (int j = 0; j < s.render.height; ++j)
        for (int i = 0; i < s.render.width; ++i) {
          const Ray ray = cam.generateRay(i + 0.5f, j + 0.5f);
          SurfaceHit hit;
          if (!rays.intersect(ray, hit) || hit.light) continue;
          const Vec3 n = dot(hit.ng, ray.dir) < 0 ? hit.ng : -hit.ng;
          const Vec3 v = lightPos - hit.p;
          const double d = length(v), cosT = dot(n, v) / d, sinA = 0.7 / d;
          const double exact = 0.8 / kPiD * 5.0 * sphereLightCosineIntegral(sinA, cosT);
          const float c = cone.at(i, j).r;
          EXPECT_NEAR(c, exact, 2e-3 * exact + 1e-6) << "receiver " << receiver << " pixel " << i << "," << j
                                                     << " light y " << lightPos.y;
          lit += exact > 0;
          horizonCut += std::fabs(cosT) < sinA;
        }
      EXPECT_GT(lit, 40) << "receiver " << receiver;
      if (lightPos.y < 0.5f) {
        EXPECT_GT(horizonCut, 10) << "receiver " << receiver << " light y " << lightPos.y;
      }
    }
  }
}

// Everything together (contact shadows, the sphere's shadow on the floor): cone against 1024 shadow rays.
TEST(ConeShadows, MatchesManyRaysWhereObjectsShadowEachOther) {
  Scene s = smallView({0, 3, 6}, {0, 0.5f, 0}, 45, 40, 30);
  const uint32_t m = addMaterial(s, "white", Color(0.8f));
  addPlane(s, {0, 0, 0}, {0, 1, 0}, m);
  addSphere(s, {0, 1, 0}, 1.0f, m);
  addSphereLight(s, {2, 3, 1}, 0.7f, Color(5));
  const Image cone = render(s, ShadowMode::Cone, Aov::Color);
  const Image rays = render(s, ShadowMode::Rays, Aov::Color, 1024);
  double sum = 0;
  for (size_t k = 0; k < cone.pixels.size(); ++k) {
    EXPECT_NEAR(cone.pixels[k].r, rays.pixels[k].r, 0.02f * std::max(rays.pixels[k].r, 0.3f)) << k;
    sum += std::fabs(cone.pixels[k].r - rays.pixels[k].r);
  }
  EXPECT_LT(sum / cone.pixels.size(), 2e-3);
}

// Issue 12: a sky dome (a sphere round the receiver and the light) shadows nothing of the light; before the fix
// cone mode rendered the floor black while rays were right.
TEST(ConeShadows, SkyDomeRoundReceiverAndLightMatchesRays) {
  Scene s = smallView({0, 3, 6}, {0, 0.5f, 0}, 45, 24, 18);
  const uint32_t m = addMaterial(s, "white", Color(0.8f));
  addPlane(s, {0, 0, 0}, {0, 1, 0}, m);
  addSphere(s, {0, 1, 0}, 1.0f, m);
  addSphere(s, {0, 0, 0}, 40.0f, m);
  addSphereLight(s, {2, 3, 1}, 0.7f, Color(5));
  const Image cone = render(s, ShadowMode::Cone, Aov::Color);
  const Image rays = render(s, ShadowMode::Rays, Aov::Color, 1024);
  double sum = 0, lit = 0;
  for (size_t k = 0; k < cone.pixels.size(); ++k) {
    sum += std::fabs(cone.pixels[k].r - rays.pixels[k].r);
    lit += rays.pixels[k].r;
  }
  EXPECT_GT(lit / cone.pixels.size(), 0.1);
  EXPECT_LT(sum / cone.pixels.size(), 3e-3);
}

// The Stanford bunny (3,674 triangles) on a ground quad: cone shadows against 4096 shadow rays.
TEST(ConeShadows, BunnyMatchesManyShadowRays) {
  Scene s = smallView({0.5f, 6, 4}, {0, 0.6f, 0}, 40, 48, 36);
  const uint32_t m = addMaterial(s, "white", Color(0.8f));
  addQuad(s, {-4, 0, -4}, {0, 0, 8}, {8, 0, 0}, m);
  MeshTransform t;
  t.scale = {0.2f, 0.2f, 0.2f};
  Mesh bunny = importMesh(std::string(CONETRACE_SOURCE_DIR) + "/scenes/meshes/bunny-full.ply", t);
  bunny.material = m;
  s.meshes.push_back(std::move(bunny));
  addSphereLight(s, {2.5f, 5, 1.5f}, 0.8f, Color(5));
  const Image cone = render(s, ShadowMode::Cone, Aov::Visibility);
  const Image rays = render(s, ShadowMode::Rays, Aov::Visibility, 4096);
  double sum = 0, maxDiff = 0;
  int penumbra = 0;
  for (size_t k = 0; k < cone.pixels.size(); ++k) {
    const double d = std::fabs(cone.pixels[k].r - rays.pixels[k].r);
    sum += d;
    maxDiff = std::max(maxDiff, d);
    penumbra += rays.pixels[k].r > 0.05f && rays.pixels[k].r < 0.95f;
  }
  const double mean = sum / cone.pixels.size();
  std::printf("bunny: cone (N=64) vs 4096 rays: mean abs difference %.2e, max %.2e over %d penumbra pixels\n", mean,
              maxDiff, penumbra);
  EXPECT_GT(penumbra, 40);
  // Measured: mean 1e-4, max 5e-3 (4096 stratified rays carry ~1e-3 noise themselves in the penumbra).
  EXPECT_LT(mean, 1e-3);
  EXPECT_LT(maxDiff, 0.02);
}

/// s's bunny cut in two by the plane x = 0, each half with all the bunny's vertices: two meshes of one surface (a
/// file's meshes of two materials), or (`apart`) two surfaces. False when s holds no bunny.
bool cutBunnyInTwo(Scene& s, bool apart) {
  int unused = 0;  // a surface id no mesh has
  for (const Mesh& m : s.meshes) unused = std::max(unused, m.surface + 1);
  for (size_t k = 0; k < s.meshes.size(); ++k) {
    if (s.meshes[k].source.find("bunny") == std::string::npos) continue;
    Mesh half[2] = {s.meshes[k], s.meshes[k]};
    for (Mesh& h : half) {
      h.triangles.clear();
      h.surface = apart ? -1 : unused;
    }
    for (const auto& t : s.meshes[k].triangles) half[s.meshes[k].positions[t[0]].x < 0 ? 0 : 1].triangles.push_back(t);
    if (half[0].triangles.empty() || half[1].triangles.empty()) return false;
    s.meshes[k] = std::move(half[0]);
    s.meshes.insert(s.meshes.begin() + std::ptrdiff_t(k) + 1, std::move(half[1]));
    return true;
  }
  return false;
}

// Issue 9: whole renders of the bunny scenes with silhouette-edge cones equal the triangle path's; the narrow
// view of bunny-full has its pixels' points far closer than its edges.
TEST(ConeShadows, BunnySilhouetteRendersEqualTrianglePath) {
  // "glossy": every material made glossy, so that reflection cones use the shared cone BVH while shadow cones draw
  // the bunny by its silhouette from their own.
  // bunny-sun and bunny-quad: a light at infinity (no far plane) and a planar light (an oblique far plane).
  uint64_t fullEdges = 0;
  Image fullImage;
  for (const std::string name :
       {"bunny-full", "bunny-dense", "bunny-full narrow", "bunny-full glossy", "bunny-sun", "bunny-quad",
        "bunny-full split", "bunny-full parts", "bunny-full surfaces"}) {
    Scene s = loadSceneFile(std::string(CONETRACE_SOURCE_DIR) + "/scenes/" + name.substr(0, name.find(' ')) + ".json");
    if (name.ends_with("narrow")) {
      s.camera.fovDeg = 8;
      s.camera.lookAt = {0.5f, 0.0f, -0.1f};
    }
    if (name.ends_with("split"))  // a flat-shaded export's indexing: no two faces share a vertex index
      for (Mesh& m : s.meshes) m = splitVerticesPerFace(m);
    // The bunny cut in two by the plane x = 0: as two parts of one surface (a file's meshes of two materials), or as
    // two surfaces, which are drawn apart, each open along the cut.
    if (name.ends_with("parts") || name.ends_with("surfaces")) {
      ASSERT_TRUE(cutBunnyInTwo(s, name.ends_with("surfaces")));
    }
    if (name.ends_with("glossy"))
      for (Material& m : s.materials) {
        m.specular = Color(0.3f);
        m.exponent = 30.0f;
      }
    s.render.width = 64;
    s.render.height = 36;
    s.render.spp = 1;
    Image img[2];
    uint64_t edges[2] = {0, 0};
    for (int k = 0; k < 2; ++k) {
      s.render.coneSilhouettes = k ? ConeSilhouettes::On : ConeSilhouettes::Off;
      RenderResult r = renderScene(s, RenderOptions{});
      img[k] = std::move(r.image);
      edges[k] = r.counters.coneEdges;
    }
    EXPECT_EQ(edges[0], 0u) << name;
    EXPECT_GT(edges[1], name.starts_with("bunny-sun") || name.starts_with("bunny-quad") ? 200u : 1000u)
        << name;  // those two hold the 202-triangle bunny
    EXPECT_LE(compareImages(img[1], img[0]).rmse, 1e-5) << name;
    if (name == "bunny-full") fullEdges = edges[1];
    if (name.ends_with("split") || name.ends_with("parts")) {
      EXPECT_EQ(edges[1], fullEdges) << name << ": the silhouettes of the one mesh";
      EXPECT_LE(compareImages(img[1], fullImage).rmse, 1e-5) << name;
    }
    if (name.ends_with("surfaces")) {
      EXPECT_GT(edges[1], fullEdges) << "the cut's edges too";
    }
    if (name == "bunny-full") fullImage = img[1];
  }
}

// A shadow cone to a sphere light ends at the plane of its tangent circle (depth d - R^2/d), not at the light's nearest
// point (d - R): a ring just outside the light's rim between those depths (a lamp shade's lower edge) shadows the
// floor as the shadow rays see it. Before the fix the cone missed the ring (visibility 1 where the rays see ~0.8).
TEST(ConeShadows, RingBesideSphereLightRimMatchesRays) {
  Scene base;
  const uint32_t m = addMaterial(base, "white", Color(0.8f));
  addPlane(base, {0, 0, 0}, {0, 1, 0}, m);
  addSphereLight(base, {0, 4, 0}, 1.0f, Color(1));
  // Seen from the floor (d ~ 4) the cap's rim is at depth ~3.75 and the nearest point at ~3; the ring at y = 3.4
  // lies between, just outside the sphere (whose section there has radius 0.8).
  base.meshes.push_back(ringMesh(3.4f, 0.82f, 1.4f, 96, m));
  const Scene s = floorFromBelow(base, 20);
  const Image rays = render(s, ShadowMode::Rays, Aov::Visibility, 4096);
  expectConeMatchesRaysAsNGrows(s, rays, "ring beside a sphere light",
                                [](const RayDifference& d) { EXPECT_GT(d.partial, 200); });
}

// A planar light's shadow cone ends at the light's own plane (an oblique far plane), not at its nearest corner's depth:
// a tilted quad light with a strip beneath its raised edge, deeper than the nearest corner but in front of the
// light, shadows the floor as the shadow rays see it; so do an infinite plane crossing the light (a strip of the view,
// cut by the oblique plane per row) and a sphere through the light (its entry clipped per row). Before the fix the
// cone missed the strip and the plane.
TEST(ConeShadows, OccluderBetweenNearestCornerAndTiltedQuadLightMatchesRays) {
  for (const std::string occluder : {"strip", "plane", "sphere"}) {
    Scene base;
    const uint32_t m = addMaterial(base, "white", Color(0.8f));
    addPlane(base, {0, 0, 0}, {0, 1, 0}, m);
    // A 2 x 2 light about (0, 4, 0) tilted 45 degrees (y = 4 + z), emitting downwards: corners at y 3.29 ... 4.71.
    const float c = std::sqrt(0.5f);
    addQuadLight(base, {-1, 4 - c, -c}, {2, 0, 0}, {0, 2 * c, 2 * c}, Color(1));
    if (occluder == "plane") {
      // The plane y = 4.2 crosses the light along z = 0.2: it hides the light's part above it, and only that.
      addPlane(base, {0, 4.2f, 0}, {0, 1, 0}, m);
    } else if (occluder == "sphere") {
      // A sphere through the light (centred in its plane): only its half in front of the light counts.
      addSphere(base, {0, 4.3f, 0.3f}, 0.35f, m);
    } else {
      // A horizontal strip at y = 4.2 under the light's raised half (the light is at y = 4.3 ... 4.7 above it).
      addQuad(base, {-0.6f, 4.2f, 0.3f}, {1.2f, 0, 0}, {0, 0, 0.4f}, m);
    }
    const Scene s = floorFromBelow(base, 20);
    const Image rays = render(s, ShadowMode::Rays, Aov::Visibility, 4096);
    expectConeMatchesRaysAsNGrows(s, rays, occluder + " before a tilted quad light",
                                  [](const RayDifference& d) { EXPECT_GT(d.blocked, 0.05); });
  }
}
