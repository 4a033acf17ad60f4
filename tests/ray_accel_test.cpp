#include <gtest/gtest.h>

#include "accel/ray_accel.h"
#include "core/rng.h"
#include "test_scenes.h"

using namespace ct;
using namespace ct::test;

TEST(RaySphere, HitsFromOutsideInsideAndGrazing) {
  const Vec3 c{0, 0, 0};
  EXPECT_NEAR(intersectSphere({0, 0, -5}, {0, 0, 1}, c, 1, 0, INFINITY), 4.0, 1e-9);
  // From inside: the exit point.
  EXPECT_NEAR(intersectSphere({0, 0, 0}, {0, 0, 1}, c, 1, 0, INFINITY), 1.0, 1e-9);
  EXPECT_NEAR(intersectSphere({0, 0, 0.5f}, {0, 0, -1}, c, 1, 0, INFINITY), 1.5, 1e-7);
  // Tangent ray touches at z = 0.
  EXPECT_NEAR(intersectSphere({0, 1, -5}, {0, 0, 1}, c, 1, 0, INFINITY), 5.0, 1e-6);
  // Just outside: miss.
  EXPECT_LT(intersectSphere({0, 1.0001f, -5}, {0, 0, 1}, c, 1, 0, INFINITY), 0.0);
  // Pointing away, and limited by tMax.
  EXPECT_LT(intersectSphere({0, 0, -5}, {0, 0, -1}, c, 1, 0, INFINITY), 0.0);
  EXPECT_LT(intersectSphere({0, 0, -5}, {0, 0, 1}, c, 1, 0, 3.9), 0.0);
  // tMin past the front hit gives the back hit.
  EXPECT_NEAR(intersectSphere({0, 0, -5}, {0, 0, 1}, c, 1, 4.5, INFINITY), 6.0, 1e-9);
}

TEST(RayPlane, HitParallelAndBehind) {
  EXPECT_NEAR(intersectPlane({0, 2, 0}, {0, -1, 0}, {0, 0, 0}, {0, 1, 0}, 0, INFINITY), 2.0, 1e-9);
  EXPECT_NEAR(intersectPlane({0, 2, 0}, normalize(Vec3{1, -1, 0}), {0, 0, 0}, {0, 1, 0}, 0, INFINITY),
              2.0 * std::sqrt(2.0), 1e-6);
  EXPECT_LT(intersectPlane({0, 2, 0}, {1, 0, 0}, {0, 0, 0}, {0, 1, 0}, 0, INFINITY), 0.0);
  EXPECT_LT(intersectPlane({0, 2, 0}, {0, 1, 0}, {0, 0, 0}, {0, 1, 0}, 0, INFINITY), 0.0);
}

TEST(RayAccel, ClosestHitOverAllShapeKinds) {
  Scene s;
  const uint32_t m0 = addMaterial(s, "a", Color(1)), m1 = addMaterial(s, "b", Color(0.5f));
  addPlane(s, {0, 0, 0}, {0, 1, 0}, m0);
  addSphere(s, {0, 1, 0}, 0.5f, m1);
  addQuad(s, {-1, 3, -1}, {2, 0, 0}, {0, 0, 2}, m0);  // y = 3, x,z in [-1,1]
  addSphereLight(s, {5, 1, 0}, 0.5f, Color(10));
  RayAccel accel(s);
  SurfaceHit h;
  // Shapes in makeShapes order: the quad's mesh, the sphere, the plane.
  const uint32_t quad = 0, sphere = 1, plane = 2;
  ASSERT_EQ(accel.shapes().size(), 3u);
  const auto hitShape = [&](uint32_t i) { return !h.light && h.geom == i && h.shape == &accel.shape(i); };

  ASSERT_TRUE(accel.intersect(Ray{{0, 10, 0}, {0, -1, 0}}, h));  // quad first
  EXPECT_TRUE(hitShape(quad));
  EXPECT_NEAR(h.t, 7.0f, 1e-5);
  EXPECT_NEAR(std::fabs(h.ng.y), 1.0f, 1e-6);

  ASSERT_TRUE(accel.intersect(Ray{{0, 2, 0}, {0, -1, 0}}, h));  // then the sphere top
  EXPECT_TRUE(hitShape(sphere));
  EXPECT_NEAR(h.t, 0.5f, 1e-6);
  EXPECT_NEAR(h.ng.y, 1.0f, 1e-6);
  EXPECT_EQ(h.material, m1);

  ASSERT_TRUE(accel.intersect(Ray{{3, 2, 0}, {0, -1, 0}}, h));  // the plane
  EXPECT_TRUE(hitShape(plane));
  EXPECT_NEAR(h.t, 2.0f, 1e-6);

  ASSERT_TRUE(accel.intersect(Ray{{1, 1, 0.3f}, {1, 0, 0}}, h));  // the light, seen as an emitter
  EXPECT_TRUE(h.light);
  EXPECT_EQ(h.shape, nullptr);
  EXPECT_EQ(h.geom, 0u);
  EXPECT_NEAR(h.t, 4.0f - 0.4f, 1e-5);
  EXPECT_FALSE(accel.occluded(Ray{{1, 1, 0.3f}, {1, 0, 0}, 0, 100}));  // lights never occlude

  EXPECT_FALSE(accel.intersect(Ray{{0, 2, 0}, {0, 1, 0}, 0, 0.5f}, h));  // tMax before the quad
  EXPECT_TRUE(accel.occluded(Ray{{0, 2, 0}, {0, 1, 0}, 0, 1.5f}));
  EXPECT_FALSE(accel.intersect(Ray{{3, 2, 0}, {0, 1, 0}}, h));  // nothing above, beside the quad
  // Quad edge: x in [-1,1]: a ray at x = 1.01 misses it and meets the plane.
  ASSERT_TRUE(accel.intersect(Ray{{1.01f, 10, 0}, {0, -1, 0}}, h));
  EXPECT_TRUE(hitShape(plane));
}

