#include "render/camera.h"

#include <stdexcept>

namespace ct {

PinholeCamera::PinholeCamera(const Camera& cam, int width, int height)
    : m_eye(cam.eye), m_width(width), m_height(height) {
  m_forward = normalize(cam.lookAt - cam.eye);
  m_right = normalize(cross(m_forward, cam.up));
  m_up = cross(m_right, m_forward);
  if (!isFinite(m_right) || !isFinite(m_forward) || !(lengthSquared(m_right) > 0.5f))
    throw std::invalid_argument("camera: up is parallel to the view direction (look_at - eye), or eye equals look_at");
  m_tanHalfFov = std::tan(cam.fovDeg * kPi / 360.0f);
  m_aspect = static_cast<float>(width) / static_cast<float>(height);
}

Ray PinholeCamera::generateRay(float px, float py) const {
  // x = 2(i+u)/W - 1, y = 1 - 2(j+v)/H (scene format, camera convention).
  const float x = 2.0f * px / static_cast<float>(m_width) - 1.0f;
  const float y = 1.0f - 2.0f * py / static_cast<float>(m_height);
  const Vec3 d = m_right * (x * m_tanHalfFov * m_aspect) + m_up * (y * m_tanHalfFov) + m_forward;
  return Ray{m_eye, normalize(d), 0.0f, INFINITY};
}

}  // namespace ct
