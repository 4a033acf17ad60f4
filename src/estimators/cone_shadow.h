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
    double visibleFraction = 0;  ///< uncovered share of the whole cap (solid angle), the receiver's horizon included
    double horizonFraction = 0;  ///< share of the cap below the receiver's tangent plane
    /// Visible share of the part of the cap above the horizon (0 when the cap is wholly below).
    double visibleAboveHorizon() const {
      return horizonFraction < 1 ? std::min(1.0, visibleFraction / (1.0 - horizonFraction)) : 0.0;
    }
  };
  /// Traces the shadow cone of light `lightIndex` from sp into `buffer` (already sized); lists what it drew when
  /// `drawn` is given. Shared by estimate() and `conetrace cone-view`.
  Result traceInto(const ShadingPoint& sp, const Light& light, ConeBuffer& buffer,
                   std::vector<DrawnPrimitive>* drawn, uint64_t* primitivesDrawn) const;

 private:
  SceneAccess m_access;
  int m_resolution;
};

}  // namespace ct