TEST(RayAccel, MeshShadingNormalsAreInterpolated) {
  Scene s;
  const uint32_t m = addMaterial(s, "a", Color(1));
  Mesh mesh;
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 0, 1}};
  mesh.normals = {{0, 1, 0}, normalize(Vec3{1, 1, 0}), normalize(Vec3{0, 1, 1})};
  mesh.triangles = {{0, 1, 2}};
  mesh.material = m;
  s.meshes.push_back(mesh);
  RayAccel accel(s);
  SurfaceHit h;
  ASSERT_TRUE(accel.intersect(Ray{{0.001f, 1, 0.001f}, {0, -1, 0}}, h));
  EXPECT_NEAR(h.ns.y, 1.0f, 1e-2);  // near vertex 0
  ASSERT_TRUE(accel.intersect(Ray{{0.98f, 1, 0.01f}, {0, -1, 0}}, h));
  EXPECT_GT(h.ns.x, 0.6f);  // near vertex 1
  EXPECT_NEAR(std::fabs(h.ng.y), 1.0f, 1e-6);
}

// Secondary rays leaving a surface must not hit it again, even far from the origin.
TEST(RayAccel, NoSelfIntersectionAtLargeCoordinates) {
  for (float scale : {1.0f, 1e3f, 1e5f}) {
    Scene s;
    const uint32_t m = addMaterial(s, "a", Color(1));
    const Vec3 c{scale, scale * 0.5f, -scale};
    addSphere(s, c, 0.25f * scale, m);
    addPlane(s, {0, -scale, 0}, {0, 1, 0}, m);
    RayAccel accel(s);
    Rng rng(3);
    int selfHits = 0;
    for (int i = 0; i < 2000; ++i) {
      // A ray from outside towards the sphere, then a ray leaving the hit on the outer side.
      Vec3 dir = normalize(Vec3{rng.nextFloat() - 0.5f, rng.nextFloat() - 0.5f, rng.nextFloat() - 0.5f});
      const Vec3 o = c - dir * (2.0f * scale);
      SurfaceHit h;
      if (!accel.intersect(Ray{o, dir}, h) || h.shape != &accel.shape(0)) continue;  // shape 0: the sphere
      const Vec3 n = dot(h.ng, dir) < 0 ? h.ng : -h.ng;
      // Grazing-ish outgoing directions: tangent plus a little normal.
      const Frame f = Frame::fromZ(n);
      const Vec3 out = normalize(f.toWorld({rng.nextFloat() - 0.5f, rng.nextFloat() - 0.5f, 0.02f}));
      selfHits += accel.occluded(Ray{offsetRayOrigin(h.p, n), out, 0, 0.1f * scale});
    }
    EXPECT_EQ(selfHits, 0) << "scale " << scale;
  }
}

