// "point": intensity I (W/sr) from one position; no area, so every mode traces one shadow ray.
#include "lights/light.h"

namespace ct {
namespace {

class PointLight final : public LightSource {
 public:
  explicit PointLight(const Light& l) : m_position(l.position), m_intensity(l.power) {}
  Color radiance() const override { return m_intensity; }
  bool isDelta() const override { return true; }
  std::optional<Cone> boundingCone(const Vec3&) const override { return std::nullopt; }
  double unoccludedCosine(const Vec3& p, const Vec3& n) const override {
    const auto s = towardsCentre(p);
    return s ? std::max(0.0, double(dot(n, s->dir))) * s->weight : 0.0;
  }
  std::optional<LightSample> sample(const Vec3& p, Vec2) const override { return towardsCentre(p); }
  double pdf(const Vec3&, const Vec3&) const override { return 0; }
  std::optional<LightSample> towardsCentre(const Vec3& p) const override {
    const Vec3 v = m_position - p;
    const float d2 = lengthSquared(v);
    if (!(d2 > 0)) return std::nullopt;  // a point light exactly on the surface: no defined direction, no light
    const float d = std::sqrt(d2);
    return LightSample{v / d, d, 1.0, 1.0 / d2};
  }

 private:
  Vec3 m_position;
  Color m_intensity;
};

}  // namespace

std::unique_ptr<LightSource> makePointLight(const Light& light) { return std::make_unique<PointLight>(light); }

}  // namespace ct
