// Phong-lobe mass helpers and the concentric disc map (the warps themselves are inline in sampling.h).
#include "core/sampling.h"

namespace ct {

float phongLobeMassWithin(float exponent, float halfAngle) {
  if (halfAngle <= 0.0f) return 0.0f;
  if (halfAngle >= 0.5f * kPi) return 1.0f;
  // 1 - cos^(e+1) = -expm1((e+1) log cos): exact to a few ulps even for tiny angles / huge exponents.
  const double c = std::cos(static_cast<double>(halfAngle));
  return static_cast<float>(-std::expm1((static_cast<double>(exponent) + 1.0) * std::log(c)));
}

float phongLobeHalfAngleFor(float exponent, float mass) {
  if (mass <= 0.0f) return 0.0f;
  if (mass >= 1.0f) return 0.5f * kPi;
  // cos a = (1 - mass)^(1/(e+1)); a = 2 asin(sqrt((1 - cos a) / 2)) is well conditioned for small a.
  const double oneMinusCos = -std::expm1(std::log1p(-static_cast<double>(mass)) / (exponent + 1.0));
  return static_cast<float>(2.0 * std::asin(std::sqrt(0.5 * oneMinusCos)));
}

Vec2 sampleConcentricDisc(Vec2 u) {
  // Map to [-1,1]^2, then squares of the square to rings of the disc (Shirley & Chiu 1997).
  const float a = 2.0f * u.x - 1.0f;
  const float b = 2.0f * u.y - 1.0f;
  if (a == 0.0f && b == 0.0f) return {0.0f, 0.0f};
  float r, phi;
  if (std::fabs(a) > std::fabs(b)) {
    r = a;
    phi = (kPi / 4.0f) * (b / a);
  } else {
    r = b;
    phi = (kPi / 2.0f) - (kPi / 4.0f) * (a / b);
  }
  return {r * std::cos(phi), r * std::sin(phi)};
}

}  // namespace ct
