#include "lights/polygon_cosine.h"

#include <cmath>

namespace ct {

double polygonCosineIntegral(const Vec3d* v, int count, const Vec3d& n) {
  // Sutherland-Hodgman against the horizon plane n.v = 0 (through the receiving point).
  Vec3d clipped[9];
  int m = 0;
  for (int i = 0; i < count; ++i) {
    const Vec3d& a = v[i];
    const Vec3d& b = v[(i + 1) % count];
    const double da = dot(a, n), db = dot(b, n);
    if (da >= 0) clipped[m++] = a;
    if ((da >= 0) != (db >= 0)) clipped[m++] = a + (b - a) * (da / (da - db));
  }
  if (m < 3) return 0;
  double sum = 0;
  for (int i = 0; i < m; ++i) {
    const Vec3d& a = clipped[i];
    const Vec3d& b = clipped[(i + 1) % m];
    const Vec3d c = cross(a, b);
    const double s = length(c);
    if (!(s > 0)) continue;  // a repeated corner or an edge through the origin adds nothing
    sum += std::atan2(s, dot(a, b)) * dot(c, n) / s;
  }
  return 0.5 * std::fabs(sum);
}

}  // namespace ct
