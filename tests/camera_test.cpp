#include <gtest/gtest.h>

#include "render/camera.h"

using namespace ct;

namespace {
void expectDir(const Vec3& got, Vec3 want) {
  want = normalize(want);
  EXPECT_NEAR(got.x, want.x, 1e-6);
  EXPECT_NEAR(got.y, want.y, 1e-6);
  EXPECT_NEAR(got.z, want.z, 1e-6);
}
}  // namespace

TEST(Camera, PixelCentreDirectionsFollowTheSceneConvention) {
  // fov 90 (tan = 1), 4 x 2 image (aspect 2), looking down -z with +y up: right = +x.
  Camera cam{{0, 0, 0}, {0, 0, -1}, {0, 1, 0}, 90};
  PinholeCamera c(cam, 4, 2);
  // Pixel (0,0), top-left: x = 2*0.5/4 - 1 = -0.75, y = 1 - 2*0.5/2 = 0.5.
  expectDir(c.generateRay(0.5f, 0.5f).dir, {-0.75f * 2, 0.5f, -1});
  // Pixel (3,1), bottom-right.
  expectDir(c.generateRay(3.5f, 1.5f).dir, {0.75f * 2, -0.5f, -1});
  // The image centre is the view direction.
  expectDir(c.generateRay(2.0f, 1.0f).dir, {0, 0, -1});
  EXPECT_EQ(c.generateRay(0.5f, 0.5f).origin, (Vec3{0, 0, 0}));
}

TEST(Camera, ArbitraryFrameAndFov) {
  // Eye on +x looking at the origin, up = +z: forward = -x, right = forward x up = (-1,0,0)x(0,0,1) = (0,1,0).
  Camera cam{{5, 0, 0}, {0, 0, 0}, {0, 0, 1}, 60};
  PinholeCamera c(cam, 10, 10);
  const float t = std::tan(30.0f * kPi / 180.0f);
  // Left edge, middle row: x = -1, y = 0 -> -t * right + forward.
  expectDir(c.generateRay(0.0f, 5.0f).dir, Vec3{-1, 0, 0} + Vec3{0, 1, 0} * (-t));
  // Top edge, middle column: y = +1 -> up' = right x forward = (0,1,0)x(-1,0,0) = (0,0,1).
  expectDir(c.generateRay(5.0f, 0.0f).dir, Vec3{-1, 0, 0} + Vec3{0, 0, 1} * t);
  EXPECT_EQ(c.right(), (Vec3{0, 1, 0}));
}
