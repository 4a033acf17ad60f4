// The light interface: what every shadow and reflection mode asks of a light, after pbrt-v4's Light
// (SampleLi / PDF_Li). One class per light type, one file each; the scene's Light structs are the plain data they
// are made from (makeLights).
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "cone/cone.h"
#include "core/color.h"
#include "core/math.h"
#include "scene/scene.h"

namespace ct {

class ConeBuffer;
class SurfaceBuffer;
struct SurfaceItem;
struct Ray;

/// One direction from a point towards a light.
struct LightSample {
  Vec3 dir;               ///< unit, from the point towards the light
  float distance = 0;     ///< to the emitter along dir (INFINITY for the sun): shadow rays end there
  double pdf = 1;         ///< solid-angle density of dir (per steradian); 1 for delta lights (one direction)
  double weight = 1;      ///< L(dir) / radiance(); for delta lights the falloff over distance^2 (1/m^2)
  /// The entry of a batch (LightSource::sampleBatch) where p sees no direction: pdf 0.
  static LightSample none() { return {Vec3(), 0.0f, 0.0, 0.0}; }
};

/// A light as the estimators see it. Every term is radiance() times a scalar integral in which the light's own
/// radiance pattern is divided by radiance(), so a light's colour appears once.
class LightSource {
 public:
  virtual ~LightSource() = default;

