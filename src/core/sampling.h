// Direction sampling routines, each warp beside its pdf (solid-angle measure).
// All directions are in a LOCAL frame whose +z axis is the cone / lobe / normal axis; callers map them with
// Frame::toWorld. The warps are continuous in u so that strata in [0,1)^2 stay strata on the sphere: this is
// what the distributed-ray-tracing baseline relies on for its stratified light and lobe samples.
#pragma once

#include <cmath>

#include "core/math.h"

namespace ct {

/// Uniform direction in solid angle inside the cone of directions with cos(angle to +z) >= cosMax,
/// cosMax in (-1, 1). u in [0,1)^2. u.x maps linearly to cos theta (u.x = 0 is the axis, u.x -> 1 the rim:
/// 1 - cos theta = u.x (1 - cosMax)), u.y to phi = 2 pi u.y. Returns a unit vector with z >= cosMax.
inline Vec3 sampleUniformCap(float cosMax, Vec2 u) {
  // 1 - cos theta is computed directly so tiny caps (cosMax near 1) keep their precision.
  const float oneMinusCos = u.x * (1.0f - cosMax);
  const float cosTheta = std::max(cosMax, 1.0f - oneMinusCos);  // rounding never leaves the cap
  const float sin2 = std::max(0.0f, oneMinusCos * (2.0f - oneMinusCos));
  const float sinTheta = std::sqrt(sin2);
  const float phi = kTwoPi * u.y;
  return {sinTheta * std::cos(phi), sinTheta * std::sin(phi), cosTheta};
}

/// Pdf of sampleUniformCap w.r.t. solid angle (1/sr): 1 / (2 pi (1 - cosMax)) when localDir.z >= cosMax, else 0.
/// localDir must be unit length.
inline float uniformCapPdf(float cosMax, const Vec3& localDir) {
  return localDir.z >= cosMax ? 1.0f / (kTwoPi * (1.0f - cosMax)) : 0.0f;
}

/// Direction from the normalized Phong lobe p(w) = (e+1)/(2 pi) max(0, w.z)^e about +z, exponent e > 0.
/// u in [0,1)^2: cos theta = u.x^(1/(e+1)) (u.x = 0 is the horizon, u.x -> 1 the axis), phi = 2 pi u.y.
/// Returns a unit vector with z >= 0 and sets pdf to its density, without a pow: cos^e = u.x / cos theta.
inline Vec3 samplePhongLobe(float exponent, Vec2 u, float& pdf) {
  // cos theta = exp(log(u.x)/(e+1)); 1 - cos theta via expm1 keeps precision for sharp lobes (large e). Below 60
  // degrees from the axis cos theta = 1 - (1 - cos theta) keeps it too; nearer the horizon that would cancel.
  const float t = std::log(u.x) / (exponent + 1.0f);  // -inf when u.x == 0 -> cos theta = 0
  const float oneMinusCos = -std::expm1(t);
  const float cosTheta = oneMinusCos < 0.5f ? 1.0f - oneMinusCos : std::exp(t);
  const float sinTheta = std::sqrt(std::max(0.0f, oneMinusCos * (2.0f - oneMinusCos)));
  const float phi = kTwoPi * u.y;
  pdf = cosTheta > 0.0f ? (exponent + 1.0f) * (0.5f * kInvPi) * (u.x / cosTheta) : 0.0f;
  return {sinTheta * std::cos(phi), sinTheta * std::sin(phi), cosTheta};
}

inline Vec3 samplePhongLobe(float exponent, Vec2 u) {
  float pdf;
  return samplePhongLobe(exponent, u, pdf);
}

/// Pdf of samplePhongLobe w.r.t. solid angle (1/sr): (e+1)/(2 pi) max(0, localDir.z)^e. localDir unit length.
inline float phongLobePdf(float exponent, const Vec3& localDir) {
  if (localDir.z <= 0.0f) return 0.0f;
  return (exponent + 1.0f) * (0.5f * kInvPi) * std::pow(localDir.z, exponent);
}

/// Fraction of the normalized Phong lobe's mass (exponent e > 0) within angle `halfAngle` (radians) of its axis:
/// 1 - cos(halfAngle)^(e+1); 1 for halfAngle >= pi/2, 0 for halfAngle <= 0.
float phongLobeMassWithin(float exponent, float halfAngle);

/// Inverse of phongLobeMassWithin: the half-angle (radians, in [0, pi/2]) holding `mass` in [0, 1] of the lobe:
/// acos((1 - mass)^(1/(e+1))).
float phongLobeHalfAngleFor(float exponent, float mass);

/// Point on the unit disc from u in [0,1)^2 by Shirley & Chiu's concentric map (1997), which keeps strata compact.
Vec2 sampleConcentricDisc(Vec2 u);

/// Cosine-weighted direction on the +z hemisphere (Malley's method over the concentric disc), z >= 0.
inline Vec3 sampleCosineHemisphere(Vec2 u) {
  const Vec2 d = sampleConcentricDisc(u);
  const float z = std::sqrt(std::max(0.0f, 1.0f - d.x * d.x - d.y * d.y));
  return {d.x, d.y, z};
}

/// Pdf of sampleCosineHemisphere w.r.t. solid angle (1/sr): max(0, localDir.z) / pi.
inline float cosineHemispherePdf(const Vec3& localDir) { return std::max(0.0f, localDir.z) * kInvPi; }

}  // namespace ct
