#pragma once

#include "estimators/reflection_estimator.h"

namespace ct {

/// Distributed ray tracing of glossy reflections with multiple importance sampling (Veach & Guibas 1995): at
/// every glossy bounce M directions from the material's specular lobe (MaterialModel::sampleSpecular) and, per
/// area light, M directions from the light's sampler (M = glossy_samples at the first bounce, 1 deeper), both
/// stratified. The integrand p_lobe(w) L(w) splits into one term per light (L = L_e where light k is the first
/// hit) and the rest; the rest is sampled by the lobe alone, light k's term by both strategies with the power
/// heuristic w_s = p_s^2 / (p_lobe^2 + p_k^2). Directions below the geometric surface bring 0.
class RayReflectionEstimator final : public ReflectionEstimator {
 public:
  RayReflectionEstimator(const SceneAccess& access, int glossySamples)
      : m_access(access), m_glossySamples(glossySamples) {}
  Color incoming(const ShadingPoint& sp, const Integrator& integrator, const PathContext& path,
                 ThreadScratch& scratch) const override;

 private:
  /// The lobe strategy: M rays from the material's specular lobe (sampleSpecular), their texture footprints from
  /// the width of the Phong lobe of `exponent` shared among M times PathContext::lobePaths rays; hits on an area
  /// light carry its power-heuristic weight; ks (the specular reflectance's largest component) scales the paths'
  /// weights.
  Color lobeSamples(const ShadingPoint& sp, const MaterialModel& material, float exponent, double ks, int m,
                    const Integrator& integrator, const PathContext& path, ThreadScratch& scratch) const;
  /// The light strategy for light k: M rays into its cap, counted where light k is the first hit.
  Color lightSamples(const ShadingPoint& sp, const MaterialModel& material, uint32_t k, int m,
                     const PathContext& path, ThreadScratch& scratch) const;

  SceneAccess m_access;
  int m_glossySamples;
};

}  // namespace ct
