#include "estimators/ray_shadow.h"

#include "core/point_sets.h"
#include "core/sampling.h"

#include <algorithm>

namespace ct {

LightEstimate RayShadowEstimator::estimate(const ShadingPoint& sp, uint32_t lightIndex, int samples, bool,
                                           const PathContext& path, ThreadScratch& scratch) const {
  const Light& light = m_access.scene.lights[lightIndex];
  const Vec3 toCenter = light.position - sp.spawn;
  const float d = length(toCenter);
  LightEstimate e;
  if (d <= light.radius) {
    e.cosIntegral = unoccludedCosineIntegral(sp.p, sp.ns, light);
    return e;
  }
  const Vec3 axis = toCenter / d;
  const float sinA = light.radius / d;
  const float cosMax = std::sqrt(std::max(0.0f, 1.0f - sinA * sinA));
  const Frame frame = Frame::fromZ(axis);
  const double capOmega = 2.0 * kPiD * (1.0 - double(cosMax));

  const int n = std::max(1, samples);
  if (scratch.points.size() < static_cast<size_t>(n)) scratch.points.resize(n);
  Vec2* u = scratch.points.data();
  stratifiedPoints2D(n, path.sampler->streamSeed(SampleDim::Light, lightIndex, path.key), u);

  // The N rays share their origin and point into one cap: traced as coherent batches (RayAccel::occludedN),
  // summed in sample order so the estimate is the same as one ray at a time.
  constexpr int kBatch = 64;
  Ray rays[kBatch];
  bool blocked[kBatch];
  double sum = 0;
  int visible = 0;
  for (int i0 = 0; i0 < n; i0 += kBatch) {
    const int m = std::min(kBatch, n - i0);
    for (int k = 0; k < m; ++k) {
      const Vec3 w = frame.toWorld(sampleUniformCap(cosMax, u[i0 + k]));
      // The ray ends where it meets the light's sphere (directions in the cap always do).
      double tLight = intersectSphere(sp.spawn, w, light.position, light.radius, 0.0, INFINITY);
      if (tLight < 0) tLight = d;  // rounding at the cap's rim: the tangent distance is about d
      rays[k] = Ray{sp.spawn, w, 0.0f, static_cast<float>(tLight) * (1.0f - 1e-5f)};
    }
    scratch.counters.shadowRays += m;
    m_access.rays.occludedN(rays, m, blocked);
    for (int k = 0; k < m; ++k) {
      if (blocked[k]) continue;
      ++visible;
      sum += std::max(0.0f, dot(sp.ns, rays[k].dir));
    }
  }
  e.cosIntegral = capOmega * sum / n;
  e.visibleFraction = static_cast<double>(visible) / n;
  return e;
}

}  // namespace ct
