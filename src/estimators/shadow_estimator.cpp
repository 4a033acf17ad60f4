#include "estimators/shadow_estimator.h"

#include <stdexcept>

#include "core/spherical.h"
#include "estimators/hard_shadow.h"
#include "estimators/ray_shadow.h"
#include "estimators/cone_shadow.h"

namespace ct {

double unoccludedCosineIntegral(const Vec3& p, const Vec3& n, const Light& light) {
  const Vec3 v = light.position - p;
  const double d = length(v);
  if (d <= light.radius) return kPiD;  // inside the light: the whole hemisphere is the light
  return sphereLightCosineIntegral(light.radius / d, dot(n, v) / d);
}

std::unique_ptr<ShadowEstimator> makeShadowEstimator(ShadowMode mode, const SceneAccess& access, int resolution,
                                                     ConeSilhouettes silhouettes) {
  switch (mode) {
    case ShadowMode::Hard: return std::make_unique<HardShadowEstimator>(access);
    case ShadowMode::Rays: return std::make_unique<RayShadowEstimator>(access);
    case ShadowMode::Cone:
      if (!access.cones) break;
      return std::make_unique<ConeShadowEstimator>(access, resolution, silhouettes);
  }
  throw std::invalid_argument(std::string("shadow mode '") + toString(mode) + "' needs the cone BVH");
}

}  // namespace ct
