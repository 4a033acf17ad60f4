#include "lights/light.h"

#include <algorithm>

#include "core/spherical.h"

namespace ct {

std::unique_ptr<LightSource> makeLight(const Light& light) {
  switch (light.type) {
    case Light::Type::Point: return makePointLight(light);
    case Light::Type::Sphere: return makeSphereLight(light);
    default: break;
  }
  return makePointLight(light);
}

bool lobeNegligible(const Vec3& r, double e, const Vec3& axis, double a) {
  const double gap = std::acos(std::clamp(double(dot(r, axis)), -1.0, 1.0)) - a;
  return gap >= 0.5 * kPiD || (gap > 0 && (e + 1) * std::log(std::cos(gap)) < std::log(1e-6));
}

double lobeOverCap(const Vec3& r, const Vec3& ng, double e, const Vec3& toCap, double a) {
  if (lobeNegligible(r, e, toCap / length(toCap), a)) return 0;
  const double r3[3] = {r.x, r.y, r.z}, l3[3] = {toCap.x, toCap.y, toCap.z}, n3[3] = {ng.x, ng.y, ng.z};
  return phongLobeOverCap(r3, e, l3, a, n3, 1e-3);
}

LightList makeLights(const Scene& scene) {
  LightList out;
  out.reserve(scene.lights.size());
  for (const Light& l : scene.lights) out.push_back(makeLight(l));
  return out;
}

}  // namespace ct
