// A cone: a ray whose radius grows linearly with distance (paper §2.1, §5.1).
#pragma once

#include "core/math.h"

namespace ct {

/// Points x = origin + t*axis with |x - axis line| <= spread * t, for t in [tMin, tMax].
/// spread h = tan(half-angle); the radius at distance t along the axis is r(t) = h * t.
/// A secondary cone that starts from a disc of radius r0 centred at c has its apex moved back:
/// origin = c - axis * (r0 / h) and tMin = r0 / h (the "t-offset" of §5.1).
struct Cone {
  Vec3 origin;
  Vec3 axis{0, 0, 1};  ///< unit
  float spread = 0;    ///< h = tan(half-angle) > 0
  float tMin = 0;      ///< t-offset: nothing before this distance along the axis counts
  float tMax = INFINITY;
  /// Optional oblique far bound (a planar light's plane), when farNormal is not zero: only points x on the apex's
  /// side of the plane through farPoint, dot(farNormal, x - farPoint) <= 0, count (farNormal points away from the
  /// apex). tMax must then bound the depth of every direction's crossing of the plane that matters.
  Vec3 farNormal{0, 0, 0};
  Vec3 farPoint{0, 0, 0};

  float halfAngle() const { return std::atan(spread); }
  double sinHalfAngle() const { return spread / std::sqrt(1.0 + double(spread) * spread); }
  float radiusAt(float t) const { return spread * t; }

  /// Shadow cone from shading point x to a sphere light (centre c, radius R, |c - x| > R):
  /// the cone tangent to the light, sin(half-angle) = R / d, ending at the plane of the tangent circle (axial depth
  /// d - R^2 / d): inside the cone, a point in front of that plane and outside the sphere lies in front of the
  /// visible cap, and a point beyond it lies behind the cap, so the bound is exact for occluders outside the light.
  static Cone toSphere(const Vec3& x, const Vec3& c, float R) {
    Cone k;
    const Vec3 v = c - x;
    const float d = length(v);
    k.origin = x;
    k.axis = v / d;
    const float s = std::min(R / d, 0.999999f);
    k.spread = s / std::sqrt(1.0f - s * s);
    k.tMin = 0;
    k.tMax = d - R * R / d;
    return k;
  }

  /// Secondary cone starting from a disc of radius r0 > 0 at centre c (§5.1).
  static Cone fromDisc(const Vec3& c, const Vec3& axis, float spread, float r0, float tMax) {
    Cone k;
    k.axis = axis;
    k.spread = spread;
    k.tMin = r0 / spread;
    k.origin = c - axis * k.tMin;
    k.tMax = k.tMin + tMax;
    return k;
  }
};

}  // namespace ct
