// "sun": a distant disc of angular diameter delta seen in the same directions from every point, giving irradiance
// E on a surface facing it: a cap of half-angle a = delta / 2 and uniform radiance L = E / (pi sin^2 a), since the
// cosine integral over a cap above the horizon is pi sin^2 a. The fixed cone of cone tracing.
#include <algorithm>

#include "cone/surface_buffer.h"
#include "core/sampling.h"
#include "core/spherical.h"
#include "lights/light.h"
#include "render/camera.h"

namespace ct {
namespace {

/// How far the sun is drawn in a reflection colour buffer: beyond the scene format's coordinate limit (1e9), so
/// behind every surface, and still a well-conditioned sphere in float (its radius is ~5e9 for the default size).
constexpr double kSunDrawDistance = 1e12;

class SunLight final : public LightSource {
 public:
  explicit SunLight(const Light& l)
      : m_toSun(-normalize(l.direction)),
        m_sinA(std::sin(0.5 * double(l.angleDeg) * kPiD / 180)),
        m_cosA(std::cos(0.5 * double(l.angleDeg) * kPiD / 180)),
        m_oneMinusCos(2 * std::pow(std::sin(0.25 * double(l.angleDeg) * kPiD / 180), 2)),
        m_radiance(l.power / float(kPiD * m_sinA * m_sinA)),
        m_frame(Frame::fromZ(m_toSun)) {}
  Color radiance() const override { return m_radiance; }
  std::optional<Cone> boundingCone(const Vec3& p) const override {
    Cone k;
    k.origin = p;
    k.axis = m_toSun;
    k.spread = float(m_sinA / m_cosA);
    k.tMin = 0;
    k.tMax = INFINITY;
    return k;
  }
  double unoccludedCosine(const Vec3&, const Vec3& n) const override {
    return sphereLightCosineIntegral(m_sinA, dot(n, m_toSun));
  }
  std::optional<LightSample> sample(const Vec3&, Vec2 u) const override {
    return LightSample{m_frame.toWorld(sampleUniformCap(float(m_cosA), u)), INFINITY, 1.0 / (2 * kPiD * m_oneMinusCos),
                       1.0};
  }
  double pdf(const Vec3&, const Vec3& w) const override {
    return double(dot(w, m_toSun)) >= m_cosA ? 1.0 / (2 * kPiD * m_oneMinusCos) : 0.0;
  }
  std::optional<LightSample> towardsCentre(const Vec3&) const override {
    return LightSample{m_toSun, INFINITY, 1.0, 1.0};
  }
  double intersect(const Ray& ray) const override {
    // Seen by unbounded rays whose direction lies in the cap, behind everything.
    return ray.tMax == INFINITY && double(dot(ray.dir, m_toSun)) >= m_cosA ? INFINITY : -1.0;
  }
  void drawEmitter(const Cone& cone, SurfaceBuffer& buffer, const SurfaceItem& item) const override {
    // The cap as a sphere far beyond the scene, when the cone and the cap share a direction.
    const double gap = std::acos(std::clamp(double(dot(cone.axis, m_toSun)), -1.0, 1.0));
    if (gap > std::atan(double(cone.spread)) + std::asin(m_sinA)) return;
    buffer.drawLight(cone.origin + m_toSun * float(kSunDrawDistance), float(kSunDrawDistance * m_sinA), item);
  }
  double lobeMass(const Vec3&, const Vec3& r, const Vec3& ng, double e) const override {
    return lobeOverCap(r, ng, e, m_toSun, m_sinA);
  }

 private:
  Vec3 m_toSun;  ///< unit, towards the sun (against its direction of travel)
  double m_sinA, m_cosA, m_oneMinusCos;
  Color m_radiance;
  Frame m_frame;
};

}  // namespace

std::unique_ptr<LightSource> makeSunLight(const Light& light) { return std::make_unique<SunLight>(light); }

}  // namespace ct
