// Uniform sampling of the solid angle a rectangle subtends (C. Urena, M. Fajardo, A. King 2013, "An
// area-preserving parametrization for spherical rectangles", EGSR), in double precision.
#pragma once

#include "core/math.h"

namespace ct {

/// The spherical rectangle of the rectangle corner + a ex + b ey (a, b in [0, 1]; ex and ey perpendicular) seen
/// from p, which must not lie in the rectangle's plane.
class SphericalRectangle {
 public:
  SphericalRectangle(const Vec3d& p, const Vec3d& corner, const Vec3d& ex, const Vec3d& ey);
  /// Solid angle (sr) of the rectangle from p: the sampler's pdf is 1 / solidAngle().
  double solidAngle() const { return m_S; }
  /// The point of the rectangle (world) whose direction from p is uniform in solid angle for uniform u in [0, 1)^2.
  Vec3d sample(double u, double v) const;

 private:
  Vec3d m_o, m_x, m_y, m_z;  ///< p and the local frame (z away from the rectangle's side of p)
  double m_z0 = 0, m_x0 = 0, m_y0 = 0, m_x1 = 0, m_y1 = 0;
  double m_b0 = 0, m_b1 = 0, m_k = 0, m_S = 0;
};

}  // namespace ct
