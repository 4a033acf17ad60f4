#include "render/integrator.h"

namespace ct {

Integrator::Integrator(const SceneAccess& access, const RenderSettings& settings)
    : m_access(access),
      m_settings(settings),
      m_shadows(makeShadowEstimator(settings.shadows, access, settings.coneBuffer, settings.coneSilhouettes)),
      m_reflections(makeReflectionEstimator(settings.reflections, access, settings)) {
  if (!access.scene.textures.empty()) m_textures = std::make_unique<TextureLookup>(access.scene.textures);
}

Integrator::~Integrator() = default;

Color Integrator::radiance(const Ray& ray, const PathContext& path, ThreadScratch& scratch,
                           double* visibility) const {
  SurfaceHit hit;
  const bool found = m_access.rays.intersect(ray, hit);
  return radianceOfHit(ray.dir, found ? &hit : nullptr, path, scratch, visibility, found ? ray.widthAt(hit.t) : 0);
}

Color Integrator::radianceOfHit(const Vec3& dir, const SurfaceHit* found, const PathContext& path,
                                ThreadScratch& scratch, double* visibility, float footprint) const {
  if (!found) {
    if (visibility) *visibility = 0;
    return m_access.scene.background;
  }
  const SurfaceHit& hit = *found;
  if (hit.light) {
    if (visibility) *visibility = 1;
    return m_access.light(hit.geom).emittedTowards(hit.p - dir * hit.t);
  }
  return shade(makeShadingPoint(hit, dir, footprint), path, scratch, visibility);
}

Color Integrator::shade(const ShadingPoint& sp, const PathContext& path, ThreadScratch& scratch,
                        double* visibility, const SpecularPreset* preset) const {
  const Scene& scene = m_access.scene;
  const MaterialModel& mat = m_access.material(sp);
  const Color kd = mat.diffuseReflectance(sp, m_textures.get());
  const Color ks = mat.specularReflectance();
  const bool specular = !ks.isBlack();
  Color L = mat.emission() + kd * scene.ambient;

  // L_direct. With kd = 0 it is 0 and no shadow work is done, unless the visibility AOV asks for light 0 or the
  // lights' highlights are asked for.
  const bool diffuse = !kd.isBlack();
  const bool reflects = specular && path.depth < m_settings.maxDepth;
  // The lights' highlights are the lobe over each light, exact, times the share of it the shadow estimate finds
  // visible: from the preset's masses, or at sp itself where the reflection estimator leaves them out.
  const bool ownHighlights = reflects && !preset && m_reflections->leavesHighlights(sp, path);
  const bool highlights = reflects && (preset || ownHighlights);
  const HighlightLobe lobe{ownHighlights ? mirrorDirection(sp) : Vec3{}, mat.specularLobe().exponent};
  Color highlight;
  for (uint32_t i = 0; i < scene.lights.size(); ++i) {
    const bool wantVisibility = visibility && i == 0;
    const LightSource& light = m_access.light(i);
    const double lobeMass = !highlights ? 0.0
                            : preset    ? preset->lightMass[i]
                                        : light.lobeMass(sp.p, lobe.axis, sp.ng, lobe.exponent);
    if (!diffuse && !wantVisibility && !(lobeMass > 0)) continue;
    if (light.isDelta()) {
      // Geometry from the surface point itself; only the occlusion ray starts from the offset origin.
      const std::optional<LightSample> s = light.towardsCentre(sp.p);
      if (!s) continue;
      const float cosTheta = dot(sp.ns, s->dir);
      if ((cosTheta <= 0 || !(s->weight > 0)) && !wantVisibility) continue;
      const std::optional<LightSample> ray = light.towardsCentre(sp.spawn);
      if (!ray) continue;
      ++scratch.counters.shadowRays;
      const bool blocked = m_access.rays.occluded(Ray{sp.spawn, ray->dir, 0.0f, ray->distance});
      if (wantVisibility) *visibility = blocked ? 0.0 : 1.0;
      if (!blocked && cosTheta > 0) L += kd * light.radiance() * float(kInvPi * cosTheta * s->weight);
      continue;
    }
    // Area light: skip the estimator where the whole light is below the horizon (the term is exactly 0).
    if (!wantVisibility && !(lobeMass > 0) && light.unoccludedCosine(sp.p, sp.ns) <= 0) continue;
    const int samples = path.primary() ? m_settings.shadowSamples : 1;
    LightQuery query;
    query.visibility = wantVisibility;
    if (lobeMass > 0) query.highlight = preset ? preset->lightLobe[i] : lobe;
    const LightEstimate e = m_shadows->estimate(sp, i, samples, query, path, scratch);
    if (wantVisibility) *visibility = e.visibleFraction;
    const Color radiance = light.radiance();
    if (diffuse) L += kd * radiance * static_cast<float>(kInvPi * e.cosIntegral);
    if (lobeMass > 0) highlight += radiance * static_cast<float>(lobeMass * e.highlightVisible);
  }

  // L_spec, at most max_depth specular bounces.
  if (reflects) L += ks * (highlight + (preset ? preset->incoming : m_reflections->incoming(sp, *this, path, scratch)));
  return L;
}

}  // namespace ct
