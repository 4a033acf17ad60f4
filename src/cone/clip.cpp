#include "cone/clip.h"

namespace ct {

int clipAgainstPlane(ClipPolygon& poly, const ClipPlane& plane) {
  const int n = poly.count;
  if (n == 0) return 0;
  std::array<double, ClipPolygon::kMaxVertices> dist;
  bool anyOut = false;
  for (int i = 0; i < n; ++i) {
    dist[i] = plane.eval(poly.v[i]);
    anyOut |= dist[i] < 0;
  }
  if (!anyOut) return n;

  std::array<Vec3d, ClipPolygon::kMaxVertices> out;
  int m = 0;
  for (int i = 0; i < n; ++i) {
    const int k = i + 1 == n ? 0 : i + 1;
    const bool inI = dist[i] >= 0, inK = dist[k] >= 0;
    if (inI) out[m++] = poly.v[i];
    if (inI != inK && m < ClipPolygon::kMaxVertices) {
      // Canonical order: always from the inside endpoint to the outside one.
      const Vec3d& pin = inI ? poly.v[i] : poly.v[k];
      const Vec3d& pout = inI ? poly.v[k] : poly.v[i];
      out[m++] = clipPoint(pin, pout, inI ? dist[i] : dist[k], inI ? dist[k] : dist[i]);
    }
  }
  for (int i = 0; i < m; ++i) poly.v[i] = out[i];
  poly.count = m;
  return m;
}

void ConeClipVolume::set(const ConeView& view, double guard) {
  m_g = 2 * view.spread() * guard;
  m_zNear = view.zNear();
  m_farN = view.farNormal();
  m_farC = view.farOffset();
  m_planes[0] = {0, 0, 1, -m_zNear};                                                 // z >= zNear
  m_planes[1] = {-m_farN.x, -m_farN.y, -m_farN.z, std::isfinite(m_farC) ? m_farC : 1e300};  // farN . q <= farC
  m_planes[2] = {-1, 0, m_g, 0};                                        // x <= g z
  m_planes[3] = {1, 0, m_g, 0};                                         // -x <= g z
  m_planes[4] = {0, -1, m_g, 0};                                        // y <= g z
  m_planes[5] = {0, 1, m_g, 0};                                         // -y <= g z
}

int ConeClipVolume::clip(ClipPolygon& poly, uint32_t mask) const {
  for (int i = 0; i < kPlanes && poly.count > 0; ++i)
    if (mask & (1u << i)) clipAgainstPlane(poly, m_planes[i]);
  return poly.count;
}

}  // namespace ct
