#pragma once

#include "estimators/reflection_estimator.h"

namespace ct {

/// Every specular material reflects as a perfect mirror (an exponent is ignored).
class MirrorReflectionEstimator final : public ReflectionEstimator {
 public:
  Color incoming(const ShadingPoint& sp, const Integrator& integrator, const PathContext& path,
                 ThreadScratch& scratch) const override;
};

}  // namespace ct
