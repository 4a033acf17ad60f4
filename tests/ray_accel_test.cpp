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

  ASSERT_TRUE(accel.intersect(Ray{{0, 10, 0}, {0, -1, 0}}, h));  // quad first
  EXPECT_EQ(h.kind, SurfaceHit::Kind::Triangle);
  EXPECT_NEAR(h.t, 7.0f, 1e-5);
  EXPECT_NEAR(std::fabs(h.ng.y), 1.0f, 1e-6);

  ASSERT_TRUE(accel.intersect(Ray{{0, 2, 0}, {0, -1, 0}}, h));  // then the sphere top
  EXPECT_EQ(h.kind, SurfaceHit::Kind::Sphere);
  EXPECT_NEAR(h.t, 0.5f, 1e-6);
  EXPECT_NEAR(h.ng.y, 1.0f, 1e-6);
  EXPECT_EQ(h.material, m1);

  ASSERT_TRUE(accel.intersect(Ray{{3, 2, 0}, {0, -1, 0}}, h));  // the plane
  EXPECT_EQ(h.kind, SurfaceHit::Kind::Plane);
  EXPECT_NEAR(h.t, 2.0f, 1e-6);

  ASSERT_TRUE(accel.intersect(Ray{{1, 1, 0.3f}, {1, 0, 0}}, h));  // the light, seen as an emitter
  EXPECT_EQ(h.kind, SurfaceHit::Kind::Light);
  EXPECT_NEAR(h.t, 4.0f - 0.4f, 1e-5);
  EXPECT_FALSE(accel.occluded(Ray{{1, 1, 0.3f}, {1, 0, 0}, 0, 100}));  // lights never occlude

  EXPECT_FALSE(accel.intersect(Ray{{0, 2, 0}, {0, 1, 0}, 0, 0.5f}, h));  // tMax before the quad
  EXPECT_TRUE(accel.occluded(Ray{{0, 2, 0}, {0, 1, 0}, 0, 1.5f}));
  EXPECT_FALSE(accel.intersect(Ray{{3, 2, 0}, {0, 1, 0}}, h));  // nothing above, beside the quad
  // Quad edge: x in [-1,1]: a ray at x = 1.01 misses it and meets the plane.
  ASSERT_TRUE(accel.intersect(Ray{{1.01f, 10, 0}, {0, -1, 0}}, h));
  EXPECT_EQ(h.kind, SurfaceHit::Kind::Plane);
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
      if (!accel.intersect(Ray{o, dir}, h) || h.kind != SurfaceHit::Kind::Sphere) continue;
      const Vec3 n = dot(h.ng, dir) < 0 ? h.ng : -h.ng;
      // Grazing-ish outgoing directions: tangent plus a little normal.
      const Frame f = Frame::fromZ(n);
      const Vec3 out = normalize(f.toWorld({rng.nextFloat() - 0.5f, rng.nextFloat() - 0.5f, 0.02f}));
      selfHits += accel.occluded(Ray{offsetRayOrigin(h.p, n), out, 0, 0.1f * scale});
    }
    EXPECT_EQ(selfHits, 0) << "scale " << scale;
  }
}
