#include "render/renderer.h"

#include <fmt/core.h>
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <atomic>
#include <chrono>
#include <optional>
#include <stdexcept>

#include "accel/cone_bvh.h"
#include "core/point_sets.h"
#include "render/camera.h"
#include "render/integrator.h"

namespace ct {
namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// Rate-limited "rendering NN%" line on stderr, written by whichever worker finishes a tile.
class Progress {
 public:
  Progress(bool enabled, int total) : m_enabled(enabled), m_total(total), m_start(Clock::now()) {}
  void tileDone() {
    const int done = ++m_done;
    if (!m_enabled) return;
    const double t = secondsSince(m_start);
    if (t < 1.0) return;
    double last = m_lastPrint.load();
    if (t - last < 0.25 && done != m_total) return;
    if (!m_lastPrint.compare_exchange_strong(last, t)) return;
    fmt::print(stderr, "\rrendering {:5.1f}%  {:6.1f} s", 100.0 * done / m_total, t);
    m_printed = true;
  }
  ~Progress() {
    if (m_printed) fmt::print(stderr, "\r{:40}\r", "");
  }

 private:
  bool m_enabled;
  int m_total;
  Clock::time_point m_start;
  std::atomic<int> m_done{0};
  std::atomic<double> m_lastPrint{0.0};
  std::atomic<bool> m_printed{false};
};

}  // namespace

RenderResult renderScene(const Scene& scene, const RenderOptions& options) {
  const RenderSettings& rs = scene.render;
  if (options.aov == Aov::Visibility && scene.lights.empty())
    throw std::invalid_argument("--aov visibility needs at least one light in the scene");

  RenderResult result;
  result.threads = options.threads > 0 ? options.threads : tbb::info::default_concurrency();
  // Allow more workers than cores when asked (e.g. --threads 3 on 2 cores), so the request is honoured.
  tbb::global_control parallelism(tbb::global_control::max_allowed_parallelism, result.threads);
  tbb::task_arena arena(result.threads);

  // Setup: acceleration structures.
  const auto setupStart = Clock::now();
  std::optional<RayAccel> rays;
  std::optional<ConeBvh> cones;
  arena.execute([&] {
    rays.emplace(scene);
    if (rs.shadows == ShadowMode::Cone || rs.reflections == ReflectionMode::Cone) cones.emplace(scene);
  });
  const SceneAccess access{scene, *rays, cones ? &*cones : nullptr};
  const Integrator integrator(access, rs);
  result.setupSeconds = secondsSince(setupStart);

  const int W = rs.width, H = rs.height, spp = rs.spp;
  const PinholeCamera camera(scene.camera, W, H);
  result.image = Image(W, H);
  const int tilesX = (W + kTileSize - 1) / kTileSize, tilesY = (H + kTileSize - 1) / kTileSize;
  tbb::enumerable_thread_specific<ThreadScratch> scratches;
  Progress progress(options.progress, tilesX * tilesY);

  const auto renderStart = Clock::now();
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, tilesX * tilesY, 1), [&](const tbb::blocked_range<int>& r) {
      ThreadScratch& scratch = scratches.local();
      if (scratch.pixelPoints.size() < static_cast<size_t>(spp)) scratch.pixelPoints.resize(spp);
      for (int tile = r.begin(); tile != r.end(); ++tile) {
        const int x0 = (tile % tilesX) * kTileSize, y0 = (tile / tilesX) * kTileSize;
        for (int y = y0; y < std::min(y0 + kTileSize, H); ++y) {
          for (int x = x0; x < std::min(x0 + kTileSize, W); ++x) {
            // Pixel positions: the centre at spp 1, else one jittered point per stratum of the pixel.
            const Sampler pixelSampler(rs.seed, x, y, 0);
            Vec2* uv = scratch.pixelPoints.data();
            if (spp == 1)
              uv[0] = {0.5f, 0.5f};
            else
              stratifiedPoints2D(spp, pixelSampler.pixelSeed(SampleDim::Pixel), uv);
            Color sum;
            double visibilitySum = 0;
            for (int s = 0; s < spp; ++s) {
              const Sampler sampler(rs.seed, x, y, s);
              const PathContext path{&sampler, 0, 0};
              const Ray ray = camera.generateRay(x + uv[s].x, y + uv[s].y);
              ++scratch.counters.primaryRays;
              double visibility = 0;
              const Color c = integrator.radiance(ray, path, scratch,
                                                  options.aov == Aov::Visibility ? &visibility : nullptr);
              sum += c;
              visibilitySum += visibility;
            }
            result.image.at(x, y) = options.aov == Aov::Visibility
                                        ? Color(static_cast<float>(visibilitySum / spp))
                                        : sum / static_cast<float>(spp);
          }
        }
        progress.tileDone();
      }
    });
  });
  result.renderSeconds = secondsSince(renderStart);
  for (const ThreadScratch& s : scratches) result.counters += s.counters;
  return result;
}

}  // namespace ct
