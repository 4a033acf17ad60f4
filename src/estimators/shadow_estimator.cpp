#include "estimators/shadow_estimator.h"

#include <stdexcept>

#include "core/spherical.h"
#include "estimators/hard_shadow.h"
#include "estimators/ray_shadow.h"
#if __has_include("estimators/cone_shadow.h")
#include "estimators/cone_shadow.h"
#define CONETRACE_HAVE_CONE_SHADOW 1
#endif

namespace ct {

double unoccludedCosineIntegral(const Vec3& p, const Vec3& n, const Light& light) {
  const Vec3 v = light.position - p;
  const double d = length(v);
  if (d <= light.radius) return kPiD;  // inside the light: the whole hemisphere is the light
  return sphereLightCosineIntegral(light.radius / d, dot(n, v) / d);
}

std::unique_ptr<ShadowEstimator> makeShadowEstimator(ShadowMode mode, const SceneAccess& access) {
  switch (mode) {
    case ShadowMode::Hard: return std::make_unique<HardShadowEstimator>(access);
    case ShadowMode::Rays: return std::make_unique<RayShadowEstimator>(access);
    case ShadowMode::Cone:
#ifdef CONETRACE_HAVE_CONE_SHADOW
      return std::make_unique<ConeShadowEstimator>(access);
#else
      break;
#endif
  }
  throw std::invalid_argument(std::string("shadow mode '") + toString(mode) + "' is not implemented yet");
}

}  // namespace ct
