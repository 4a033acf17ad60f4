#pragma once

#include <algorithm>
#include <string>
#include <vector>

#include "estimators/shadow_estimator.h"

namespace ct {

class ConeBuffer;
struct Cone;

/// The shadow-occlusion cone tracer (paper §4, Figure 1): one cone from the shading point tangent to the sphere
/// light; every occluder the cone BVH finds is drawn into the thread's cone buffer; the solid-angle-weighted
/// uncovered share is the visible fraction. The light's term is the unoccluded integral times that fraction.
class ConeShadowEstimator final : public ShadowEstimator {
 public:
  ConeShadowEstimator(const SceneAccess& access, int resolution);
  LightEstimate estimate(const ShadingPoint& sp, uint32_t lightIndex, int samples, const PathContext& path,
                         ThreadScratch& scratch) const override;

  /// What one cone drew, for the debug view.
  struct DrawnPrimitive {
    std::string what;  ///< e.g. "objects[2] sphere", "objects[4] triangle 17"
    bool covered;      ///< it covered at least one new pixel
  };
  struct Result {
    double visibleFraction = 0;      ///< unblocked share of the whole cap (solid angle): the visibility AOV
    double horizonFraction = 0;      ///< share of the cap below the receiver's tangent plane
    double visibleAboveHorizon = 0;  ///< unblocked share of the part of the cap above the horizon
  };
  /// Traces the shadow cone of `light` from sp into `buffer` (`horizon` is scratch of the same size); lists what it
  /// drew when `drawn` is given. Shared by estimate() and `conetrace cone-view`.
  Result traceInto(const ShadingPoint& sp, const Light& light, ConeBuffer& buffer, ConeBuffer& horizon,
                   std::vector<DrawnPrimitive>* drawn, uint64_t* primitivesDrawn) const;

 private:
  SceneAccess m_access;
  int m_resolution;
};

}  // namespace ct
