#include <gtest/gtest.h>

#include "core/math.h"
#include "core/rng.h"

using namespace ct;

TEST(Frame, IsOrthonormalAndRoundTrips) {
  Rng rng(7);
  for (int i = 0; i < 1000; ++i) {
    Vec3 n = normalize(Vec3{rng.nextFloat() - 0.5f, rng.nextFloat() - 0.5f, rng.nextFloat() - 0.5f});
    if (i == 0) n = {0, 0, -1};  // the branch of the construction that flips
    const Frame f = Frame::fromZ(n);
    EXPECT_NEAR(dot(f.s, f.t), 0, 1e-5);
    EXPECT_NEAR(dot(f.s, f.n), 0, 1e-5);
    EXPECT_NEAR(length(f.s), 1, 1e-5);
    EXPECT_NEAR(length(f.t), 1, 1e-5);
    EXPECT_NEAR(length(cross(f.s, f.t) - f.n), 0, 1e-5);  // right-handed
    const Vec3 v{0.3f, -0.2f, 0.9f};
    EXPECT_NEAR(length(f.toWorld(f.toLocal(v)) - v), 0, 1e-5);
  }
}

TEST(Rng, StreamsAreDeterministicAndDistinct) {
  Rng a(42, 1), b(42, 1), c(42, 2);
  int same = 0;
  for (int i = 0; i < 100; ++i) {
    const uint32_t x = a.nextU32();
    EXPECT_EQ(x, b.nextU32());
    same += x == c.nextU32();
  }
  EXPECT_LT(same, 3);
  Rng d(1);
  double mean = 0;
  for (int i = 0; i < 100000; ++i) {
    const float u = d.nextFloat();
    ASSERT_GE(u, 0.0f);
    ASSERT_LT(u, 1.0f);
    mean += u;
  }
  EXPECT_NEAR(mean / 100000, 0.5, 0.005);
}
