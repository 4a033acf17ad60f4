#pragma once

#include "estimators/shadow_estimator.h"

namespace ct {

/// Distributed ray tracing: N occlusion rays per shading point, directions from the light's own sampler
/// (uniform in solid angle over a sphere's or the sun's cap, over a rectangle's spherical rectangle) fed with
/// stratified points (a k x k jittered grid when N = k^2, scrambled Sobol otherwise); see rayLightEstimate.
class RayShadowEstimator final : public ShadowEstimator {
 public:
  explicit RayShadowEstimator(const SceneAccess& access) : m_access(access) {}
  LightEstimate estimate(const ShadingPoint& sp, uint32_t lightIndex, int samples, const LightQuery& query,
                         const PathContext& path, ThreadScratch& scratch) const override;

 private:
  SceneAccess m_access;
};

}  // namespace ct
