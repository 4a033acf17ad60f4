// shadows: "hard" — one ray to the light's centre decides visibility (0 or 1) for the whole cap.
#include "estimators/hard_shadow.h"

namespace ct {

LightEstimate HardShadowEstimator::estimate(const ShadingPoint& sp, uint32_t lightIndex, int, bool,
                                            const PathContext&, ThreadScratch& scratch) const {
  const Light& light = m_access.scene.lights[lightIndex];
  const Vec3 toCenter = light.position - sp.spawn;
  const float d = length(toCenter);
  LightEstimate e;
  if (d <= light.radius) {  // inside the light: nothing can be in between
    e.cosIntegral = unoccludedCosineIntegral(sp.p, sp.ns, light);
    return e;
  }
  ++scratch.counters.shadowRays;
  const Ray ray{sp.spawn, toCenter / d, 0.0f, d - light.radius};
  const bool blocked = m_access.rays.occluded(ray);
  e.visibleFraction = blocked ? 0.0 : 1.0;
  e.cosIntegral = blocked ? 0.0 : unoccludedCosineIntegral(sp.p, sp.ns, light);
  return e;
}

}  // namespace ct
