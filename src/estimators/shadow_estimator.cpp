#include "estimators/shadow_estimator.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "core/point_sets.h"
#include "estimators/cone_shadow.h"
#include "estimators/hard_shadow.h"
#include "estimators/ray_shadow.h"

namespace ct {

bool hiddenByAnotherLight(const SceneAccess& access, const LightSource& light, const Ray& ray) {
  return access.anyOtherLight(light, [&](const LightSource& other) {
    // A hit at the ray's end is not in front (a sun behind a sun: both at infinity).
    const double t = other.intersect(ray);
    return t > 0 && t < ray.tMax;
  });
}

LightEstimate rayLightEstimate(const ShadingPoint& sp, const SceneAccess& access, const LightSource& light, int n,
                               uint64_t seed, const std::optional<HighlightLobe>& highlight, ThreadScratch& scratch) {
  n = std::max(1, n);
  if (scratch.points.size() < static_cast<size_t>(n)) scratch.points.resize(n);
  Vec2* u = scratch.points.data();
  stratifiedPoints2D(n, seed, u);

  // The N rays share their origin and point towards one light: traced as coherent batches (RayAccel::occludedN),
  // summed in sample order so the estimate is the same as one ray at a time.
  constexpr int kBatch = ThreadScratch::kLightBatch;
  Ray* rays = scratch.shadowRays.data();
  LightSample* samples = scratch.lightSamples.data();
  double value[kBatch], solidAngle[kBatch], lobe[kBatch];
  bool blocked[kBatch];
  double sum = 0, visibleOmega = 0, totalOmega = 0, visibleLobe = 0, totalLobe = 0;
  for (int i0 = 0; i0 < n; i0 += kBatch) {
    const int m = std::min(kBatch, n - i0);
    light.sampleBatch(sp.spawn, u + i0, m, samples);
    int traced = 0;
    for (int k = 0; k < m; ++k) {
      const LightSample& s = samples[k];
      if (!(s.pdf > 0)) continue;  // a direction that misses the light counts as blocked
      value[traced] = s.weight / s.pdf;
      solidAngle[traced] = 1 / s.pdf;
      totalOmega += solidAngle[traced];
      if (highlight) {
        const float c = dot(highlight->axis, s.dir);
        lobe[traced] = c > 0 && dot(sp.ng, s.dir) > 0 ? std::pow(double(c), highlight->exponent) / s.pdf : 0.0;
        totalLobe += lobe[traced];
      }
      // The ray ends just before the emitter.
      rays[traced++] = Ray{sp.spawn, s.dir, 0.0f, s.distance * (1.0f - 1e-5f)};
    }
    scratch.counters.shadowRays += traced;
    access.rays.occludedN(rays, traced, blocked);
    for (int k = 0; k < traced; ++k) {
      if (blocked[k]) continue;
      visibleOmega += solidAngle[k];
      if (highlight && lobe[k] > 0 && !hiddenByAnotherLight(access, light, rays[k])) visibleLobe += lobe[k];
      sum += value[k] * std::max(0.0f, dot(sp.ns, rays[k].dir));
    }
  }
  LightEstimate e;
  e.cosIntegral = sum / n;
  // The share of the light's solid angle (samples weighted by 1 / pdf: the plain count for uniform solid-angle
  // samplers, the right share for a disc sampled by area).
  e.visibleFraction = totalOmega > 0 ? visibleOmega / totalOmega : 0.0;
  // The lobe's share the same way (the unweighted share where no sample has lobe weight).
  e.highlightVisible = totalLobe > 0 ? visibleLobe / totalLobe : e.visibleFraction;
  return e;
}

std::unique_ptr<ShadowEstimator> makeShadowEstimator(ShadowMode mode, const SceneAccess& access, int resolution,
                                                     ConeSilhouettes silhouettes) {
  switch (mode) {
    case ShadowMode::Hard: return std::make_unique<HardShadowEstimator>(access);
    case ShadowMode::Rays: return std::make_unique<RayShadowEstimator>(access);
    case ShadowMode::Cone: return std::make_unique<ConeShadowEstimator>(access, resolution, silhouettes);
  }
  throw std::invalid_argument(std::string("unknown shadow mode ") + std::to_string(int(mode)));
}

}  // namespace ct
