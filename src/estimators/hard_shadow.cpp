// shadows: "hard" — one ray to the light's centre decides visibility (0 or 1) for the whole light.
#include "estimators/hard_shadow.h"

namespace ct {

LightEstimate HardShadowEstimator::estimate(const ShadingPoint& sp, uint32_t lightIndex, int, const LightQuery& query,
                                            const PathContext&, ThreadScratch& scratch) const {
  const LightSource& light = m_access.light(lightIndex);
  LightEstimate e;
  const std::optional<LightSample> s = light.towardsCentre(sp.spawn);
  if (!s) {  // inside the light: nothing can be in between; or no centre in view: nothing to see
    e.cosIntegral = light.contains(sp.spawn) ? light.unoccludedCosine(sp.p, sp.ns) : 0.0;
    return e;
  }
  ++scratch.counters.shadowRays;
  const Ray ray{sp.spawn, s->dir, 0.0f, s->distance};
  const bool blocked = m_access.rays.occluded(ray);
  e.visibleFraction = blocked ? 0.0 : 1.0;
  e.highlightVisible = blocked || (query.highlight && hiddenByAnotherLight(m_access, light, ray)) ? 0.0 : 1.0;
  e.cosIntegral = blocked ? 0.0 : light.unoccludedCosine(sp.p, sp.ns);
  return e;
}

}  // namespace ct
