#pragma once

#include "estimators/shadow_estimator.h"

namespace ct {

/// Distributed ray tracing (issue 3): N occlusion rays per shading point, directions uniform in solid angle over
/// the light's cap and stratified (a k x k jittered grid when N = k^2, scrambled Sobol otherwise).
/// Estimator: (cap solid angle / N) * sum of V(w_i) max(0, n.w_i).
class RayShadowEstimator final : public ShadowEstimator {
 public:
  explicit RayShadowEstimator(const SceneAccess& access) : m_access(access) {}
  LightEstimate estimate(const ShadingPoint& sp, uint32_t lightIndex, int samples, bool wantVisibility,
                         const PathContext& path, ThreadScratch& scratch) const override;

 private:
  SceneAccess m_access;
};

}  // namespace ct
