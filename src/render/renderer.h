// Renders a scene: tiles over oneTBB, one deterministic sampler per pixel, a box filter over stratified samples.
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <vector>

#include "io/image.h"
#include "render/stats.h"
#include "scene/scene.h"

namespace ct {

struct RenderOptions {
  Aov aov = Aov::Color;
  int threads = 0;        ///< 0 = all cores
  bool progress = false;  ///< print a progress line with ETA on stderr (the caller decides: terminal, not --quiet)
  bool estimate = false;  ///< print an estimate of the total time when the render will take over a minute
  /// When set and it turns true, the render stops after the tiles in flight and throws RenderCancelled.
  const std::atomic<bool>* cancel = nullptr;
};

struct RenderCancelled : std::runtime_error {
  RenderCancelled() : std::runtime_error("render cancelled") {}
};

struct RenderResult {
  Image image;
  RenderCounters counters;
  double setupSeconds = 0;   ///< building the ray and cone acceleration structures
  double renderSeconds = 0;  ///< tracing and shading, setup excluded
  int threads = 1;            ///< worker threads, summed over every process of a distributed render
  int ranks = 1;              ///< processes (MPI ranks) that rendered
  double assemblySeconds = 0; ///< distributed renders: rank 0's time copying received tiles into the image
  std::vector<int> rankTiles; ///< distributed renders: tiles each rank rendered (the load balance)
};

/// Tile edge in pixels.
inline constexpr int kTileSize = 16;

/// A pixel rectangle [x0, x1) x [y0, y1).
struct TileRect {
  int x0, y0, x1, y1;
};

/// A render prepared for tiles: acceleration structures built, tiles rendered on this process's threads on
/// demand. renderScene deals all tiles here; the MPI renderer (src/dist) deals them to many processes. Tiles are
/// numbered in dealing order, a fixed scattered permutation of the image, so the first tiles finished sample the
/// whole frame (which makes the early time estimate honest). Every pixel depends only on the scene and its
/// position, so the image is bit-identical however the tiles are dealt.
class TileRenderer {
 public:
  /// Builds the acceleration structures. Throws std::invalid_argument for a visibility AOV without lights.
  TileRenderer(const Scene& scene, const RenderOptions& options);
  ~TileRenderer();

  int tileCount() const;
  TileRect tileRect(int tile) const;
  int threads() const;
  double setupSeconds() const;

  /// Hands out the next tile to render, or nullopt when there is none; called concurrently by the workers.
  using TileSource = std::function<std::optional<int>()>;
  /// The TileSource handing out `next`, `next` + 1, ... while below `end`; `next` is shared by its callers.
  static TileSource countingUpTo(std::atomic<int>& next, int end);
  /// Renders tiles from `next` on all threads into `image` (scene size), calling `done(tile)` after each.
  /// Throws RenderCancelled when options.cancel turned true.
  void render(const TileSource& next, Image& image, const std::function<void(int)>& done);
  /// Where row `y` of tile `tile` goes: the address of its pixel (rect.x0, y), the rest of the row following it.
  using TileRows = std::function<Color*(int tile, int y)>;
  /// As above, each tile's rows into `rows` (an MPI worker holds only the tiles it renders).
  void render(const TileSource& next, const TileRows& rows, const std::function<void(int)>& done);

  /// Work counters summed over every render() call so far.
  RenderCounters counters() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> m_impl;
};

/// Renders scene.render's settings. Throws std::invalid_argument for a mode that is not implemented or a
/// visibility AOV without lights. The image is bit-identical for any thread count.
RenderResult renderScene(const Scene& scene, const RenderOptions& options);

}  // namespace ct
