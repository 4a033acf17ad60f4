#include <gtest/gtest.h>

#include "cone/cone_view.h"
#include "core/rng.h"

using namespace ct;

namespace {

Vec3 randomUnit(Rng& rng) {
  for (;;) {
    const Vec3 v{2 * rng.nextFloat() - 1, 2 * rng.nextFloat() - 1, 2 * rng.nextFloat() - 1};
    const float l = length(v);
    if (l > 0.1f && l <= 1) return v / l;
  }
}

}  // namespace

TEST(ConeView, AxisMapsToCentreAndRimToRadiusHalf) {
  Rng rng(3);
  for (int trial = 0; trial < 200; ++trial) {
    Cone cone;
    cone.origin = {10 * rng.nextFloat() - 5, 10 * rng.nextFloat() - 5, 10 * rng.nextFloat() - 5};
    cone.axis = randomUnit(rng);
    if (trial == 0) cone.axis = {0, 0, -1};
    cone.spread = 0.02f + 2 * rng.nextFloat();
    cone.tMax = 10;
    const ConeView view(cone, 64);
    const float t = 0.5f + 3 * rng.nextFloat();
    const Vec3d onAxis = view.toLocal(cone.origin + cone.axis * t);
    EXPECT_NEAR(view.projectX(onAxis), 0, 1e-5);
    EXPECT_NEAR(view.projectY(onAxis), 0, 1e-5);
    EXPECT_NEAR(onAxis.z, t, 1e-5);
    // A point on the rim at axial distance t: radius h t off the axis.
    const Frame f = Frame::fromZ(cone.axis);
    const float phi = kTwoPi * rng.nextFloat();
    const Vec3 rim = cone.origin + cone.axis * t + (f.s * std::cos(phi) + f.t * std::sin(phi)) * (cone.spread * t);
    const Vec3d q = view.toLocal(rim);
    EXPECT_NEAR(std::hypot(view.projectX(q), view.projectY(q)), 0.5, 1e-4);
    // Round trip.
    EXPECT_NEAR(length(view.toWorld(q) - rim), 0, 1e-4);
  }
}

TEST(ConeView, PixelDirectionsOfTheDiscLieInsideTheCone) {
  Cone cone;
  cone.axis = normalize(Vec3{1, 2, 3});
  cone.spread = 0.4f;
  const ConeView view(cone, 32);
  const double cosAlpha = 1 / std::sqrt(1 + 0.4 * 0.4);
  int inside = 0;
  for (int j = 0; j < 32; ++j)
    for (int i = 0; i < 32; ++i) {
      const double c = dot(view.pixelDirectionWorld(i, j), cone.axis);
      if (view.inDisc(i, j)) {
        EXPECT_GE(c, cosAlpha - 1e-6);
        ++inside;
      } else {
        EXPECT_LT(c, cosAlpha + 1e-6);
      }
    }
  EXPECT_NEAR(inside, kPiD / 4 * 32 * 32, 40);
}

TEST(ConeView, DiscSolidAnglesSumToTheCap) {
  for (double h : {0.05, 0.5, 1.5}) {
    Cone cone;
    cone.spread = float(h);
    const ConeView view(cone, 128);
    double sum = 0;
    for (int j = 0; j < 128; ++j)
      for (int i = 0; i < 128; ++i)
        if (view.inDisc(i, j)) sum += view.pixelSolidAngle(i, j);
    const double cap = 2 * kPiD * (1 - 1 / std::sqrt(1 + h * h));
    EXPECT_NEAR(sum / cap, 1.0, 0.01) << "h = " << h;
  }
}

TEST(ConeView, NearPlanePolicy) {
  Cone cone;
  cone.spread = 0.3f;
  cone.tMax = 5;
  EXPECT_DOUBLE_EQ(ConeView(cone, 64).zNear(), 5 * kNearRelative);
  cone.tMin = 0.25f;
  EXPECT_DOUBLE_EQ(ConeView(cone, 64).zNear(), 0.25);
  cone.tMin = 0;
  cone.tMax = INFINITY;
  EXPECT_DOUBLE_EQ(ConeView(cone, 64).zNear(), kNearRelative);
  EXPECT_TRUE(std::isinf(ConeView(cone, 64).zFar()));
}
