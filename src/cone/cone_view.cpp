#include "cone/cone_view.h"

namespace ct {

void ConeView::set(const Cone& cone, int resolution) {
  m_n = resolution;
  m_invN = 1.0 / resolution;
  m_origin = {cone.origin.x, cone.origin.y, cone.origin.z};
  // Orthonormal frame around the axis, built in double (Duff et al. 2017) so that the transform adds no
  // float round-off of its own near the apex.
  Vec3d a{cone.axis.x, cone.axis.y, cone.axis.z};
  const double len = std::sqrt(dot(a, a));
  a = {a.x / len, a.y / len, a.z / len};
  const double sign = std::copysign(1.0, a.z);
  const double p = -1.0 / (sign + a.z);
  const double q = a.x * a.y * p;
  m_s = {1.0 + sign * a.x * a.x * p, sign * q, -sign * a.x};
  m_t = {q, sign + a.y * a.y * p, -a.y};
  m_a = a;
  m_h = cone.spread;
  m_halfInvH = 0.5 / m_h;
  m_zFar = cone.tMax;
  // Near plane: the cone's own t-offset, but never the apex itself (projection divides by z).
  const double scale = std::isfinite(m_zFar) ? m_zFar : 1.0;
  m_zNear = std::max<double>(cone.tMin, kNearRelative * scale);
  m_oblique = cone.farNormal.x != 0 || cone.farNormal.y != 0 || cone.farNormal.z != 0;
  if (m_oblique) {
    m_farW = {cone.farNormal.x, cone.farNormal.y, cone.farNormal.z};
    m_farN = {dot(m_farW, m_s), dot(m_farW, m_t), dot(m_farW, m_a)};
    const Vec3d p{double(cone.farPoint.x) - m_origin.x, double(cone.farPoint.y) - m_origin.y,
                  double(cone.farPoint.z) - m_origin.z};
    m_farC = dot(m_farW, p);
  } else {
    m_farN = {0, 0, 1};
    m_farW = m_a;
    m_farC = m_zFar;
  }
}

Vec3 ConeView::pixelDirectionWorld(int i, int j) const {
  const Vec3d w = pixelDirection(i, j);
  const Vec3d d{w.x * m_s.x + w.y * m_t.x + w.z * m_a.x, w.x * m_s.y + w.y * m_t.y + w.z * m_a.y,
                w.x * m_s.z + w.y * m_t.z + w.z * m_a.z};
  const double inv = 1.0 / std::sqrt(dot(d, d));
  return {float(d.x * inv), float(d.y * inv), float(d.z * inv)};
}

double ConeView::pixelSolidAngle(int i, int j) const {
  // A pixel at normalised (X, Y) sits at (2hX, 2hY, 1) on the plane z = 1 with area (2h/N)^2; its solid
  // angle is area * cos(theta) / dist^2 = area / (1 + |(2hX, 2hY)|^2)^(3/2).
  const double x = pixelCenter(i), y = pixelCenter(j);
  const double side = 2 * m_h * m_invN;
  const double r2 = 4 * m_h * m_h * (x * x + y * y);
  return side * side / ((1 + r2) * std::sqrt(1 + r2));
}

}  // namespace ct
