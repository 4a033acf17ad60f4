// reflections: "mirror" — one ray along the mirror direction, whatever the exponent.
#include "estimators/mirror_reflection.h"

#include "render/integrator.h"

namespace ct {

Color mirrorIncoming(const ShadingPoint& sp, const Integrator& integrator, const PathContext& path,
                     ThreadScratch& scratch, double share) {
  const Vec3 r = mirrorDirection(sp);
  if (dot(r, sp.ng) <= 0) return {};
  ++scratch.counters.reflectionRays;
  // The reflected ray starts as wide as the reflecting point's footprint; its growth after the bounce is not tracked.
  return integrator.radiance(Ray{sp.spawn, r, 0.0f, INFINITY, sp.footprint, 0.0f}, path.child(0, share), scratch);
}

Color MirrorReflectionEstimator::incoming(const ShadingPoint& sp, const Integrator& integrator,
                                          const PathContext& path, ThreadScratch& scratch) const {
  return mirrorIncoming(sp, integrator, path, scratch);
}

}  // namespace ct
