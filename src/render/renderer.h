// Renders a scene: tiles over oneTBB, one deterministic sampler per pixel, a box filter over stratified samples.
#pragma once

#include <functional>

#include "io/image.h"
#include "render/stats.h"
#include "scene/scene.h"

namespace ct {

struct RenderOptions {
  Aov aov = Aov::Color;
  int threads = 0;        ///< 0 = all cores
  bool progress = false;  ///< print a progress line on stderr (the caller decides: terminal and not --quiet)
};

struct RenderResult {
  Image image;
  RenderCounters counters;
  double setupSeconds = 0;   ///< building the ray and cone acceleration structures
  double renderSeconds = 0;  ///< tracing and shading, setup excluded
  int threads = 1;
};

/// Renders scene.render's settings. Throws std::invalid_argument for a mode that is not implemented or a
/// visibility AOV without lights. The image is bit-identical for any thread count.
RenderResult renderScene(const Scene& scene, const RenderOptions& options);

/// Tile edge in pixels.
inline constexpr int kTileSize = 16;

}  // namespace ct
