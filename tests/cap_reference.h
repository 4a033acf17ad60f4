// Exact references for shadow tests: the solid angle of the overlap of two spherical caps.
#pragma once

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "core/math.h"

namespace ct::test {

/// Solid angle of the overlap of two spherical caps (half-angles alpha, beta, axes gamma apart), by a
/// 1D integral over the polar angle theta of the first cap whose azimuthal extent inside the second cap is
/// closed-form: cos(angle to b) = cos(theta) cos(gamma) + sin(theta) sin(gamma) cos(phi) >= cos(beta).
inline double capOverlapReference(double alpha, double beta, double gamma) {
  const int steps = 20000;
  double sum = 0;
  for (int k = 0; k < steps; ++k) {
    const double th = alpha * (k + 0.5) / steps;
    double arc;
    if (std::sin(gamma) < 1e-12) {
      arc = th <= beta ? 2 * kPiD : 0;
    } else {
      const double c = (std::cos(beta) - std::cos(th) * std::cos(gamma)) / (std::sin(th) * std::sin(gamma));
      arc = c <= -1 ? 2 * kPiD : (c >= 1 ? 0 : 2 * std::acos(c));
    }
    sum += std::sin(th) * arc;
  }
  return sum * alpha / steps;
}

inline double capSolidAngle(double alpha) { return 2 * kPiD * (1 - std::cos(alpha)); }

/// Exact visible fraction of the sphere light (c, R) from x behind the spherical occluders (o_k, r_k), whose
/// caps are assumed pairwise disjoint and nearer than the light.
inline double exactVisible(const Vec3& x, const Vec3& c, float R, const std::vector<std::pair<Vec3, float>>& occ) {
  const Vec3 vl = c - x;
  const double dl = length(vl), alpha = std::asin(R / dl);
  double blocked = 0;
  for (const auto& [o, r] : occ) {
    const Vec3 vo = o - x;
    const double dOcc = length(vo);
    const double beta = std::asin(r / dOcc);
    const double cg = std::clamp(double(dot(vl, vo)) / (dl * dOcc), -1.0, 1.0);
    blocked += capOverlapReference(alpha, beta, std::acos(cg));
  }
  return 1 - blocked / capSolidAngle(alpha);
}

}  // namespace ct::test
