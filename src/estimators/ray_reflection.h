#pragma once

#include "estimators/reflection_estimator.h"

namespace ct {

/// Distributed ray tracing of glossy reflections (issue 3): M rays at the first specular bounce, one per incoming
/// ray deeper, importance-sampled from the normalized Phong lobe and stratified. Each sample carries weight 1/M
/// (the lobe's pdf cancels the lobe), and directions below the surface bring 0.
class RayReflectionEstimator final : public ReflectionEstimator {
 public:
  explicit RayReflectionEstimator(int glossySamples) : m_glossySamples(glossySamples) {}
  Color incoming(const ShadingPoint& sp, const Integrator& integrator, const PathContext& path,
                 ThreadScratch& scratch) const override;

 private:
  int m_glossySamples;
};

}  // namespace ct
