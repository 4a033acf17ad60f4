// What estimators know about a surface point being shaded.
#pragma once

#include "accel/ray_accel.h"
#include "core/sampler.h"
#include "render/stats.h"
#include "scene/scene.h"

namespace ct {

struct ShadingPoint {
  Vec3 p;      ///< position on the surface
  Vec3 ng;     ///< unit geometric normal, flipped to the side of wo
  Vec3 ns;     ///< unit shading normal, flipped to face wo
  Vec3 wo;     ///< unit direction towards the viewer (the reverse of the incoming ray)
  Vec3 spawn;  ///< origin for secondary rays and cones: p pushed off the surface on the side of wo
  SurfaceHit hit;  ///< which shape was hit (shape, geom, prim) and its material (SceneAccess::material(sp))
  float footprint = 0;  ///< width of the cone or ray footprint that found the point, across wo; 0 = a point sample
};

/// Builds the shading point for a hit seen along direction `dir` (from the viewer towards the hit) by a cone or
/// ray footprint `footprint` wide there.
inline ShadingPoint makeShadingPoint(const SurfaceHit& hit, const Vec3& dir, float footprint = 0) {
  ShadingPoint sp;
  sp.p = hit.p;
  sp.wo = -dir;
  sp.ng = dot(hit.ng, sp.wo) < 0 ? -hit.ng : hit.ng;
  sp.ns = dot(hit.ns, sp.wo) < 0 ? -hit.ns : hit.ns;
  sp.spawn = offsetRayOrigin(hit.p, sp.ng);
  sp.hit = hit;
  sp.footprint = footprint;
  return sp;
}

class ConeBuffer;
struct ReflectionConeScratch;

/// Per-thread mutable state: counters and scratch memory, so the hot path allocates nothing.
struct ThreadScratch {
  RenderCounters counters;
  std::vector<Vec2> points;      ///< shadow sample points, grown once to the largest count needed
  std::vector<Vec2> lobePoints;  ///< glossy sample points of the first bounce
  std::vector<Vec2> pixelPoints; ///< pixel sample positions
  /// Light samples and shadow rays are taken in batches of this many (rayLightEstimate, the glossy light strategy);
  /// the two arrays hold one batch, allocated once rather than constructed on the stack per call.
  static constexpr int kLightBatch = 64;
  std::vector<LightSample> lightSamples;
  std::vector<Ray> shadowRays;
  std::unique_ptr<ConeBuffer> shadowBuffer;           ///< set up by the cone shadow estimator (primary hits)
  std::unique_ptr<ConeBuffer> reflectedShadowBuffer;  ///< the same for points seen in reflections
  /// Reflection cone buffers, one per path depth (a cone at depth d only nests cones at depths > d).
  std::vector<std::unique_ptr<ReflectionConeScratch>> reflectionLevels;
  ThreadScratch();
  ~ThreadScratch();
  ThreadScratch(ThreadScratch&&) noexcept;
};

/// Where in the path tree a shading point lies: decorrelates the random streams of every bounce and glossy sample.
struct PathContext {
  const Sampler* sampler = nullptr;
  uint64_t key = 0;  ///< 0 for the primary hit; a hash of the parent's key and the branch otherwise
  int depth = 0;     ///< specular bounces taken so far
  /// Upper bound on the share of the pixel this path's radiance carries: the product of the specular reflectances
  /// (largest channel) and reflection-cone weights along it. Cone reflections hand paths below a threshold to rays.
  double weight = 1;
  /// Paths of the pixel that sample this point's glossy lobe side by side (the pixel's samples, times the count of
  /// every glossy ray branching on the way; 64 bits hold 65536 samples times 65536 rays): a lobe ray's texture
  /// footprint is its share of the lobe among them.
  int64_t lobePaths = 1;
  bool primary() const { return depth == 0; }
  PathContext child(uint64_t branch, double share = 1) const {
    return {sampler, hashWords(key, branch + 1), depth + 1, weight * share, lobePaths};
  }
  /// The path of one of `rays` rays sampling a lobe side by side (lobePaths becomes `rays`).
  PathContext lobeRayChild(uint64_t branch, double share, int64_t rays) const {
    PathContext c = child(branch, share);
    c.lobePaths = rays;
    return c;
  }
};

}  // namespace ct
