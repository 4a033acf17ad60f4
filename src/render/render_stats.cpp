#include "render/render_stats.h"

#include "estimators/cone_reflection.h"

namespace ct {

nlohmann::ordered_json renderStatsJson(const RenderSettings& rs, const RenderResult& result, Aov aov) {
  const RenderCounters& c = result.counters;
  nlohmann::ordered_json j;
  j["render_seconds"] = result.renderSeconds;
  j["setup_seconds"] = result.setupSeconds;
  j["primary_rays"] = c.primaryRays;
  j["shadow_rays"] = c.shadowRays;
  j["reflection_rays"] = c.reflectionRays;
  j["cones"] = c.cones;
  j["shadow_cones"] = c.shadowCones;
  j["cone_primitives"] = c.conePrimitives;
  j["cone_edges"] = c.coneEdges;
  j["cone_fallbacks"] = c.coneFallbacks;
  j["width"] = rs.width;
  j["height"] = rs.height;
  j["spp"] = rs.spp;
  j["threads"] = result.threads;
  j["ranks"] = result.ranks;
  if (result.ranks > 1) {
    j["assembly_seconds"] = result.assemblySeconds;
    j["rank_tiles"] = result.rankTiles;
  }
  j["shadows"] = toString(rs.shadows);
  j["reflections"] = toString(rs.reflections);
  j["shadow_samples"] = rs.shadowSamples;
  j["glossy_samples"] = rs.glossySamples;
  j["cone_buffer"] = rs.coneBuffer;
  j["glossy_buffer"] = ConeReflectionOptions::fromSettings(rs).resolution;
  j["glossy_grid"] = rs.glossyGrid;
  j["cone_silhouettes"] = toString(rs.coneSilhouettes);
  j["max_depth"] = rs.maxDepth;
  j["seed"] = rs.seed;
  j["aov"] = toString(aov);
  return j;
}

}  // namespace ct
