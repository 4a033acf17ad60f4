#include "estimators/cone_shadow.h"

#include <fmt/core.h>

#include <algorithm>
#include <stdexcept>

#include "accel/cone_bvh.h"
#include "accel/silhouette.h"
#include "cone/cone_buffer.h"
#include "scene/mesh_topology.h"
#include "shapes/primitive_draw.h"
#include "shapes/shape.h"

namespace ct {

ConeShadowEstimator::ConeShadowEstimator(const SceneAccess& access, int resolution, ConeSilhouettes silhouettes)
    : m_access(access), m_resolution(resolution), m_bvh(access.cones) {
  const Scene& scene = access.scene;
  std::vector<bool> skip(scene.meshes.size(), false);
  for (const std::vector<size_t>& parts : meshSurfaces(scene)) {
    size_t triangles = 0;
    for (const size_t m : parts) triangles += scene.meshes[m].triangles.size();
    const bool use = silhouettes == ConeSilhouettes::On ||
                     (silhouettes == ConeSilhouettes::Auto && triangles >= kSilhouetteAutoTriangles);
    if (!use || triangles == 0) continue;
    // The mesh shapes' own topology (their surface's, for several meshes): its edges are built once, whether cone
    // BVHs or the silhouettes ask first, and both cull by the same closedness.
    const MeshTopology* topology = access.shapes()[shapeIndexOfMesh(parts[0])]->meshTopology();
    const bool shared =
        topology && topology->mesh().triangles.size() == triangles &&
        (parts.size() > 1 || &topology->mesh() == &scene.meshes[parts[0]]) &&
        std::all_of(parts.begin(), parts.end(),
                    [&](size_t m) { return access.shapes()[shapeIndexOfMesh(m)]->meshTopology() == topology; });
    if (!shared) throw std::logic_error("ConeShadowEstimator: the shapes of a surface do not share its topology");
    m_silhouettes.push_back(std::make_unique<SilhouetteMesh>(*topology));
    for (const size_t m : parts) skip[m] = true;
  }
  // The shared cone BVH serves when no mesh is drawn by silhouettes; otherwise (or when there is none: the renderer
  // builds it only for glossy reflection cones) one over the scene's shapes less the silhouette meshes.
  if (m_silhouettes.empty() && m_bvh) return;
  m_rest = std::make_unique<ConeBvh>(access.shapes(), ConeBvhOptions{}, shapesOfMeshes(scene, skip));
  m_bvh = m_rest.get();
}

ConeShadowEstimator::~ConeShadowEstimator() = default;

void ConeShadowEstimator::drawSilhouettes(const Cone& cone, ConeBuffer& buffer, std::vector<DrawnPrimitive>* drawn,
                                          Counts* counts) const {
  SilhouetteMesh::Counts c;
  std::vector<size_t> edgeEntries;  // the entries of `drawn` that are edges
  for (const auto& silhouette : m_silhouettes) {
    const SilhouetteMesh* sil = silhouette.get();
    const Mesh& mesh = sil->mesh();
    std::function<void(uint32_t)> onEdge, onFallback;
    if (drawn) {
      onEdge = [&](uint32_t e) {
        const MeshEdges::Edge& ed = sil->edges().edges[e];
        edgeEntries.push_back(drawn->size());
        drawn->push_back({fmt::format("objects[{}] {} silhouette edge {}-{}", mesh.objectIndex, mesh.source, ed.a, ed.b),
                          false, true, mesh.positions[ed.a], mesh.positions[ed.b]});
      };
      onFallback = [&](uint32_t t) {
        drawn->push_back({fmt::format("objects[{}] {} triangle {} (fallback: cut by the near or far plane)",
                                      mesh.objectIndex, mesh.source, t),
                          true});
      };
    }
    sil->draw(buffer, cone.origin, c, false, onEdge, onFallback);
  }
  const bool filled = buffer.fillEdges();
  for (const size_t k : edgeEntries) (*drawn)[k].covered = filled;  // known only for the edges' sum
  if (counts) {
    counts->edges += c.edges;
    counts->fallbacks += c.fallbacks;
    counts->primitives += c.fallbacks;
  }
}

namespace {

/// a / b clamped to [0, 1]: a share of the buffer relative to the light's own (masked) share of it.
double shareOf(double a, double b) { return b > 0 ? std::clamp(a / b, 0.0, 1.0) : 0.0; }

}  // namespace

void ConeShadowEstimator::drawScene(const Cone& cone, ConeBuffer& buffer, std::vector<DrawnPrimitive>* drawn,
                                    Counts* counts) const {
  // Unbounded shapes (infinite planes) lie beside the BVH (§3.3): each is a half-plane in the cone's-eye view.
  const ShapeList& shapes = m_access.shapes();
  for (const uint32_t k : m_access.unboundedShapes()) {
    const Shape* shape = shapes[k].get();
    const std::optional<bool> covered = shape->drawShadow(0, cone, buffer);
    if (!covered) continue;
    if (counts) ++counts->primitives;
    if (drawn) drawn->push_back({shape->describe(0), *covered});
    if (buffer.isFull()) break;
  }
  if (!buffer.isFull()) {
    m_bvh->query(cone, [&](const ConePrimitive& p) {
      const std::optional<bool> covered = drawPrimitiveShadow(p, shapes, cone, buffer);
      if (!covered) return true;
      if (drawn) drawn->push_back({shapes[p.object]->describe(p.prim), *covered});
      if (counts) ++counts->primitives;
      return !buffer.isFull();  // a full buffer cannot change any more: stop the walk
    });
  }
  if (!m_silhouettes.empty() && !buffer.isFull()) drawSilhouettes(cone, buffer, drawn, counts);
}

bool ConeShadowEstimator::anotherLightMayHide(const LightSource& light, const Cone& cone) const {
  return m_access.anyOtherLight(light, [&](const LightSource& other) { return other.mayOcclude(cone); });
}

void ConeShadowEstimator::drawOtherLights(const LightSource& light, const Cone& cone, ConeBuffer& buffer) const {
  m_access.forEachOtherLight(light, [&](const LightSource& other) { other.drawOccluder(cone, buffer); });
}

/// What traceInto's stages need to know of one cone: the receiver's normals and the highlight's lobe axis in the
/// cone's frame, where its tangent plane lies against the cone, and whether other lights may hide this one.
struct ConeShadowEstimator::ConeFacts {
  Vec3d nLocal, ngLocal, lobeLocal;
  float cosToAxis = 0, sinA = 0;
  bool horizonCuts = false, othersMayHide = false;
  /// The highlight's lobe-weighted visible share of the buffer as it is (query.highlight set).
  double lobeShare(const ConeBuffer& buffer, const LightQuery& query) const {
    return buffer.visibleLobeFraction(lobeLocal, query.highlight->exponent, ngLocal);
  }
};

std::optional<ConeShadowEstimator::Result> ConeShadowEstimator::outlineStage(
    const LightSource& light, const Cone& cone, ConeBuffer& buffer, const LightQuery& query, const ConeFacts& f,
    std::vector<DrawnPrimitive>* drawn, Shares& mask) const {
  Result result;
  // (`drawn` asks for the picture too, outline included.)
  const bool sceneMissesLight = buffer.isEmpty() && !f.horizonCuts && f.cosToAxis > -f.sinA && !drawn;
  if (sceneMissesLight && !f.othersMayHide) {
    result.visibleCosine = 1;
    return result;
  }
  // The outline first, then the scene again over it: coverage is a union (the same bits as the other order), and
  // the outline's own shares come free.
  buffer.reset(cone);
  light.maskOutside(buffer);
  if (buffer.isFull()) {
    // An outline too thin for the buffer: rays, unless nothing of the scene is in the cone (the shares are 1
    // then; the lights in front go unseen by the highlight, which no pixel could show).
    if (sceneMissesLight) result.visibleCosine = 1;
    else result.unresolved = true;
    return result;
  }
  if (query.visibility) mask.visible = buffer.visibleFraction();
  if (query.highlight) mask.lobe = f.lobeShare(buffer, query);
  mask.cosine = buffer.visibleCosineFraction(f.nLocal);
  if (drawn) drawn->insert(drawn->begin(), {"the light's outline (pixels outside it covered first)", true});
  const int outlinePixels = buffer.coveredPixels();
  drawScene(cone, buffer, nullptr, nullptr);
  if (buffer.coveredPixels() == outlinePixels && !f.horizonCuts && f.cosToAxis > -f.sinA && !f.othersMayHide) {
    result.visibleCosine = 1;  // the scene covers only pixels outside the outline
    return result;
  }
  return std::nullopt;
}

ConeShadowEstimator::Result ConeShadowEstimator::traceInto(const ShadingPoint& sp, const LightSource& light,
                                                           ConeBuffer& buffer, const LightQuery& query,
                                                           std::vector<DrawnPrimitive>* drawn,
                                                           Counts* counts) const {
  Result result;
  std::optional<Cone> bounding = light.boundingCone(sp.spawn);
  if (!bounding) {
    result.visibleCosine = 0;
    result.unresolved = true;
    return result;
  }
  Cone& cone = *bounding;
  // Nothing nearer than a quarter of the spawn offset counts, so the receiver's own surface (an offset away) is
  // always in front of the near plane, however far the light.
  cone.tMin = 0.25f * spawnOffset(sp.p);
  buffer.reset(cone);
  drawScene(cone, buffer, drawn, counts);
  ConeFacts f;
  f.nLocal = buffer.view().dirToLocal(sp.ns);
  f.ngLocal = buffer.view().dirToLocal(sp.ng);
  f.lobeLocal = query.highlight ? buffer.view().dirToLocal(query.highlight->axis) : Vec3d{};
  f.cosToAxis = dot(sp.ng, cone.axis);
  f.sinA = cone.spread / std::sqrt(1.0f + cone.spread * cone.spread);
  f.horizonCuts = f.cosToAxis > -f.sinA && f.cosToAxis < f.sinA;
  // Other lights in the cone may hide part of this one from the highlight: then no shortcut may skip the buffer.
  // The highlight's share is taken last, with them drawn (they hide it in reflections, not in shadows).
  f.othersMayHide = query.highlight && anotherLightMayHide(light, cone);
  // The light's outline: the buffer's pixels outside it are covered, and the shares below are taken relative to
  // what it leaves open (a sphere's or the sun's outline is the cone's disc: nothing to cover).
  Shares mask;
  if (light.hasOutline())
    if (const std::optional<Result> done = outlineStage(light, cone, buffer, query, f, drawn, mask))
      return *done;
  // The visibility AOV: the unweighted share of the light the scene leaves open.
  if (query.visibility) result.visibleFraction = shareOf(buffer.visibleFraction(), mask.visible);

  // The horizon. Where the receiver's tangent plane cuts the light's cone, the part below it is hidden by the
  // surface itself (rays towards it hit the surface): it is drawn last, over the scene.
  // Wholly below: nothing of the light reaches the point. A highlight asked for here is a secondary cone's, whose
  // mass comes from its cell's other pixels, each above its own horizon: the share stays 1 (docs §7, fifth round).
  if (f.cosToAxis <= -f.sinA) return result;
  if (f.horizonCuts) {
    result.horizonCut = true;
    buffer.drawPlane(sp.p, sp.ng);
    if (drawn) drawn->push_back({"horizon (tangent plane of the receiver), drawn last", true});
  }
  // The share that scales the unoccluded integral is weighted by the cosine as that integral is, so the product
  // converges to the integral of V(w) max(0, n.w) dw (the shading model) as the buffer grows.
  result.visibleCosine = shareOf(buffer.visibleCosineFraction(f.nLocal), mask.cosine);
  // The highlight's share: the lobe-weighted one above the surface (the horizon's pixels are left out of it per
  // pixel, drawn or not), with the other lights drawn.
  if (query.highlight) {
    if (f.othersMayHide) drawOtherLights(light, cone, buffer);
    result.highlightVisible = shareOf(f.lobeShare(buffer, query), mask.lobe);
  }
  return result;
}

LightEstimate ConeShadowEstimator::estimate(const ShadingPoint& sp, uint32_t lightIndex, int samples,
                                            const LightQuery& query, const PathContext& path,
                                            ThreadScratch& scratch) const {
  const LightSource& light = m_access.light(lightIndex);
  LightEstimate e;
  const double unoccluded = light.unoccludedCosine(sp.p, sp.ns);
  if (light.contains(sp.spawn)) {
    e.cosIntegral = unoccluded;
    return e;
  }
  // A light no single cone holds (an area light wider than kMaxLightConeHalfAngle from here), or one too thin for
  // the buffer's pixels (Result::unresolved): distributed rays.
  const auto rays = [&] {
    return rayLightEstimate(sp, m_access, light, samples,
                            path.sampler->streamSeed(SampleDim::Light, lightIndex, path.key), query.highlight,
                            scratch);
  };
  // Points seen in reflections use a quarter of the buffer resolution: the lobe averages their shadows over many
  // points, as distributed rays spend one shadow ray there instead of shadow_samples.
  const bool reflected = !path.primary();
  const int resolution = reflected ? std::max(ConeBuffer::kMinResolution * 2, m_resolution / 4) : m_resolution;
  std::unique_ptr<ConeBuffer>& buffer = reflected ? scratch.reflectedShadowBuffer : scratch.shadowBuffer;
  if (!buffer || buffer->resolution() != resolution) buffer = std::make_unique<ConeBuffer>(resolution);
  ++scratch.counters.cones;
  Counts counts;
  const Result r = traceInto(sp, light, *buffer, query, nullptr, &counts);
  if (r.unresolved) return rays();
  ++scratch.counters.shadowCones;  // resolved: its counts are kept
  scratch.counters.conePrimitives += counts.primitives;
  scratch.counters.coneEdges += counts.edges;
  scratch.counters.coneFallbacks += counts.fallbacks;
  e.visibleFraction = r.visibleFraction;
  e.highlightVisible = r.highlightVisible;
  e.cosIntegral = unoccluded * r.visibleCosine;
  return e;
}

}  // namespace ct
