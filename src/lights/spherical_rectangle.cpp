#include "lights/spherical_rectangle.h"

#include <algorithm>
#include <cmath>

namespace ct {
namespace {

double acosClamped(double c) { return std::acos(std::clamp(c, -1.0, 1.0)); }

}  // namespace

SphericalRectangle::SphericalRectangle(const Vec3d& p, const Vec3d& corner, const Vec3d& ex, const Vec3d& ey)
    : m_o(p) {
  const double exl = length(ex), eyl = length(ey);
  m_x = ex * (1 / exl);
  m_y = ey * (1 / eyl);
  m_z = cross(m_x, m_y);
  const Vec3d d = corner - p;
  m_z0 = dot(d, m_z);
  if (m_z0 > 0) {  // the paper's frame has the rectangle at negative z
    m_z = m_z * -1.0;
    m_z0 = -m_z0;
  }
  m_x0 = dot(d, m_x);
  m_y0 = dot(d, m_y);
  m_x1 = m_x0 + exl;
  m_y1 = m_y0 + eyl;
  // Paper §3: the normals of the four great-circle edges, the interior angles g_i and the solid angle.
  const Vec3d v00{m_x0, m_y0, m_z0}, v01{m_x0, m_y1, m_z0}, v10{m_x1, m_y0, m_z0}, v11{m_x1, m_y1, m_z0};
  const Vec3d n0 = normalize(cross(v00, v10)), n1 = normalize(cross(v10, v11));
  const Vec3d n2 = normalize(cross(v11, v01)), n3 = normalize(cross(v01, v00));
  const double g0 = acosClamped(-dot(n0, n1)), g1 = acosClamped(-dot(n1, n2));
  const double g2 = acosClamped(-dot(n2, n3)), g3 = acosClamped(-dot(n3, n0));
  m_b0 = n0.z;
  m_b1 = n2.z;
  m_k = 2 * M_PI - g2 - g3;
  m_S = std::max(0.0, g0 + g1 - m_k);
}

Vec3d SphericalRectangle::sample(double u, double v) const {
  // Paper §4: the sub-rectangle area u S fixes the x of the point, then v the height along the arc's chord.
  const double au = u * m_S + m_k;
  const double fu = (std::cos(au) * m_b0 - m_b1) / std::sin(au);
  double cu = std::clamp(std::copysign(1.0, fu) / std::sqrt(fu * fu + m_b0 * m_b0), -1.0, 1.0);
  const double sinU = std::sqrt(std::max(1e-300, 1 - cu * cu));
  const double xu = std::clamp(-(cu * m_z0) / sinU, m_x0, m_x1);
  const double dist = std::sqrt(xu * xu + m_z0 * m_z0);
  const double h0 = m_y0 / std::sqrt(dist * dist + m_y0 * m_y0), h1 = m_y1 / std::sqrt(dist * dist + m_y1 * m_y1);
  const double hv = h0 + v * (h1 - h0), hv2 = hv * hv;
  const double yv = hv2 < 1 - 1e-12 ? hv * dist / std::sqrt(1 - hv2) : m_y1;
  return m_o + m_x * xu + m_y * yv + m_z * m_z0;
}

}  // namespace ct
