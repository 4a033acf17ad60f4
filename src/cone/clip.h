// Sutherland–Hodgman clipping of convex polygons against planes, in cone-local 3D coordinates, before
// projection (the fix for the paper's Figure 11: geometry straddling the apex projects inside out).
#pragma once

#include <array>
#include <cstdint>

#include "cone/cone_view.h"

namespace ct {

/// Half-space a*x + b*y + c*z + d >= 0 (the "inside").
struct ClipPlane {
  double a = 0, b = 0, c = 0, d = 0;
  double eval(const Vec3d& q) const { return a * q.x + b * q.y + c * q.z + d; }
};

/// A convex polygon with room for a triangle clipped by up to 7 planes.
struct ClipPolygon {
  static constexpr int kMaxVertices = 10;
  std::array<Vec3d, kMaxVertices> v;
  int count = 0;
};

/// The point where the edge from `pin` (distance din >= 0 to the plane) to `pout` (dout < 0) leaves the half-space,
/// computed from the inside endpoint whatever the edge's direction, so the polygon clipper and the silhouette edges
/// of the cone buffer cut a shared edge at bit-identical points.
inline Vec3d clipPoint(const Vec3d& pin, const Vec3d& pout, double din, double dout) {
  const double t = din / (din - dout);  // din >= 0 > dout, so t in [0, 1)
  return {pin.x + t * (pout.x - pin.x), pin.y + t * (pout.y - pin.y), pin.z + t * (pout.z - pin.z)};
}

/// Clips `poly` in place against one plane. The intersection point of an edge is computed from its inside
/// endpoint towards its outside endpoint, whatever the edge's direction, so an edge shared by two polygons
/// is cut at bit-identical points in both (shared edges stay shared: no cracks after clipping).
/// A vertex with eval == 0 counts as inside. Returns the new vertex count (0 = clipped away).
int clipAgainstPlane(ClipPolygon& poly, const ClipPlane& plane);

/// The clip volume of a cone buffer: near plane z >= zNear, far plane (ConeView::farNormal: z <= zFar or a planar
/// light's plane; when finite) and four side planes |X|, |Y| <= guard of the cone's-eye view (a guard band slightly
/// wider than the buffer, so projected coordinates stay bounded and no clipped edge passes through a pixel centre).
class ConeClipVolume {
 public:
  enum : uint32_t { kNear = 1, kFar = 2, kRight = 4, kLeft = 8, kTop = 16, kBottom = 32 };
  static constexpr int kPlanes = 6;

  ConeClipVolume() = default;
  /// guard = half-width of the clip window in normalised image units (> 0.5 for a guard band).
  ConeClipVolume(const ConeView& view, double guard) { set(view, guard); }
  void set(const ConeView& view, double guard);

  /// Bit i set when q is outside plane i (kNear, kFar, ...).
  uint32_t outcode(const Vec3d& q) const {
    const double gz = m_g * q.z;
    uint32_t code = 0;
    code |= q.z < m_zNear ? kNear : 0u;
    code |= m_farN.x * q.x + m_farN.y * q.y + m_farN.z * q.z > m_farC ? kFar : 0u;
    code |= q.x > gz ? kRight : 0u;
    code |= -q.x > gz ? kLeft : 0u;
    code |= q.y > gz ? kTop : 0u;
    code |= -q.y > gz ? kBottom : 0u;
    return code;
  }
  /// Clips `poly` against the planes named in `mask` (in a fixed order). Returns the vertex count.
  int clip(ClipPolygon& poly, uint32_t mask) const;
  const ClipPlane& plane(int i) const { return m_planes[i]; }

 private:
  std::array<ClipPlane, kPlanes> m_planes;
  double m_g = 1, m_zNear = 0, m_farC = INFINITY;
  Vec3d m_farN{0, 0, 1};
};

}  // namespace ct