namespace {

/// A scene with every occluder kind: two planes, spheres, quads and a random triangle soup, plus a sphere light.
Scene batchScene() {
  Scene s;
  const uint32_t m = addMaterial(s, "a", Color(1));
  addPlane(s, {0, 0, 0}, {0, 1, 0}, m);
  addPlane(s, {0, 0, -6}, normalize(Vec3{0.1f, 0.2f, 1}), m);
  addSphere(s, {-1.5f, 1, 0}, 0.8f, m);
  addSphere(s, {1.5f, 0.6f, 1}, 0.6f, m);
  addSphere(s, {0, 2.5f, -1}, 0.4f, m);
  addQuad(s, {-1, 3, -1}, {2, 0, 0}, {0, 0, 2}, m);
  Mesh soup;
  Rng rng(11);
  for (int i = 0; i < 300; ++i) {
    const Vec3 c{6 * rng.nextFloat() - 3, 4 * rng.nextFloat(), 6 * rng.nextFloat() - 3};
    for (int k = 0; k < 3; ++k)
      soup.positions.push_back(c + Vec3{rng.nextFloat() - 0.5f, rng.nextFloat() - 0.5f, rng.nextFloat() - 0.5f} * 0.6f);
    soup.triangles.push_back({3u * i, 3u * i + 1, 3u * i + 2});
  }
  soup.material = m;
  s.meshes.push_back(soup);
  addSphereLight(s, {0, 6, 0}, 1.0f, Color(10));
  return s;
}

Vec3 randomDir(Rng& rng) {
  Vec3 d;
  do d = {2 * rng.nextFloat() - 1, 2 * rng.nextFloat() - 1, 2 * rng.nextFloat() - 1};
  while (lengthSquared(d) > 1 || lengthSquared(d) < 1e-4f);
  return normalize(d);
}

/// Random rays: free origins, origins on surfaces (offset and exactly on them), bundles sharing one origin,
/// with tMax infinite, limited, or ending right at a surface.
std::vector<Ray> randomRays(const RayAccel& accel, int count, uint64_t seed) {
  Rng rng(seed);
  std::vector<Ray> rays;
  while (static_cast<int>(rays.size()) < count) {
    Vec3 o{8 * rng.nextFloat() - 4, 5 * rng.nextFloat() - 0.5f, 8 * rng.nextFloat() - 4};
    const int kind = static_cast<int>(rng.nextFloat() * 4);
    if (kind >= 2) {  // start on a surface met by a random ray
      SurfaceHit h;
      if (!accel.intersect(Ray{o, randomDir(rng)}, h) || h.light) continue;
      o = kind == 2 ? offsetRayOrigin(h.p, h.ng) : h.p;
    }
    // A bundle of 1..40 rays from o, coherent (a cone about one axis) or not.
    const int bundle = 1 + static_cast<int>(rng.nextFloat() * 40);
    const Vec3 axis = randomDir(rng);
    const bool coherent = rng.nextFloat() < 0.5f;
    for (int i = 0; i < bundle; ++i) {
      const Vec3 d = coherent ? normalize(axis + randomDir(rng) * 0.2f) : randomDir(rng);
      float tMax = INFINITY;
      const float r = rng.nextFloat();
      if (r < 0.3f) {
        tMax = 6 * rng.nextFloat();
      } else if (r < 0.5f) {  // ending exactly at, just before or just after the first surface
        SurfaceHit h;
        if (accel.intersect(Ray{o, d}, h)) tMax = h.t * (r < 0.37f ? 1.0f : r < 0.44f ? 0.999f : 1.001f);
      }
      rays.push_back(Ray{o, d, r > 0.9f ? 0.01f : 0.0f, tMax});
    }
  }
  rays.resize(count);
  return rays;
}

}  // namespace

// The batched query must give exactly the single-ray answers, for every batch size and batching method.
TEST(RayAccel, OccludedNAgreesWithOccluded) {
  const Scene s = batchScene();
  const RayAccel accel(s);
  const std::vector<Ray> rays = randomRays(accel, 20000, 5);
  std::vector<char> single(rays.size());
  int blocked = 0;
  for (size_t i = 0; i < rays.size(); ++i) blocked += single[i] = accel.occluded(rays[i]);
  // Both outcomes must be common, or the comparison proves little.
  EXPECT_GT(blocked, 4000);
  EXPECT_LT(blocked, 16000);
  bool out[128];
  for (OcclusionBatching how : {OcclusionBatching::Auto, OcclusionBatching::Packets, OcclusionBatching::Stream}) {
    int mismatches = 0;
    size_t i = 0;
    for (int n : {1, 3, 16, 17, 64, 100, 128, 0, 31}) {
      for (int rep = 0; rep < 40 && i + n <= rays.size(); ++rep, i += n) {
        accel.occludedN(rays.data() + i, n, out, how);
        for (int k = 0; k < n; ++k) mismatches += out[k] != static_cast<bool>(single[i + k]);
      }
    }
    // The rest in batches of 64, the shadow estimator's size.
    for (; i + 64 <= rays.size(); i += 64) {
      accel.occludedN(rays.data() + i, 64, out, how);
      for (int k = 0; k < 64; ++k) mismatches += out[k] != static_cast<bool>(single[i + k]);
    }
    EXPECT_EQ(mismatches, 0) << "batching " << static_cast<int>(how);
  }
}

// Rays leaving a sphere from its inside must see the exit point in the batched path too.
TEST(RayAccel, OccludedNFromInsideSpheresAndLightsNeverBlock) {
  Scene s;
  const uint32_t m = addMaterial(s, "a", Color(1));
  addSphere(s, {0, 0, 0}, 1.0f, m);
  addSphereLight(s, {5, 0, 0}, 1.0f, Color(10));
  const RayAccel accel(s);
  Rng rng(2);
  std::vector<Ray> rays;
  for (int i = 0; i < 64; ++i) rays.push_back(Ray{{0, 0, 0}, randomDir(rng), 0.0f, i % 2 ? 0.999f : 1.001f});
  rays.push_back(Ray{{2, 0, 0}, {1, 0, 0}, 0.0f, 10.0f});  // through the light only
  bool out[65];
  for (OcclusionBatching how : {OcclusionBatching::Packets, OcclusionBatching::Stream}) {
    accel.occludedN(rays.data(), 65, out, how);
    for (int i = 0; i < 64; ++i) EXPECT_EQ(out[i], i % 2 == 0) << i;  // blocked only when tMax passes r = 1
    EXPECT_FALSE(out[64]);
  }
}
