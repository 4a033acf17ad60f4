// Shadow estimators: how much of a light a shading point sees.
#pragma once

#include <memory>
#include <optional>

#include "materials/material.h"
#include "render/shading_point.h"

namespace ct {

class ConeBvh;

/// Everything an estimator may query; owned by the renderer, shared read-only by all threads.
struct SceneAccess {
  const Scene& scene;
  const RayAccel& rays;
  const ConeBvh* cones = nullptr;  ///< present when reflection cones are traced (cone reflections, a glossy surface)
  /// Light i of the scene as an object (the ray accelerator holds them).
  const LightSource& light(uint32_t i) const { return rays.light(i); }
  /// Calls f on every light but `light` (lights are occluders of each other's highlights), until f returns true;
  /// returns whether one did.
  template <class F>
  bool anyOtherLight(const LightSource& light, F&& f) const {
    for (uint32_t i = 0; i < scene.lights.size(); ++i)
      if (&rays.light(i) != &light && f(rays.light(i))) return true;
    return false;
  }
  /// Calls f on every light but `light`.
  template <class F>
  void forEachOtherLight(const LightSource& light, F&& f) const {
    for (uint32_t i = 0; i < scene.lights.size(); ++i)
      if (&rays.light(i) != &light) f(rays.light(i));
  }
  /// Material i of the scene as an object, and the material of a shading point (the ray accelerator holds them).
  const MaterialModel& material(uint32_t i) const { return rays.material(i); }
  const MaterialModel& material(const ShadingPoint& sp) const { return rays.material(sp.hit.material); }
  /// The scene's objects as shapes (the ray accelerator holds them), in makeShapes order.
  const ShapeList& shapes() const { return rays.shapes(); }
  const Shape& shape(uint32_t i) const { return rays.shape(i); }
  const std::vector<uint32_t>& unboundedShapes() const { return rays.unboundedShapes(); }
};

/// The Phong lobe of a highlight: unit axis (the mirror direction) and exponent.
struct HighlightLobe {
  Vec3 axis;
  double exponent = 1;
};

/// What an estimate is asked for besides the cosine integral.
struct LightQuery {
  bool visibility = false;                 ///< the unweighted visible share (the visibility AOV)
  std::optional<HighlightLobe> highlight;  ///< the visible share weighted by this lobe
};

/// Result for one area light at one shading point.
struct LightEstimate {
  /// Estimate of the integral over the light's directions of V(w) weight(w) max(0, ns.w) dw, in steradians (see
  /// LightSource::unoccludedCosine). Multiply by radiance() * kd / pi for the light's reflected radiance.
  double cosIntegral = 0;
  /// Fraction of the light's solid angle not blocked (unweighted), in [0, 1]; filled when LightQuery::visibility
  /// asks for it.
  double visibleFraction = 1;
  /// Share of the highlight lobe's weight over the light's directions above the geometric surface that is not
  /// blocked, in [0, 1]: what scales the lobe's exact mass over the light. Filled when LightQuery::highlight asks.
  double highlightVisible = 1;
};

class ShadowEstimator {
 public:
  virtual ~ShadowEstimator() = default;
  /// Estimate for area light `lightIndex` (not a delta light) seen from sp. `samples` is the ray budget (the scene's
  /// shadow_samples at the primary hit, 1 at deeper hits; ignored by hard and cone shadows). The visible shares are
  /// only required to be filled where `query` asks for them.
  virtual LightEstimate estimate(const ShadingPoint& sp, uint32_t lightIndex, int samples, const LightQuery& query,
                                 const PathContext& path, ThreadScratch& scratch) const = 0;
};

/// Name -> constructor table of the shadow modes; `resolution` is the cone buffer's N and `silhouettes` how it
/// draws meshes (cone mode only).
std::unique_ptr<ShadowEstimator> makeShadowEstimator(ShadowMode mode, const SceneAccess& access, int resolution,
                                                     ConeSilhouettes silhouettes = ConeSilhouettes::Auto);

/// Whether another of the scene's lights than `light` meets the ray within its range: lights hide one another in
/// reflections (a highlight's visible share), never in shadows.
bool hiddenByAnotherLight(const SceneAccess& access, const LightSource& light, const Ray& ray);

/// Distributed-ray estimate of `light` from sp with n >= 1 stratified samples from `seed`: (1/n) sum of
/// V(w_i) weight(w_i) max(0, ns.w_i) / pdf(w_i); the visible shares as ratios of the samples' sums (solid angle
/// 1 / pdf, and for `highlight` lobe(w_i) / pdf above the geometric surface): consistent as n grows, and at n = 1
/// (reflected points) the unweighted share, V of the one sample. (The unbiased estimate, the mean of V lobe / pdf
/// over the exact mass, was measured: a uniform sample of a cap much wider than the lobe makes fireflies, and the
/// blurred error of a glossy sphere seen in a glossy sphere tripled.) The rays mode, and the cone mode's fallback
/// for lights no single cone holds.
LightEstimate rayLightEstimate(const ShadingPoint& sp, const SceneAccess& access, const LightSource& light, int n,
                               uint64_t seed, const std::optional<HighlightLobe>& highlight, ThreadScratch& scratch);

}  // namespace ct
