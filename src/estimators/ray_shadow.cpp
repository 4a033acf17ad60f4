#include "estimators/ray_shadow.h"

namespace ct {

LightEstimate RayShadowEstimator::estimate(const ShadingPoint& sp, uint32_t lightIndex, int samples, const LightQuery& query,
                                           const PathContext& path, ThreadScratch& scratch) const {
  const LightSource& light = m_access.light(lightIndex);
  if (light.contains(sp.spawn)) return LightEstimate{light.unoccludedCosine(sp.p, sp.ns), 1.0};
  return rayLightEstimate(sp, m_access, light, samples,
                          path.sampler->streamSeed(SampleDim::Light, lightIndex, path.key), query.highlight,
                          scratch);
}

}  // namespace ct
