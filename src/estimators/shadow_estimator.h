// Shadow estimators: how much of a sphere light a shading point sees.
#pragma once

#include <memory>

#include "render/shading_point.h"

namespace ct {

class ConeBvh;

/// Everything an estimator may query; owned by the renderer, shared read-only by all threads.
struct SceneAccess {
  const Scene& scene;
  const RayAccel& rays;
  const ConeBvh* cones = nullptr;  ///< present when a cone mode is used
};

/// Result for one sphere light at one shading point.
struct LightEstimate {
  /// Estimate of the integral over the light's cap of V(w) * max(0, ns.w) dw, in steradians. Multiply by
  /// L_e * kd / pi for the light's reflected radiance.
  double cosIntegral = 0;
  /// Fraction of the cap's solid angle not blocked (unweighted), in [0, 1].
  double visibleFraction = 1;
};

class ShadowEstimator {
 public:
  virtual ~ShadowEstimator() = default;
  /// Estimate for sphere light `lightIndex` seen from sp. `samples` is the ray budget (the scene's
  /// shadow_samples at the primary hit, 1 at deeper hits; ignored by hard and cone shadows). visibleFraction is
  /// only required to be filled when `wantVisibility` (the visibility AOV) asks for it.
  virtual LightEstimate estimate(const ShadingPoint& sp, uint32_t lightIndex, int samples, bool wantVisibility,
                                 const PathContext& path, ThreadScratch& scratch) const = 0;
};

/// Name -> constructor table of the shadow modes; `resolution` is the cone buffer's N and `silhouettes` how it
/// draws meshes (cone mode only).
std::unique_ptr<ShadowEstimator> makeShadowEstimator(ShadowMode mode, const SceneAccess& access, int resolution,
                                                     ConeSilhouettes silhouettes = ConeSilhouettes::Auto);

/// Unoccluded integral of max(0, n.w) over the cap of a sphere light, exact also where the horizon cuts the cap.
double unoccludedCosineIntegral(const Vec3& p, const Vec3& n, const Light& light);

}  // namespace ct
