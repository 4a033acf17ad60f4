#include "estimators/reflection_estimator.h"

#include <algorithm>
#include <stdexcept>

#include "estimators/cone_reflection.h"
#include "estimators/mirror_reflection.h"
#include "estimators/ray_reflection.h"

namespace ct {

std::unique_ptr<ReflectionEstimator> makeReflectionEstimator(ReflectionMode mode, const SceneAccess& access,
                                                             const RenderSettings& settings) {
  switch (mode) {
    case ReflectionMode::Mirror: return std::make_unique<MirrorReflectionEstimator>();
    case ReflectionMode::Rays: return std::make_unique<RayReflectionEstimator>(access, settings.glossySamples);
    case ReflectionMode::Cone: {
      if (!access.cones) break;
      ConeReflectionOptions options;
      // Half the shadow buffer's N (default 64 -> 32): the lobe weighting smooths the reflection buffer's
      // discretisation, where the shadow buffer's coverage fraction is the answer itself (measured in
      // docs/cone-tracing.md §7: N = 64 costs 40 % more time for no lower RMSE on the glossy scene).
      options.resolution = std::max(8, settings.coneBuffer / 2);
      return std::make_unique<ConeReflectionEstimator>(access, settings, options);
    }
  }
  throw std::invalid_argument(std::string("reflection mode '") + toString(mode) + "' needs the cone BVH");
}

}  // namespace ct
