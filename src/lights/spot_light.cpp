// "spot": a point (or, with a radius, a small sphere) of intensity I along its axis, scaled by a smooth falloff
// f(theta) of the angle from the axis: 1 up to cone_angle - falloff_angle, 0 beyond cone_angle, a smoothstep in
// cos(theta) between (as pbrt-v4's SpotLight). With a radius r it is the sphere light of radiance I / (pi r^2)
// whose every term is scaled by f at the receiving point (exact as r -> 0; the falloff is taken as constant over
// the light's small cap). The geometry is the point's or the sphere's: this class only adds the falloff.
#include <algorithm>

#include "lights/light.h"

namespace ct {
namespace {

Light shapeOf(const Light& l) {
  Light shape = l;
  shape.type = l.radius > 0 ? Light::Type::Sphere : Light::Type::Point;
  if (l.radius > 0) shape.power = l.power / (kPi * l.radius * l.radius);
  return shape;
}

class SpotLight final : public LightSource {
 public:
  explicit SpotLight(const Light& l)
      : m_shape(l.radius > 0 ? makeSphereLight(shapeOf(l)) : makePointLight(shapeOf(l))),
        m_position(l.position),
        m_axis(normalize(l.direction)),
        m_cosOuter(std::cos(double(l.angleDeg) * kPiD / 180)),
        m_cosInner(std::cos(double(l.angleDeg - l.falloffDeg) * kPiD / 180)) {}
  Color radiance() const override { return m_shape->radiance(); }
  Color emittedTowards(const Vec3& p) const override { return radiance() * float(falloff(p)); }
  bool isDelta() const override { return m_shape->isDelta(); }
  bool contains(const Vec3& p) const override { return m_shape->contains(p); }
  std::optional<Cone> boundingCone(const Vec3& p) const override { return m_shape->boundingCone(p); }
  double unoccludedCosine(const Vec3& p, const Vec3& n) const override {
    return falloff(p) * m_shape->unoccludedCosine(p, n);
  }
  std::optional<LightSample> sample(const Vec3& p, Vec2 u) const override { return scaled(p, m_shape->sample(p, u)); }
  double pdf(const Vec3& p, const Vec3& w) const override { return m_shape->pdf(p, w); }
  std::optional<LightSample> towardsCentre(const Vec3& p) const override {
    return scaled(p, m_shape->towardsCentre(p));
  }
  double intersect(const Ray& ray) const override { return m_shape->intersect(ray); }
  void drawEmitter(const Cone& cone, SurfaceBuffer& buffer, const SurfaceItem& item) const override {
    m_shape->drawEmitter(cone, buffer, item);
  }
  void drawOccluder(const Cone& cone, ConeBuffer& buffer) const override { m_shape->drawOccluder(cone, buffer); }
  bool mayOcclude(const Cone& cone) const override { return m_shape->mayOcclude(cone); }
  double lobeMass(const Vec3& p, const Vec3& r, const Vec3& ng, double e) const override {
    const double f = falloff(p);
    return f > 0 ? f * m_shape->lobeMass(p, r, ng, e) : 0.0;
  }

 private:
  /// f(theta) for the direction from the light's centre to p.
  double falloff(const Vec3& p) const {
    const Vec3 v = p - m_position;
    const double len = length(v);
    if (!(len > 0)) return 0;
    const double c = dot(v, m_axis) / len;
    if (c >= m_cosInner) return 1;
    if (c <= m_cosOuter) return 0;
    const double t = (c - m_cosOuter) / (m_cosInner - m_cosOuter);
    return t * t * (3 - 2 * t);
  }
  std::optional<LightSample> scaled(const Vec3& p, std::optional<LightSample> s) const {
    if (s) s->weight *= falloff(p);
    return s;
  }

  std::unique_ptr<LightSource> m_shape;
  Vec3 m_position, m_axis;
  double m_cosOuter, m_cosInner;
};

}  // namespace

std::unique_ptr<LightSource> makeSpotLight(const Light& light) { return std::make_unique<SpotLight>(light); }

}  // namespace ct
