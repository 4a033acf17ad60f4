#include "estimators/ray_reflection.h"

#include "core/point_sets.h"
#include "core/sampling.h"
#include "render/integrator.h"

namespace ct {

Color RayReflectionEstimator::incoming(const ShadingPoint& sp, const Integrator& integrator, const PathContext& path,
                                       ThreadScratch& scratch) const {
  if (!sp.material->exponent) return mirrorIncoming(sp, integrator, path, scratch);
  const float e = *sp.material->exponent;
  const Frame lobe = Frame::fromZ(mirrorDirection(sp));
  const int m = path.primary() ? m_glossySamples : 1;

  // m > 1 only at the first bounce; deeper bounces (m == 1) use a local point, so the recursion never
  // overwrites the set this loop reads.
  Vec2 single;
  Vec2* u = &single;
  if (m > 1) {
    if (scratch.lobePoints.size() < static_cast<size_t>(m)) scratch.lobePoints.resize(m);
    u = scratch.lobePoints.data();
  }
  stratifiedPoints2D(m, path.sampler->streamSeed(SampleDim::Lobe, path.key), u);
  Color sum;
  for (int i = 0; i < m; ++i) {
    const Vec3 w = lobe.toWorld(samplePhongLobe(e, u[i]));
    if (dot(w, sp.ng) <= 0) continue;  // below the surface: brings 0
    ++scratch.counters.reflectionRays;
    sum += integrator.radiance(Ray{sp.spawn, w, 0.0f, INFINITY}, path.child(i), scratch);
  }
  return sum / static_cast<float>(m);
}

}  // namespace ct
