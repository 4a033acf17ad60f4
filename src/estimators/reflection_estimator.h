// Reflection estimators: the radiance the specular lobe gathers towards the viewer (before the specular colour).
#pragma once

#include <cmath>
#include <cstdint>
#include <memory>

#include "estimators/shadow_estimator.h"

namespace ct {

class Integrator;

class ReflectionEstimator {
 public:
  virtual ~ReflectionEstimator() = default;
  /// Expected incoming radiance over the material's specular lobe at sp (the scene format's E[L_in(w)]):
  /// directions w from the lobe's density (MaterialModel::specularLobe: the normalized Phong lobe about the mirror
  /// direction, or the mirror direction itself); directions below the geometric surface bring 0. The caller
  /// multiplies by ks and checks max_depth.
  virtual Color incoming(const ShadingPoint& sp, const Integrator& integrator, const PathContext& path,
                         ThreadScratch& scratch) const = 0;
  /// Whether incoming(sp, path) leaves out the radiance arriving directly from the area lights, for the caller to
  /// add as each light's highlight: the lobe's exact mass over the light times the visible share its shadow
  /// estimate measured (Integrator::shade).
  virtual bool leavesHighlights(const ShadingPoint& /*sp*/, const PathContext& /*path*/) const { return false; }
};

/// Name -> constructor table of the reflection modes.
std::unique_ptr<ReflectionEstimator> makeReflectionEstimator(ReflectionMode mode, const SceneAccess& access,
                                                             const RenderSettings& settings);

/// The texture footprint spread of one of `rays` rays that sample a Phong lobe of exponent e side by side (the
/// glossy rays and cone reflections' tail rays): its share of the lobe's solid angle 2 pi / (e + 1), one over the
/// lobe's peak density. As the rays grow (PathContext::lobePaths) the filtering vanishes.
inline float lobeRaySpread(float exponent, int64_t rays) {
  return std::sqrt(kTwoPi / ((exponent + 1) * float(rays)));
}

/// Radiance along the exact mirror direction (0 when it points below the geometric surface). Used by the mirror
/// mode, and by every mode for mirror materials. `share`: the factor of the reflected path's weight
/// (PathContext::weight), the surface's largest specular reflectance.
Color mirrorIncoming(const ShadingPoint& sp, const Integrator& integrator, const PathContext& path,
                     ThreadScratch& scratch, double share = 1);

}  // namespace ct
