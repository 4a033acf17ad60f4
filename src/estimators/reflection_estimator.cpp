#include "estimators/reflection_estimator.h"

#include <algorithm>
#include <stdexcept>

#include "core/spherical.h"
#include "estimators/cone_reflection.h"
#include "estimators/mirror_reflection.h"
#include "estimators/ray_reflection.h"

namespace ct {

double lobeOverSphereLight(const Vec3& p, const Vec3& r, const Vec3& ng, double e, const Light& light) {
  const Vec3 toLight = light.position - p;
  const double d = length(toLight);
  if (!(d > light.radius)) return 0;
  // Skip where the lobe's bound cos^(e+1)(gap) at the cap's nearest direction is below 1e-6 (gap = angle to the
  // centre - a): cos(gap) = cos(angle) cos(a) + sin(angle) sin(a), with no inverse trigonometry.
  const double sinA = light.radius / d, cosA = std::sqrt(1 - sinA * sinA);
  const double cosC = std::clamp(double(dot(r, toLight)) / d, -1.0, 1.0), sinC = std::sqrt(1 - cosC * cosC);
  const double cosGap = cosC * cosA + sinC * sinA;
  if (cosC < cosA && (cosGap <= 0 || (e + 1) * std::log(cosGap) < std::log(1e-6))) return 0;
  const double a = std::asin(sinA);
  const double r3[3] = {r.x, r.y, r.z}, l3[3] = {toLight.x, toLight.y, toLight.z}, n3[3] = {ng.x, ng.y, ng.z};
  return phongLobeOverCapGauss(r3, e, l3, a, n3);
}

std::unique_ptr<ReflectionEstimator> makeReflectionEstimator(ReflectionMode mode, const SceneAccess& access,
                                                             const RenderSettings& settings) {
  switch (mode) {
    case ReflectionMode::Mirror: return std::make_unique<MirrorReflectionEstimator>();
    case ReflectionMode::Rays: return std::make_unique<RayReflectionEstimator>(access, settings.glossySamples);
    case ReflectionMode::Cone: {
      if (!access.cones) break;
      return std::make_unique<ConeReflectionEstimator>(access, settings, ConeReflectionOptions::fromSettings(settings));
    }
  }
  throw std::invalid_argument(std::string("reflection mode '") + toString(mode) + "' needs the cone BVH");
}

}  // namespace ct
