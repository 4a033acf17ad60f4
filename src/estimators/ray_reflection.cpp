#include "estimators/ray_reflection.h"

#include <algorithm>
#include <vector>

#include "core/point_sets.h"
#include "render/integrator.h"

namespace ct {
namespace {

/// Power heuristic weight of a strategy with pdf `a` against one with pdf `b` (equal sample counts).
float powerWeight(float a, float b) {
  const float a2 = a * a, b2 = b * b;
  return a2 + b2 > 0 ? a2 / (a2 + b2) : 0.0f;
}

/// m stratified points from `seed`: in `pool` (grown as needed) when m > 1, else in `single`, so a deeper bounce
/// (m == 1) never overwrites the set of the bounce above it.
const Vec2* stratifiedSet(int m, uint64_t seed, std::vector<Vec2>& pool, Vec2& single) {
  Vec2* u = &single;
  if (m > 1) {
    if (pool.size() < static_cast<size_t>(m)) pool.resize(m);
    u = pool.data();
  }
  stratifiedPoints2D(m, seed, u);
  return u;
}

}  // namespace

Color RayReflectionEstimator::incoming(const ShadingPoint& sp, const Integrator& integrator, const PathContext& path,
                                       ThreadScratch& scratch) const {
  const MaterialModel& material = m_access.material(sp);
  const SpecularLobe lobe = material.specularLobe();
  const double ks = material.specularReflectance().maxComponent();
  if (!lobe.isGlossy()) return mirrorIncoming(sp, integrator, path, scratch, ks);
  const int m = path.primary() ? m_glossySamples : 1;
  Color sum = lobeSamples(sp, material, float(lobe.exponent), ks, m, integrator, path, scratch);
  for (uint32_t k = 0; k < m_access.scene.lights.size(); ++k)
    if (!m_access.light(k).isDelta()) sum += lightSamples(sp, material, k, m, path, scratch);
  return sum / static_cast<float>(m);
}

Color RayReflectionEstimator::lobeSamples(const ShadingPoint& sp, const MaterialModel& material, float e, double ks,
                                          int m, const Integrator& integrator, const PathContext& path,
                                          ThreadScratch& scratch) const {
  Vec2 single;
  const Vec2* u = stratifiedSet(m, path.sampler->streamSeed(SampleDim::Lobe, path.key), scratch.lobePoints, single);
  // Each ray's texture footprint is its share of the lobe among all the rays that sample it, these m and those of
  // the paths beside this one (after a first glossy bounce of M rays, each of the M paths sends one ray at the
  // next): the estimate converges to the lobe's integral of the unfiltered texture, as the cone estimator's
  // filtering over its shading cells does.
  const int64_t rays = m * path.lobePaths;
  const float spread = lobeRaySpread(e, rays);
  // Each ray carries 1/m of the lobe, times the surface's specular reflectance.
  const double share = ks / m;
  Color sum;
  for (int i = 0; i < m; ++i) {
    const std::optional<LobeSample> s = material.sampleSpecular(sp, u[i]);
    if (!s) continue;
    const Vec3 w = s->wi;
    if (dot(w, sp.ng) <= 0) continue;  // below the surface: brings 0
    ++scratch.counters.reflectionRays;
    SurfaceHit hit;
    const Ray ray{sp.spawn, w, 0.0f, INFINITY, sp.footprint, spread};
    const bool found = m_access.rays.intersect(ray, hit);
    if (found && hit.light) {
      const LightSource& light = m_access.light(hit.geom);
      sum += light.emittedTowards(sp.spawn) * powerWeight(s->pdf, float(light.pdf(sp.spawn, w)));
      continue;
    }
    sum += integrator.radianceOfHit(w, found ? &hit : nullptr, path.lobeRayChild(i, share, rays), scratch, nullptr,
                                    found ? ray.widthAt(hit.t) : 0);
  }
  return sum;
}

Color RayReflectionEstimator::lightSamples(const ShadingPoint& sp, const MaterialModel& material, uint32_t k, int m,
                                           const PathContext& path, ThreadScratch& scratch) const {
  const LightSource& light = m_access.light(k);
  if (light.contains(sp.spawn)) return {};
  // Only intersection rays below (no recursion), so the shared point and sample arrays are safe to use.
  Vec2 single;
  const Vec2* u =
      stratifiedSet(m, path.sampler->streamSeed(SampleDim::GlossyLight, k, path.key), scratch.points, single);
  double weight = 0;
  LightSample* samples = scratch.lightSamples.data();
  for (int i0 = 0; i0 < m; i0 += ThreadScratch::kLightBatch) {
    const int n = std::min(ThreadScratch::kLightBatch, m - i0);
    light.sampleBatch(sp.spawn, u + i0, n, samples);
    for (int i = 0; i < n; ++i) {
      const LightSample& s = samples[i];
      if (!(s.pdf > 0)) continue;
      const Vec3 w = s.dir;
      const float pdfLight = float(s.pdf);
      if (dot(w, sp.ng) <= 0) continue;
      const float pdfLobe = material.specularPdf(sp, w);
      if (!(pdfLobe > 0)) continue;
      ++scratch.counters.reflectionRays;
      SurfaceHit hit;
      if (!m_access.rays.intersect(Ray{sp.spawn, w, 0.0f, INFINITY}, hit)) continue;
      if (!hit.light || hit.geom != k) continue;  // what blocks the light is the lobe's
      // f / p_light * w_light = p_lobe L_e / p_light * p_light^2 / (p_lobe^2 + p_light^2)
      weight += double(pdfLobe) * s.weight / pdfLight * powerWeight(pdfLight, pdfLobe);
    }
  }
  return light.radiance() * static_cast<float>(weight);
}

}  // namespace ct
