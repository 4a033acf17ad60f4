// The normalized Phong lobe's mass over the directions towards a convex planar light (rectangle, disc), converging
// to a stated tolerance: in polar coordinates about the lobe's axis r the lobe integrates in closed form along
// every meridian, leaving one integral over the azimuth, taken by adaptive Gauss-Legendre quadrature.
#pragma once

#include <algorithm>
#include <cmath>

#include "core/math.h"

namespace ct {

/// The lobe mass's tolerance, relative to the mass (absolute below kLobeMassFloor): adaptive panels are halved until
/// halving changes their sum by less than their share of it.
inline constexpr double kLobeMassTolerance = 1e-6;
inline constexpr double kLobeMassFloor = 1e-6;

/// Clips the interval [lo, hi] of lambda to a + b lambda >= 0.
inline void clipHalfLine(double a, double b, double& lo, double& hi) {
  if (b > 0) lo = std::max(lo, -a / b);
  else if (b < 0) hi = std::min(hi, -a / b);
  else if (a < 0) hi = -INFINITY;
}

/// 8-point Gauss-Legendre quadrature of f over [a, b].
template <class F>
double gaussLegendre8(const F& f, double a, double b) {
  static constexpr double kX[4] = {0.1834346424956498, 0.5255324099163290, 0.7966664774136267, 0.9602898564975363};
  static constexpr double kW[4] = {0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763};
  const double m = 0.5 * (a + b), half = 0.5 * (b - a);
  double s = 0;
  for (int i = 0; i < 4; ++i) s += kW[i] * (f(m - half * kX[i]) + f(m + half * kX[i]));
  return s * half;
}

/// f over [a, b], whose gaussLegendre8 is `whole`: the panel is halved, and each half again, until the halves' sum
/// agrees with the whole to `tol` (shared equally by the halves), at most `depth` times.
template <class F>
double adaptiveGaussLegendre8(const F& f, double a, double b, double whole, double tol, int depth) {
  const double m = 0.5 * (a + b), left = gaussLegendre8(f, a, m), right = gaussLegendre8(f, m, b);
  if (depth == 0 || std::fabs(left + right - whole) <= tol) return left + right;
  return adaptiveGaussLegendre8(f, a, m, left, 0.5 * tol, depth - 1) +
         adaptiveGaussLegendre8(f, m, b, right, 0.5 * tol, depth - 1);
}

/// Mass of (e + 1) / (2 pi) max(0, w.r)^e over the directions w from p towards a convex planar light in the plane
/// through `o` with unit normal `n` (p on its front side, (p - o).n > 0), above the horizon of unit ng.
/// `outline(X0, D, lo, hi)` clips [lo, hi] to the lambda whose X0 + lambda D (a line in the light's plane) lies
/// inside the light; `features(r0, out)` writes (and returns the count, at most 8, of) in-plane directions from r0,
/// the point where the lobe's axis line meets the light's plane: those of the outline's edges (which may pass close
/// to r0) and those towards its corners and points of tangency.
///
/// With w = cos(t) r + sin(t) u(phi), dw = sin(t) dt dphi, and the lobe integrates along a meridian to
/// [-max(0, cos t)^(e+1)] / (2 pi): mass = 1/(2 pi) * integral over phi of |f(t_a) - f(t_b)|, where [t_a, t_b] is the
/// meridian's stretch over the light (one interval: the light, the horizon's half-space and the half-plane of the
/// meridian are convex) and f(t) = max(0, cos t)^(e+1). That integrand is bounded by 1 and varies on the lobe's
/// own angular scale. Every meridian's line in the light's plane goes through r0, so the integrand has a kink
/// where that line turns past a corner or a tangent of the outline, and a step where it turns past the direction of
/// an edge passing close to r0; the panels end at the azimuths of those directions (and of the horizon's line), so
/// each panel's integrand is smooth and Gauss-Legendre converges fast on it.
template <class Outline, class Features>
double planarLobeMass(const Vec3d& p, const Vec3d& r, const Vec3d& ng, double e, const Vec3d& o, const Vec3d& n,
                      const Outline& outline, const Features& features) {
  const Vec3d x = normalize(std::fabs(r.x) < 0.6 ? cross(r, Vec3d{1, 0, 0}) : cross(r, Vec3d{0, 1, 0}));
  const Vec3d y = cross(r, x);
  const double h = dot(o - p, n), rn = dot(r, n), rg = dot(r, ng);
  auto meridian = [&](double phi) {
    const Vec3d u = x * std::cos(phi) + y * std::sin(phi);
    const double un = dot(u, n), ug = dot(u, ng), len2 = rn * rn + un * un;
    if (!(len2 > 1e-24)) return 0.0;  // the meridian's plane parallel to the light's
    // The light's plane within the meridian's plane, as points p + alpha r + beta u: alpha rn + beta un = h.
    const double a0 = h * rn / len2, b0 = h * un / len2, da = un, db = -rn;
    double lo = -INFINITY, hi = INFINITY;
    clipHalfLine(b0, db, lo, hi);                      // the meridian's half-plane, beta >= 0
    clipHalfLine(a0 * rg + b0 * ug, da * rg + db * ug, lo, hi);  // above the horizon
    outline(p + r * a0 + u * b0, r * da + u * db, lo, hi);
    if (!(lo < hi)) return 0.0;
    auto f = [&](double lambda) {
      const double a = a0 + lambda * da, b = b0 + lambda * db;
      const double c = a / std::sqrt(a * a + b * b);
      return c > 0 ? std::pow(c, e + 1) : 0.0;
    };
    return std::fabs(f(lo) - f(hi));
  };
  // Panel ends: the azimuths of the features' directions and of the horizon's line, both senses; no panel wider
  // than a quarter turn.
  Vec3d dirs[9];
  const int count = features(std::fabs(rn) > 0 ? p + r * (h / rn) : p, dirs);
  dirs[count] = cross(n, ng);
  double ends[18];
  int m = 0;
  for (int i = 0; i <= count; ++i) {
    const double dx = dot(dirs[i], x), dy = dot(dirs[i], y);
    if (!(dx * dx + dy * dy > 1e-24)) continue;  // along the axis: no azimuth
    const double phi = std::atan2(dy, dx) + kPiD;  // in [0, 2 pi]; the opposite sense half a turn on
    ends[m++] = phi >= 2 * kPiD ? 0 : phi;
    ends[m++] = phi >= kPiD ? phi - kPiD : phi + kPiD;
  }
  if (m == 0) ends[m++] = 0;
  std::sort(ends, ends + m);
  double lo[40], hi[40], whole[40], estimate = 0;
  int panels = 0;
  for (int i = 0; i < m; ++i) {
    const double a = ends[i], b = i + 1 < m ? ends[i + 1] : ends[0] + 2 * kPiD;
    const int pieces = std::max(1, int(std::ceil((b - a) / (kPiD / 2))));
    for (int k = 0; k < pieces && panels < 40; ++k, ++panels) {
      lo[panels] = a + (b - a) * k / pieces;
      hi[panels] = a + (b - a) * (k + 1) / pieces;
      whole[panels] = gaussLegendre8(meridian, lo[panels], hi[panels]);
      estimate += whole[panels];
    }
  }
  // Tolerance per radian of azimuth, from the first estimate of the integral (2 pi times the mass).
  const double perRadian = std::max(kLobeMassTolerance * estimate, 2 * kPiD * kLobeMassFloor * kLobeMassTolerance) /
                           (2 * kPiD);
  double sum = 0;
  for (int i = 0; i < panels; ++i)
    sum += adaptiveGaussLegendre8(meridian, lo[i], hi[i], whole[i], perRadian * (hi[i] - lo[i]), 30);
  return sum / (2 * kPiD);
}

}  // namespace ct
