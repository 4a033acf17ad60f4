// The shading model of the scene format, with pluggable shadow and reflection estimators (DESIGN.md's Figure 2).
#pragma once

#include <memory>

#include "materials/texture.h"

#include "estimators/reflection_estimator.h"
#include "estimators/shadow_estimator.h"

namespace ct {

/// A specular term given from outside (the reflection cone tracer's secondary cones, paper §5.1): the incoming
/// radiance without the sphere lights, and per light the normalized Phong lobe's mass over its cap (above the
/// surface), averaged over the surface the shade point stands for.
struct SpecularPreset {
  Color incoming;
  const double* lightMass = nullptr;  ///< one per light of the scene (0 for point lights)
  const HighlightLobe* lightLobe = nullptr;  ///< one per light: the lobe its highlight's visibility is weighed with
};

class Integrator {
 public:
  Integrator(const SceneAccess& access, const RenderSettings& settings);
  ~Integrator();

  /// Radiance arriving at ray.origin from direction ray.dir: L_e on a light, the background on a miss, else the
  /// shaded hit (L = kd*ambient + L_direct + L_spec). `visibility`, when given, receives the visible fraction of
  /// light 0 at the hit (0 on a miss, 1 on an emitter).
  Color radiance(const Ray& ray, const PathContext& path, ThreadScratch& scratch, double* visibility = nullptr) const;
  /// radiance() for a ray already traced along `dir`: `hit` is its first hit, or null for a miss; `footprint` is
  /// the ray's footprint width at the hit (Ray::widthAt), which filters the textures there.
  Color radianceOfHit(const Vec3& dir, const SurfaceHit* hit, const PathContext& path, ThreadScratch& scratch,
                      double* visibility = nullptr, float footprint = 0) const;

  /// L at a surface point (not on a light). `preset`, when given, replaces the reflection estimator's incoming
  /// radiance of the specular term: preset->incoming plus, per area light, L_e times preset->lightMass times the
  /// light's visible share weighted by preset->lightLobe, from the scene's shadow mode (an analytic light times a
  /// visibility ratio, as Heitz, Hill & McGuire 2018). Without a preset, where the reflection estimator leaves the
  /// lights out (leavesHighlights), the same with the lobe's mass and lobe at sp. The max_depth check still applies.
  Color shade(const ShadingPoint& sp, const PathContext& path, ThreadScratch& scratch,
              double* visibility = nullptr, const SpecularPreset* preset = nullptr) const;

 private:

  SceneAccess m_access;
  RenderSettings m_settings;
  std::unique_ptr<ShadowEstimator> m_shadows;
  std::unique_ptr<ReflectionEstimator> m_reflections;
  std::unique_ptr<TextureLookup> m_textures;  ///< null for a scene without textures
};

}  // namespace ct