  /// The colour every term scales: emitted radiance (sphere, quad, disk, sun: W m^-2 sr^-1) or intensity (point,
  /// spot: W sr^-1).
  virtual Color radiance() const = 0;
  /// What camera and reflection rays from p see where they meet the emitter: radiance() times the light's pattern
  /// towards p (a spot's falloff; 1 for the others).
  virtual Color emittedTowards(const Vec3& /*p*/) const { return radiance(); }
  /// True for lights of a single direction per point (point, spot without radius): one shadow ray, no area for
  /// cones or reflections.
  virtual bool isDelta() const { return false; }
  /// True when p lies inside the emitter: every direction of the hemisphere sees it, nothing can be in between.
  virtual bool contains(const Vec3& /*p*/) const { return false; }
  /// Cone from p holding every direction towards the emitter and ending where the shadow rays end (a sphere's
  /// tangent-circle plane, a planar light's own plane: Cone::farNormal); none for delta
  /// lights, for p inside, behind or in the plane of the emitter, or when it spans too wide an angle for one cone.
  virtual std::optional<Cone> boundingCone(const Vec3& p) const = 0;
  /// Exact integral over the light's directions of weight(w) max(0, n.w) dw (sr; for delta lights weight times
  /// the cosine), clipped by the horizon of unit normal n.
  virtual double unoccludedCosine(const Vec3& p, const Vec3& n) const = 0;
  /// A direction towards the light from u in [0, 1)^2, with its solid-angle pdf; none when p sees none.
  virtual std::optional<LightSample> sample(const Vec3& p, Vec2 u) const = 0;
  /// sample() at n points u from one p, into out[0, n), with pdf 0 where sample() gives none. Lights override it
  /// to set up once per batch what depends only on p (a sphere's cap and its frame); the samples equal sample()'s.
  virtual void sampleBatch(const Vec3& p, const Vec2* u, int n, LightSample* out) const {
    for (int i = 0; i < n; ++i) {
      const std::optional<LightSample> s = sample(p, u[i]);
      out[i] = s ? *s : LightSample::none();
    }
  }
  /// Solid-angle pdf with which sample() gives unit direction w from p (0 outside the light).
  virtual double pdf(const Vec3& p, const Vec3& w) const = 0;
  /// The one ray of hard shadows: towards the light's centre; none when p sees nothing of the light.
  virtual std::optional<LightSample> towardsCentre(const Vec3& p) const = 0;
  /// Distance along the ray (unit dir) to the emitter's emitting side within (tMin, tMax], or -1. Camera and
  /// reflection rays see lights; shadow rays never meet them. INFINITY for the sun.
  virtual double intersect(const Ray& /*ray*/) const { return -1; }
  /// Covers the pixels of `buffer` (reset with boundingCone) outside the light's outline, so the uncovered pixels
  /// are the light's (the shadow mask). False when the outline is the cone's disc itself (sphere, sun).
  virtual bool maskOutside(ConeBuffer& /*buffer*/) const { return false; }
  /// True when maskOutside draws an outline (rectangle, disc): known before any buffer is drawn.
  virtual bool hasOutline() const { return false; }
  /// Draws the emitter into a reflection colour buffer reset with `cone` (after every surface).
  virtual void drawEmitter(const Cone& /*cone*/, SurfaceBuffer& /*buffer*/, const SurfaceItem& /*item*/) const {}
  /// Draws the emitter's emitting side, as seen from the cone's apex, into another light's shadow cone buffer:
  /// lights hide one another in reflections (a highlight's visible share; intersect sees them), never in shadows.
  /// The buffer's depth range clips what lies beyond that light.
  virtual void drawOccluder(const Cone& /*cone*/, ConeBuffer& /*buffer*/) const {}
  /// False when drawOccluder with `cone` can draw nothing (a cheap test: it may say true in vain).
  virtual bool mayOcclude(const Cone& /*cone*/) const { return false; }
  /// Mass of the normalized Phong lobe of exponent e about unit mirror direction r at p, above unit geometric
  /// normal ng, over the light's directions (weighted as unoccludedCosine weighs them); 0 for delta lights.
  virtual double lobeMass(const Vec3& /*p*/, const Vec3& /*r*/, const Vec3& /*ng*/, double /*e*/) const { return 0; }
};

using LightList = std::vector<std::unique_ptr<LightSource>>;

/// The name -> constructor table: the light object of one scene light.
std::unique_ptr<LightSource> makeLight(const Light& light);
/// The scene's lights as objects, in scene order (index i is scene.lights[i]).
LightList makeLights(const Scene& scene);

/// The constructors makeLight dispatches to, one per file.
std::unique_ptr<LightSource> makePointLight(const Light& light);
std::unique_ptr<LightSource> makeSphereLight(const Light& light);
std::unique_ptr<LightSource> makeSunLight(const Light& light);
std::unique_ptr<LightSource> makeQuadLight(const Light& light);
std::unique_ptr<LightSource> makeDiskLight(const Light& light);
std::unique_ptr<LightSource> makeSpotLight(const Light& light);

/// Widest half-angle of a light's bounding cone (radians, 75 degrees): beyond it one cone's-eye view of the light
/// would be too distorted (or impossible past 90), and the cone mode traces distributed rays instead.
inline constexpr double kMaxLightConeHalfAngle = 75.0 * kPiD / 180.0;

/// Cone from p holding the convex planar polygon `corners` (count <= 8) that p sees from its front: the axis the
/// mean of the corner directions, the half-angle the largest angle to a corner (a cone holding a convex polygon's
/// corners holds the polygon), bounded by the polygon's plane (Cone::farNormal) and the farthest corner's depth. None
/// beyond kMaxLightConeHalfAngle.
std::optional<Cone> cornerCone(const Vec3d& p, const Vec3d* corners, int count);
/// LightSource::maskOutside for a convex polygon light: per row of the buffer, the span between the crossings
/// of the projected edges (the polygon lies in front of the cone's apex, inside the cone).
bool maskOutsidePolygon(ConeBuffer& buffer, const Vec3d* corners, int count);

/// Distance along unit d from o to the plane through `point` with unit `normal`, reached from the plane's front side
/// (the side `normal` points to) within (tMin, tMax]; -1 otherwise. One-sided area lights test their outline there.
double frontPlaneDistance(const Vec3d& o, const Vec3d& d, const Vec3d& point, const Vec3d& normal, double tMin,
                          double tMax);

/// True when the lobe of exponent e about unit r provably carries less than `tolerance` times the largest mass a
/// cone of half-angle a (given by sin a) can receive (1 - cos^(e+1) a, centred on r) within that cone about unit
/// `axis`: a bound on that mass (the peak density at the cone's nearest angle gap to r times its solid angle, or
/// the lobe beyond gap times the cone's share of azimuths about r) is below tolerance y / (1 + y) <= tolerance (1 -
/// cos^(e+1) a), y = (e+1)(1 - cos a). The default stays below the planar lights' own error (1e-6 of the mass).
bool lobeNegligible(const Vec3& r, double e, const Vec3& axis, double sinA, double tolerance = 1e-6);
/// Mass of the normalized Phong lobe of exponent e about unit r, above unit ng, over the cap of half-angle a (given
/// by sin a) about direction `toCap` (any length > 0): phongLobeOverCapGauss; 0 without evaluating it where
/// lobeNegligible at 1e-5, below the rule's own error.
double lobeOverCap(const Vec3& r, const Vec3& ng, double e, const Vec3& toCap, double sinA);

}  // namespace ct
