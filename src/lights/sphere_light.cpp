// "sphere": a sphere of uniform emitted radiance L_e, seen from outside as a spherical cap.
#include <algorithm>

#include "accel/ray_accel.h"
#include "cone/cone_buffer.h"
#include "cone/cone_hit.h"
#include "cone/surface_buffer.h"
#include "core/sampling.h"
#include "core/spherical.h"
#include "lights/light.h"

namespace ct {
namespace {

class SphereLight final : public LightSource {
 public:
  explicit SphereLight(const Light& l) : m_center(l.position), m_radius(l.radius), m_radiance(l.power) {}
  Color radiance() const override { return m_radiance; }
  bool contains(const Vec3& p) const override { return lengthSquared(m_center - p) <= m_radius * m_radius; }
  std::optional<Cone> boundingCone(const Vec3& p) const override {
    if (contains(p)) return std::nullopt;
    return Cone::toSphere(p, m_center, m_radius);
  }
  double unoccludedCosine(const Vec3& p, const Vec3& n) const override {
    const Vec3 v = m_center - p;
    const double d = length(v);
    if (d <= m_radius) return kPiD;  // inside the light: the whole hemisphere is the light
    return sphereLightCosineIntegral(m_radius / d, dot(n, v) / d);
  }
  std::optional<LightSample> sample(const Vec3& p, Vec2 u) const override {
    LightSample s;
    sampleBatch(p, &u, 1, &s);
    return s.pdf > 0 ? std::optional<LightSample>(s) : std::nullopt;
  }
  void sampleBatch(const Vec3& p, const Vec2* u, int n, LightSample* out) const override {
    float cosMax, oneMinusCos;
    if (!cap(p, cosMax, oneMinusCos)) {
      std::fill(out, out + n, LightSample::none());
      return;
    }
    const Frame frame = Frame::fromZ(normalize(m_center - p));
    const double pdf = 1.0 / (kTwoPi * oneMinusCos);
    for (int i = 0; i < n; ++i) {
      const Vec3 w = frame.toWorld(sampleUniformCap(cosMax, u[i]));
      // The sample ends where it meets the sphere (directions in the cap always do).
      double t = intersectSphere(p, w, m_center, m_radius, 0.0, INFINITY);
      if (t < 0) t = length(m_center - p);  // rounding at the cap's rim: the tangent distance is about d
      out[i] = LightSample{w, float(t), pdf, 1.0};
    }
  }
  double pdf(const Vec3& p, const Vec3&) const override {
    // Directions that meet the sphere are those of the cap; callers ask for directions that hit the light.
    float cosMax, oneMinusCos;
    return cap(p, cosMax, oneMinusCos) ? 1.0 / (kTwoPi * oneMinusCos) : 0.0;
  }
  std::optional<LightSample> towardsCentre(const Vec3& p) const override {
    const Vec3 v = m_center - p;
    const float d = length(v);
    if (d <= m_radius) return std::nullopt;
    return LightSample{v / d, d - m_radius, 1.0, 1.0};
  }
  double intersect(const Ray& ray) const override {
    return intersectSphere(ray.origin, ray.dir, m_center, m_radius, ray.tMin, ray.tMax);
  }
  void drawEmitter(const Cone& cone, SurfaceBuffer& buffer, const SurfaceItem& item) const override {
    if (coneIntersectsSphere(cone, m_center, m_radius)) buffer.drawLight(m_center, m_radius, item);
  }
  void drawOccluder(const Cone& cone, ConeBuffer& buffer) const override {
    if (mayOcclude(cone)) buffer.drawSphere(m_center, m_radius);
  }
  bool mayOcclude(const Cone& cone) const override { return coneIntersectsSphere(cone, m_center, m_radius); }
  double lobeMass(const Vec3& p, const Vec3& r, const Vec3& ng, double e) const override {
    const Vec3 toLight = m_center - p;
    const double d = length(toLight);
    if (!(d > m_radius)) return 0;
    return lobeOverCap(r, ng, e, toLight, m_radius / d);
  }

 private:
  /// The cap seen from p: cosine of its half-angle and 1 - that cosine (precise for tiny caps); false inside.
  bool cap(const Vec3& p, float& cosMax, float& oneMinusCos) const {
    const float d2 = lengthSquared(m_center - p);
    const float r2 = m_radius * m_radius;
    if (!(d2 > r2)) return false;
    const float sin2 = r2 / d2;
    cosMax = std::sqrt(1.0f - sin2);
    oneMinusCos = sin2 / (1.0f + cosMax);
    return true;
  }

  Vec3 m_center;
  float m_radius;
  Color m_radiance;
};

}  // namespace

std::unique_ptr<LightSource> makeSphereLight(const Light& light) { return std::make_unique<SphereLight>(light); }

}  // namespace ct
