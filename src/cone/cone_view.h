// The cone's-eye view (paper §3.2): a perspective camera sitting at a cone's apex, looking down its axis,
// whose image is the cone buffer. The cone's rim maps to the circle of radius 0.5 about the image centre.
#pragma once

#include <cmath>

#include "cone/cone.h"
#include "core/math.h"

namespace ct {


/// Relative size of the near-plane offset for cones starting at their apex: zNear = kNearRelative * tMax
/// (or kNearRelative itself for an infinite cone). Geometry closer to the apex than zNear is ignored.
inline constexpr double kNearRelative = 1e-6;

/// The cone's-eye view of one cone at buffer resolution N.
///
/// Cone frame: +z = axis (Duff et al.'s basis, in double), origin at the apex. A local point q = (x, y, z),
/// z > 0, projects to normalised image coordinates (X, Y) = (x, y) / (2 h z), so the axis maps to (0, 0) and
/// the cone's rim (x^2 + y^2 = h^2 z^2) to the circle of radius 0.5. The buffer covers [-0.5, 0.5]^2 with
/// N x N pixels; pixel (i, j) has its centre at X = (i + 0.5)/N - 0.5, Y = (j + 0.5)/N - 0.5, so j = 0 is
/// the row of most negative local y ("bottom" in a y-up image) and i = 0 the column of most negative x.
/// A pixel belongs to the light (the cone's cross-section) when its centre lies in the closed disc
/// X^2 + Y^2 <= 0.25.
class ConeView {
 public:
  ConeView() = default;
  /// View of `cone` (spread > 0) at resolution N (any N >= 1; the buffer uses 4..256).
  ConeView(const Cone& cone, int resolution) { set(cone, resolution); }

  /// Re-targets the view; cheap (a frame, a few divisions).
  void set(const Cone& cone, int resolution);

  int resolution() const { return m_n; }
  /// The apex (world, double).
  const Vec3d& origin() const { return m_origin; }
  double spread() const { return m_h; }
  /// Depth (along the axis) of the near clipping plane: max(tMin, kNearRelative * scale), > 0.
  double zNear() const { return m_zNear; }
  /// Depth of the far clipping plane (cone.tMax, may be +inf).
  double zFar() const { return m_zFar; }
  /// The far half-space dot(farNormal(), q) <= farOffset() of local points q: the plane z = zFar, or the cone's
  /// oblique far plane (Cone::farNormal). farNormalWorld() is farNormal() in world coordinates.
  const Vec3d& farNormal() const { return m_farN; }
  const Vec3d& farNormalWorld() const { return m_farW; }
  double farOffset() const { return m_farC; }
  bool hasObliqueFar() const { return m_oblique; }

  /// World point -> cone-local point (double, apex at the origin).
  Vec3d toLocal(const Vec3& p) const {
    const Vec3d d{double(p.x) - m_origin.x, double(p.y) - m_origin.y, double(p.z) - m_origin.z};
    return {dot(d, m_s), dot(d, m_t), dot(d, m_a)};
  }
  /// World direction -> cone-local direction.
  Vec3d dirToLocal(const Vec3& v) const {
    const Vec3d d{v.x, v.y, v.z};
    return {dot(d, m_s), dot(d, m_t), dot(d, m_a)};
  }
  /// Cone-local direction -> world direction.
  Vec3d dirToWorld(const Vec3d& v) const { return m_s * v.x + m_t * v.y + m_a * v.z; }
  /// Cone-local point -> world point.
  Vec3 toWorld(const Vec3d& q) const {
    return {float(m_origin.x + q.x * m_s.x + q.y * m_t.x + q.z * m_a.x),
            float(m_origin.y + q.x * m_s.y + q.y * m_t.y + q.z * m_a.y),
            float(m_origin.z + q.x * m_s.z + q.y * m_t.z + q.z * m_a.z)};
  }

  /// Normalised image X (or Y) of a local point with z > 0.
  double projectX(const Vec3d& q) const { return q.x * m_halfInvH / q.z; }
  double projectY(const Vec3d& q) const { return q.y * m_halfInvH / q.z; }
  /// Normalised image coordinate of the centre of pixel column (or row) i.
  double pixelCenter(int i) const { return (i + 0.5) * m_invN - 0.5; }
  /// Unnormalised local direction w = (2hX, 2hY, 1) through the centre of pixel (i, j).
  Vec3d pixelDirection(int i, int j) const { return {2 * m_h * pixelCenter(i), 2 * m_h * pixelCenter(j), 1.0}; }
  /// Unit world direction through the centre of pixel (i, j).
  Vec3 pixelDirectionWorld(int i, int j) const;
  /// True when the centre of pixel (i, j) lies in the light's disc.
  bool inDisc(int i, int j) const {
    const double x = pixelCenter(i), y = pixelCenter(j);
    return x * x + y * y <= 0.25;
  }
  /// Solid angle (sr) of pixel (i, j), evaluated at its centre: (2h/N)^2 / (1 + 4h^2 (X^2 + Y^2))^(3/2).
  double pixelSolidAngle(int i, int j) const;

 private:
  Vec3d m_origin, m_s{1, 0, 0}, m_t{0, 1, 0}, m_a{0, 0, 1};
  double m_h = 1, m_halfInvH = 0.5, m_zNear = kNearRelative, m_zFar = INFINITY, m_invN = 1.0 / 64;
  Vec3d m_farN{0, 0, 1}, m_farW{0, 0, 1};
  double m_farC = INFINITY;
  bool m_oblique = false;
  int m_n = 64;
};

}  // namespace ct
