#pragma once

#include "estimators/shadow_estimator.h"

namespace ct {

/// One occlusion ray to the light's centre; the cap is all visible or all hidden.
class HardShadowEstimator final : public ShadowEstimator {
 public:
  explicit HardShadowEstimator(const SceneAccess& access) : m_access(access) {}
  LightEstimate estimate(const ShadingPoint& sp, uint32_t lightIndex, int samples, const LightQuery& query,
                         const PathContext& path, ThreadScratch& scratch) const override;

 private:
  SceneAccess m_access;
};

}  // namespace ct
