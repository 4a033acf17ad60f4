// The cull of the glossy lobe's mass over a light's cap (lobeNegligible): a bound of the mass, so it skips only
// configurations whose exact mass (adaptive quadrature) is below the tolerance times the largest mass a cap of that
// size receives, at exponents 1..1000, caps from 1e-3 to 1.2 rad, near and far from the lobe, with the horizon.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/rng.h"
#include "core/spherical.h"
#include "lights/light.h"

using namespace ct;

TEST(LobeCull, SkipsOnlyCapsBelowTheToleranceOfTheirLargestMass) {
  Rng rng(977);
  int culledTight = 0, culledDefault = 0, tested = 0;
  double worstShare = 0;
  for (int i = 0; i < 4000; ++i) {
    const double e = std::pow(10.0, 3 * rng.nextDouble());
    const double a = std::pow(10.0, -3 + 3.08 * rng.nextDouble());
    const double width = 1 / std::sqrt(e + 1);
    // Cap axis from inside the cap to a few lobe widths beyond its rim, in the x-z plane; r = z.
    const double c = std::min(3.0, a + (-0.5 + 7 * rng.nextDouble()) * width);
    const double tilt = 1.5 * rng.nextDouble(), phi = 2 * kPiD * rng.nextDouble();
    const Vec3 r{0, 0, 1}, axis{float(std::sin(c)), 0, float(std::cos(c))};
    const Vec3 ng{float(std::sin(tilt) * std::cos(phi)), float(std::sin(tilt) * std::sin(phi)), float(std::cos(tilt))};
    const double peak = -std::expm1((e + 1) * std::log(std::cos(a)));
    const double r3[3] = {r.x, r.y, r.z}, l3[3] = {axis.x, axis.y, axis.z}, n3[3] = {ng.x, ng.y, ng.z};
    const double exact = phongLobeOverCap(r3, e, l3, a, n3);
    ++tested;
    if (lobeNegligible(r, e, axis, std::sin(a))) {
      ++culledDefault;
      EXPECT_LT(exact, 1e-6 * peak) << "e " << e << " a " << a << " c " << c;
    }
    if (lobeNegligible(r, e, axis, std::sin(a), 1e-5)) {
      ++culledTight;
      EXPECT_LT(exact, 1e-5 * peak) << "e " << e << " a " << a << " c " << c;
      worstShare = std::max(worstShare, exact / peak);
    }
  }
  // Both cull a real part of these configurations, the looser tolerance more.
  EXPECT_GT(culledDefault, tested / 20);
  EXPECT_GT(culledTight, culledDefault);
  std::printf("culled %d (1e-6) and %d (1e-5) of %d; largest exact / largest-mass share culled %.2g\n", culledDefault,
              culledTight, tested, worstShare);
}
