#pragma once

#include <algorithm>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "estimators/shadow_estimator.h"

namespace ct {

class ConeBuffer;
class ConeBvh;
class SilhouetteMesh;
struct Cone;

/// The shadow-occlusion cone tracer (paper §4, Figure 1): one cone from the shading point holding the light
/// (LightSource::boundingCone: tangent to a sphere light); the pixels outside the light's outline are covered
/// first (maskOutside), every occluder the cone BVH finds is drawn into the thread's cone buffer; the
/// solid-angle-weighted uncovered share, relative to the outline's, is the visible fraction. The light's term is the unoccluded integral times the cosine-weighted
/// uncovered share (which equals the visible fraction when the cosine is constant over the light).
/// Meshes chosen by `silhouettes` (see ConeSilhouettes) are drawn by their silhouette edges (SilhouetteMesh) with
/// the same coverage, the meshes of one surface (a file's meshes, one per material: Mesh::surface) as one; they are
/// left out of a cone BVH of the estimator's own, which holds the rest.
class ConeShadowEstimator final : public ShadowEstimator {
 public:
  ConeShadowEstimator(const SceneAccess& access, int resolution,
                      ConeSilhouettes silhouettes = ConeSilhouettes::Auto);
  ~ConeShadowEstimator() override;
  LightEstimate estimate(const ShadingPoint& sp, uint32_t lightIndex, int samples, const LightQuery& query,
                         const PathContext& path, ThreadScratch& scratch) const override;

  /// What one cone drew, for the debug view.
  struct DrawnPrimitive {
    std::string what;  ///< e.g. "objects[2] sphere", "objects[4] triangle 17"
    bool covered;      ///< it covered at least one new pixel (silhouette edges: their filled sum did)
    bool isEdge = false;  ///< a silhouette edge from a to b (world)
    Vec3 a{}, b{};
  };
  /// What one cone drew: primitives (as conePrimitives counts them), silhouette edges, fallback triangles.
  struct Counts {
    uint64_t primitives = 0, edges = 0, fallbacks = 0;
  };
  struct Result {
    double visibleFraction = 1;  ///< unblocked share of the cap's solid angle (the visibility AOV), if asked for
    bool horizonCut = false;     ///< the receiver's tangent plane cuts the cap (it was drawn over the scene)
    double visibleCosine = 0;    ///< cosine-weighted unblocked share, horizon included: scales the unoccluded term
    double highlightVisible = 1; ///< lobe-weighted unblocked share above the surface, if asked for
    bool unresolved = false;     ///< no cone holds the light from here, or its outline holds no pixel centre
  };
  /// Traces the shadow cone of `light` from sp into `buffer`; lists what it drew when `drawn` is given. Shared by
  /// estimate() and `conetrace cone-view`. A light without a bounding cone from sp.spawn gives unresolved. The buffer
  /// ends holding the scene, over the light's outline (rectangle, disc) unless the scene covered nothing and `drawn`
  /// is not given (then the outline is not drawn: the shares are 1 either way).
  Result traceInto(const ShadingPoint& sp, const LightSource& light, ConeBuffer& buffer, const LightQuery& query,
                   std::vector<DrawnPrimitive>* drawn, Counts* counts) const;

 private:
  struct ConeFacts;
  /// The light's own shares of the buffer (1 for lights whose outline is the cone's disc).
  struct Shares {
    double visible = 1, cosine = 1, lobe = 1;
  };
  /// traceInto's stage for lights with an outline (rectangle, disc): covers the buffer outside the outline, takes
  /// the outline's shares into `mask` and draws the scene again over it. Returns the result when it is known
  /// without the rest (nothing of the scene inside the outline and no horizon, or an outline too thin for the
  /// buffer), else nullopt with the buffer holding outline and scene. When the scene covered nothing, the light lies
  /// wholly above the horizon, no other light may hide it and `drawn` is not given, every share is 1 with or without
  /// the outline, so it is not drawn: a lit point costs an outlined light what it costs a sphere.
  std::optional<Result> outlineStage(const LightSource& light, const Cone& cone, ConeBuffer& buffer,
                                     const LightQuery& query, const ConeFacts& f,
                                     std::vector<DrawnPrimitive>* drawn, Shares& mask) const;
  /// Whether a light other than `light` may meet `cone` (LightSource::mayOcclude).
  bool anotherLightMayHide(const LightSource& light, const Cone& cone) const;
  /// Draws every light other than `light` into `buffer` as an occluder: lights hide one another in reflections.
  void drawOtherLights(const LightSource& light, const Cone& cone, ConeBuffer& buffer) const;
  /// Draws the scene into `buffer` (reset with `cone`): infinite planes, the cone BVH's primitives, the silhouette
  /// meshes; stops once the buffer is full.
  void drawScene(const Cone& cone, ConeBuffer& buffer, std::vector<DrawnPrimitive>* drawn, Counts* counts) const;
  /// Adds the silhouette meshes' edges and fallback triangles to `buffer` and fills them.
  void drawSilhouettes(const Cone& cone, ConeBuffer& buffer, std::vector<DrawnPrimitive>* drawn,
                       Counts* counts) const;

  SceneAccess m_access;
  int m_resolution;
  std::vector<std::unique_ptr<SilhouetteMesh>> m_silhouettes;  ///< the meshes drawn by their edges
  std::unique_ptr<ConeBvh> m_rest;  ///< the cone BVH without the silhouette meshes, when there are any
  const ConeBvh* m_bvh = nullptr;   ///< m_rest or the shared one
};

}  // namespace ct
