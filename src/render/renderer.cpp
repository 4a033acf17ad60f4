#include "render/renderer.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <numeric>

#include "accel/cone_bvh.h"
#include "core/duration.h"
#include "core/point_sets.h"
#include "render/camera.h"
#include "render/integrator.h"
#include "render/progress.h"

namespace ct {
namespace {

/// A stride near n / golden ratio that is coprime with n: i -> i * stride mod n visits every tile once, each
/// step far from the last.
int scatterStride(int n) {
  int s = std::max(1, static_cast<int>(n * 0.6180339887));
  while (std::gcd(s, n) != 1) ++s;
  return s;
}

}  // namespace

struct TileRenderer::Impl {
  const Scene& scene;
  RenderOptions options;
  int threads;
  // Allow more workers than cores when asked (e.g. --threads 3 on 2 cores), so the request is honoured.
  tbb::global_control parallelism;
  tbb::task_arena arena;
  std::optional<RayAccel> rays;
  std::optional<ConeBvh> cones;
  std::optional<Integrator> integrator;
  PinholeCamera camera;
  int tilesX, tilesY, stride;
  double setupSeconds = 0;
  tbb::enumerable_thread_specific<ThreadScratch> scratches;

  Impl(const Scene& s, const RenderOptions& o, int n)
      : scene(s),
        options(o),
        threads(n),
        parallelism(tbb::global_control::max_allowed_parallelism, n),
        arena(n),
        camera(s.camera, s.render.width, s.render.height),
        tilesX((s.render.width + kTileSize - 1) / kTileSize),
        tilesY((s.render.height + kTileSize - 1) / kTileSize),
        stride(scatterStride(tilesX * tilesY)) {}

  Color renderPixel(int x, int y, ThreadScratch& scratch) const;
};

TileRenderer::TileRenderer(const Scene& scene, const RenderOptions& options) {
  if (options.aov == Aov::Visibility && scene.lights.empty())
    throw std::invalid_argument("--aov visibility needs at least one light in the scene");
  const int threads = options.threads > 0 ? options.threads : tbb::info::default_concurrency();
  m_impl = std::make_unique<Impl>(scene, options, threads);
  Impl& m = *m_impl;
  const auto setupStart = SteadyClock::now();
  const RenderSettings& rs = scene.render;
  m.arena.execute([&] {
    m.rays.emplace(scene);
    // The shared cone BVH serves reflection cones, which only glossy surfaces trace, and the shadow cones when it
    // exists (without it they build the one they need).
    bool glossy = false;
    for (uint32_t i = 0; i < scene.materials.size(); ++i) glossy |= m.rays->material(i).specularLobe().isGlossy();
    if (rs.reflections == ReflectionMode::Cone && glossy) m.cones.emplace(m.rays->shapes(), ConeBvhOptions{});
  });
  m.integrator.emplace(SceneAccess{scene, *m.rays, m.cones ? &*m.cones : nullptr}, rs);
  m.setupSeconds = secondsSince(setupStart);
}

TileRenderer::~TileRenderer() = default;

int TileRenderer::tileCount() const { return m_impl->tilesX * m_impl->tilesY; }
int TileRenderer::threads() const { return m_impl->threads; }
double TileRenderer::setupSeconds() const { return m_impl->setupSeconds; }

TileRect TileRenderer::tileRect(int tile) const {
  const Impl& m = *m_impl;
  const int t = static_cast<int>(static_cast<int64_t>(tile) * m.stride % tileCount());
  const int x0 = (t % m.tilesX) * kTileSize, y0 = (t / m.tilesX) * kTileSize;
  return {x0, y0, std::min(x0 + kTileSize, m.scene.render.width), std::min(y0 + kTileSize, m.scene.render.height)};
}

Color TileRenderer::Impl::renderPixel(int x, int y, ThreadScratch& scratch) const {
  const RenderSettings& rs = scene.render;
  const int spp = rs.spp;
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
    // The pixel's spp paths sample the lobes they reach side by side (PathContext::lobePaths).
    PathContext path{&sampler, 0, 0};
    path.lobePaths = spp;
    // Each sample's footprint is its stratum of the pixel, so filtered textures converge as spp grows.
    Ray ray = camera.generateRay(x + uv[s].x, y + uv[s].y);
    ray.spread = camera.pixelSpread() / std::sqrt(static_cast<float>(spp));
    ++scratch.counters.primaryRays;
    double visibility = 0;
    sum += integrator->radiance(ray, path, scratch, options.aov == Aov::Visibility ? &visibility : nullptr);
    visibilitySum += visibility;
  }
  return options.aov == Aov::Visibility ? Color(static_cast<float>(visibilitySum / spp)) : sum / static_cast<float>(spp);
}

void TileRenderer::render(const TileSource& next, Image& image, const std::function<void(int)>& done) {
  render(next, [&](int tile, int y) { return &image.at(tileRect(tile).x0, y); }, done);
}

void TileRenderer::render(const TileSource& next, const TileRows& rows, const std::function<void(int)>& done) {
  Impl& m = *m_impl;
  const size_t spp = static_cast<size_t>(m.scene.render.spp);
  std::atomic<bool> cancelled{false};
  // One long-lived task per thread, each pulling tiles until the source runs dry: dynamic load balancing.
  m.arena.execute([&] {
    tbb::parallel_for(0, m.threads, [&](int) {
      ThreadScratch& scratch = m.scratches.local();
      if (scratch.pixelPoints.size() < spp) scratch.pixelPoints.resize(spp);
      while (!cancelled) {
        if (m.options.cancel && m.options.cancel->load()) {
          cancelled = true;
          break;
        }
        const std::optional<int> tile = next();
        if (!tile) break;
        const TileRect r = tileRect(*tile);
        for (int y = r.y0; y < r.y1; ++y) {
          Color* row = rows(*tile, y);
          for (int x = r.x0; x < r.x1; ++x) row[x - r.x0] = m.renderPixel(x, y, scratch);
        }
        done(*tile);
      }
    });
  });
  if (cancelled) throw RenderCancelled();
}

TileRenderer::TileSource TileRenderer::countingUpTo(std::atomic<int>& next, int end) {
  return [&next, end]() -> std::optional<int> {
    const int t = next++;
    return t < end ? std::optional<int>(t) : std::nullopt;
  };
}

RenderCounters TileRenderer::counters() const {
  RenderCounters sum;
  for (const ThreadScratch& s : m_impl->scratches) sum += s.counters;
  return sum;
}

RenderResult renderScene(const Scene& scene, const RenderOptions& options) {
  TileRenderer tiles(scene, options);
  RenderResult result;
  result.threads = tiles.threads();
  result.setupSeconds = tiles.setupSeconds();
  result.image = Image(scene.render.width, scene.render.height);
  const int n = tiles.tileCount();
  RenderProgress progress(options.progress, options.estimate, n, tiles.threads());
  std::atomic<int> nextTile{0};
  const auto renderStart = SteadyClock::now();
  tiles.render(TileRenderer::countingUpTo(nextTile, n), result.image, [&](int) { progress.tilesDone(1); });
  result.renderSeconds = secondsSince(renderStart);
  result.counters = tiles.counters();
  return result;
}

}  // namespace ct
