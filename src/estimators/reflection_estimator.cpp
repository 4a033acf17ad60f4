#include "estimators/reflection_estimator.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "estimators/cone_reflection.h"
#include "estimators/mirror_reflection.h"
#include "estimators/ray_reflection.h"

namespace ct {

std::unique_ptr<ReflectionEstimator> makeReflectionEstimator(ReflectionMode mode, const SceneAccess& access,
                                                             const RenderSettings& settings) {
  switch (mode) {
    case ReflectionMode::Mirror: return std::make_unique<MirrorReflectionEstimator>();
    case ReflectionMode::Rays: return std::make_unique<RayReflectionEstimator>(access, settings.glossySamples);
    case ReflectionMode::Cone:
      return std::make_unique<ConeReflectionEstimator>(access, settings, ConeReflectionOptions::fromSettings(settings));
  }
  throw std::invalid_argument(std::string("unknown reflection mode ") + std::to_string(int(mode)));
}

}  // namespace ct
