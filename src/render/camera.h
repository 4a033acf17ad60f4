// Pinhole camera with the scene format's pixel convention.
#pragma once

#include "core/math.h"
#include "scene/scene.h"

namespace ct {

struct Ray {
  Vec3 origin;
  Vec3 dir;  ///< unit
  float tMin = 0;
  float tMax = INFINITY;
  /// The ray's footprint (for texture filtering): its width across the ray at the origin, and how fast the width
  /// grows per unit distance (radians, small-angle). Both 0 for a ray that stands for a point sample.
  float width = 0;
  float spread = 0;
  float widthAt(float t) const { return width + spread * t; }
};

class PinholeCamera {
 public:
  PinholeCamera(const Camera& cam, int width, int height);

  /// Primary ray through image position (px, py) in pixels: px = i + u counts columns from the left,
  /// py = j + v rows from the top; (i + 0.5, j + 0.5) is the centre of pixel (i, j).
  Ray generateRay(float px, float py) const;

  /// The angle one pixel subtends at the image centre (radians, small-angle): a primary ray's footprint spread.
  float pixelSpread() const { return 2.0f * m_tanHalfFov / static_cast<float>(m_height); }

  const Vec3& forward() const { return m_forward; }
  const Vec3& right() const { return m_right; }
  const Vec3& up() const { return m_up; }

 private:
  Vec3 m_eye, m_forward, m_right, m_up;
  float m_tanHalfFov = 1, m_aspect = 1;
  int m_width = 1, m_height = 1;
};

}  // namespace ct
