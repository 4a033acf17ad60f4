// The bench's runs: for each scene a cached reference, the distributed-ray sweep, the cone runs and a hard-shadow
// run at spp 1, then the derived figures, the pictures and the scaling row. Reporting is in bench_report.cpp.
#include "bench/bench.h"

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <stdexcept>

#include "bench/bench_images.h"
#include "bench/bench_math.h"
#include "core/rng.h"
#include "bench/bench_report.h"
#include "io/atomic_file.h"
#include "io/image_compare.h"
#include "io/image_io.h"
#include "render/renderer.h"
#include "scene/procedural.h"
#include "scene/scene_json.h"

namespace ct {
namespace fs = std::filesystem;

BenchConfig BenchConfig::paper(bool quick) {
  BenchConfig c;
  c.quick = quick;
  if (quick) {
    c.width = 160;
    c.sweep = {4, 16, 64, 256};
  }
  return c;
}

BenchConfig BenchConfig::tiny() {
  BenchConfig c;
  c.suite = "tiny";
  c.width = 32;
  c.referenceShadowSamples = 256;
  c.referenceGlossySamples = 64;
  c.sweep = {4, 16};
  c.coneBuffers = {16};
  c.headlineConeBuffer = 16;
  c.glossySweepShadowSamples = 16;
  c.glossyConeStandInSamples = 16;
  c.scalingConeBuffer = 16;
  c.scalingRaySamples = 4;
  c.generatedLevelsLess = 3;  // generated rows of 5,120 to 20,480 triangles, drawn by silhouettes
  c.shortRunSeconds = 0;  // one render per run: the smoke test checks files, not speeds
  c.scenes = suiteScenes("paper");
  return c;
}

std::vector<BenchScene> suiteScenes(const std::string& suite) {
  // The paper's bunny under a rectangle light and under a sun of 4 degrees, cone against rays.
  if (suite == "lights")
    return {{"bunny-quad", "rectangle light", BenchKind::Shadows, std::nullopt, std::nullopt},
            {"bunny-sun", "sun, 4 degrees", BenchKind::Shadows, std::nullopt, std::nullopt}};
  if (suite != "paper")
    throw std::invalid_argument(fmt::format("unknown bench suite '{}' (expected: paper, lights)", suite));
  // The paper's times (Brandt, Figures 1, 8 and 10): distributed ray tracing vs cone tracing; and glossy spheres
  // that see each other over a glossy floor, where reflections inside reflections carry the image.
  return {
      {"three-spheres", "Figure 8", BenchKind::Shadows, PaperFigures{"4:59", "1:03", 299.0 / 63.0}, 10.0},
      {"bunny", "Figure 1", BenchKind::Shadows, PaperFigures{"91 min", "19 min", 91.0 / 19.0}, 20.0},
      {"glossy", "Figure 10", BenchKind::Glossy, PaperFigures{"5:24:52", "8:04", 19492.0 / 484.0}, 10.0},
      {"glossy-interreflection", "glossy spheres seeing each other", BenchKind::Glossy, std::nullopt, 10.0},
  };
}

namespace {

using Clock = std::chrono::steady_clock;

/// Fails early with a clear message when the output folder cannot be made or written.
void prepareOutDir(const std::string& dir) {
  if (dir.empty()) throw std::runtime_error("no output folder given (--out DIR)");
  std::error_code ec;
  fs::create_directories(fs::path(dir) / "images", ec);
  if (!ec) fs::create_directories(fs::path(dir) / "reference", ec);
  if (ec) throw std::runtime_error(fmt::format("cannot create output folder '{}': {}", dir, ec.message()));
  const std::string probe = (fs::path(dir) / ".bench-write-test").string();
  try {
    writeTextFileAtomically(probe, "ok\n");
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format("cannot write into output folder '{}': {}", dir, e.what()));
  }
  fs::remove(probe, ec);
}

std::string readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("cannot read '{}'", path));
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Everything a render depends on, as text, for the reference cache key.
std::string settingsText(const RenderSettings& r) {
  return fmt::format("conetrace-bench-reference-v2 w{} h{} spp{} shadows={} reflections={} ss{} gs{} cb{} depth{} seed{}",
                     r.width, r.height, r.spp, toString(r.shadows), toString(r.reflections), r.shadowSamples,
                     r.glossySamples, r.coneBuffer, r.maxDepth, r.seed);
}

/// Hash of the scene file's bytes, its mesh files' bytes and the settings.
std::string referenceKey(const std::string& sceneFile, const Scene& scene) {
  uint64_t h = fnv1a64(readBytes(sceneFile));
  for (const Mesh& m : scene.meshes)
    if (m.source != "quad" && m.source != "triangles") h = fnv1a64(readBytes(m.source), h);
  h = fnv1a64(settingsText(scene.render), h);
  return fmt::format("{:016x}", h);
}

/// One run's settings on top of the scene's own (spp 1 and the bench size already applied).
struct RunSpec {
  std::string mode, label;
  ShadowMode shadows = ShadowMode::Rays;
  ReflectionMode reflections = ReflectionMode::Rays;
  int shadowSamples = 1, glossySamples = 1, coneBuffer = 64;
  std::optional<int> samples, buffer;
};

class Runner {
 public:
  Runner(const BenchConfig& config, BenchResults& results, int totalRuns)
      : m_config(config), m_results(results), m_total(totalRuns) {}

  /// Renders `spec` (twice when short, keeping the faster); throws std::invalid_argument for a missing mode.
  BenchRun run(Scene& scene, const std::string& name, const RunSpec& spec) {
    apply(scene, spec);
    ++m_done;
    if (m_config.progress) m_config.progress(fmt::format("[{}/{}] {}: {}", m_done, m_total, name, spec.label));
    RenderOptions options;
    options.threads = m_config.threads;
    RenderResult r;
    try {
      r = renderScene(scene, options);
    } catch (...) {
      --m_done;  // not a run: the caller may try another
      throw;
    }
    BenchRun run = describe(name, spec, scene.render);
    run.seconds = r.renderSeconds;
    run.setupSeconds = r.setupSeconds;
    if (r.renderSeconds < m_config.shortRunSeconds) {
      const RenderResult again = renderScene(scene, options);
      run.seconds = std::min(run.seconds, again.renderSeconds);
      run.repeats = 2;
    }
    m_results.threads = r.threads;
    const double pixels = double(r.image.width) * double(r.image.height);
    run.conesPerPixel = pixels > 0 ? double(r.counters.cones) / pixels : 0;
    const double cones = std::max<double>(1.0, double(r.counters.cones));
    run.primitivesPerCone = double(r.counters.conePrimitives) / cones;
    // Silhouette edges and fallbacks are drawn in shadow cones only.
    const double shadowCones = std::max<double>(1.0, double(r.counters.shadowCones));
    run.edgesPerCone = double(r.counters.coneEdges) / shadowCones;
    run.fallbacksPerCone = double(r.counters.coneFallbacks) / shadowCones;
    run.pixels = std::move(r.image);
    return run;
  }

  /// An untimed render of the scene (hard shadows, mirror reflections) to warm caches and the thread pool.
  void warmUp(Scene& scene) {
    RunSpec spec;
    spec.shadows = ShadowMode::Hard;
    spec.reflections = ReflectionMode::Mirror;
    apply(scene, spec);
    RenderOptions options;
    options.threads = m_config.threads;
    renderScene(scene, options);
  }

  void countSkipped() { ++m_done; }

  static BenchRun describe(const std::string& name, const RunSpec& spec, const RenderSettings& rs) {
    BenchRun run;
    run.scene = name;
    run.mode = spec.mode;
    run.label = spec.label;
    run.shadows = toString(rs.shadows);
    run.reflections = toString(rs.reflections);
    run.shadowSamples = rs.shadowSamples;
    run.glossySamples = rs.glossySamples;
    run.coneBuffer = rs.coneBuffer;
    run.samples = spec.samples;
    run.buffer = spec.buffer;
    return run;
  }

  static void apply(Scene& scene, const RunSpec& spec) {
    scene.render.shadows = spec.shadows;
    scene.render.reflections = spec.reflections;
    scene.render.shadowSamples = spec.shadowSamples;
    scene.render.glossySamples = spec.glossySamples;
    scene.render.coneBuffer = spec.coneBuffer;
  }

 private:
  const BenchConfig& m_config;
  BenchResults& m_results;
  int m_total;
  int m_done = 0;
};

Scene loadBenchScene(const BenchConfig& config, const std::string& name, int& height) {
  Scene scene = loadSceneFile((fs::path(config.scenesDir) / (name + ".json")).string());
  // Keep the scene's aspect ratio at the bench width; spp 1 so primary visibility is identical in every run.
  height = std::max(1, static_cast<int>(std::lround(double(config.width) * scene.render.height / scene.render.width)));
  scene.render.width = config.width;
  scene.render.height = height;
  scene.render.spp = 1;
  return scene;
}

/// The reference (rays, reference sample counts), from the cache in outDir/reference when the key matches.
BenchRun reference(const BenchConfig& config, Runner& runner, Scene& scene, const BenchScene& info) {
  RunSpec spec{"reference",
               fmt::format("reference: rays, {} shadow + {} glossy samples", config.referenceShadowSamples,
                           config.referenceGlossySamples),
               ShadowMode::Rays, ReflectionMode::Rays, config.referenceShadowSamples, config.referenceGlossySamples, 64,
               std::nullopt, std::nullopt};
  Runner::apply(scene, spec);
  // The reference draws from other random streams than the runs it judges: with the scene's own seed, a sweep run
  // with the reference's sample count (4096 glossy rays) would share its noise exactly and look almost error-free.
  struct SeedGuard {
    Scene& s;
    uint64_t seed;
    ~SeedGuard() { s.render.seed = seed; }
  } guard{scene, scene.render.seed};
  scene.render.seed = hashWords(scene.render.seed, 0x5eed4efe7e9ce000ull);
  const std::string key = referenceKey((fs::path(config.scenesDir) / (info.name + ".json")).string(), scene);
  const std::string stem = fmt::format("reference/{}-{}x{}", info.name, scene.render.width, scene.render.height);
  const fs::path exr = fs::path(config.outDir) / (stem + ".exr"), sidecar = fs::path(config.outDir) / (stem + ".json");
  try {
    const nlohmann::json j = nlohmann::json::parse(readBytes(sidecar.string()));
    if (j.at("key").get<std::string>() == key) {
      BenchRun run = Runner::describe(info.name, spec, scene.render);
      run.pixels = readImage(exr.string());
      if (run.pixels.width == scene.render.width && run.pixels.height == scene.render.height) {
        run.seconds = j.at("render_seconds").get<double>();
        run.cached = true;
        runner.countSkipped();
        if (config.progress) config.progress(fmt::format("{}: reference reused from {}", info.name, exr.string()));
        return run;
      }
    }
  } catch (const std::exception&) {
    // No usable cache entry: render it.
  }
  BenchRun run = runner.run(scene, info.name, spec);
  writeImage(exr.string(), run.pixels);
  nlohmann::ordered_json j;
  j["key"] = key;
  j["scene"] = info.name;
  j["settings"] = settingsText(scene.render);
  j["render_seconds"] = run.seconds;
  writeTextFileAtomically(sidecar.string(), j.dump(2) + "\n");
  return run;
}

void score(BenchRun& run, const Image& ref) {
  const ImageMetrics m = compareImages(run.pixels, ref);
  run.rmse = m.rmse;
  run.ssim = m.ssim;
  const StructuredError se = structuredError(run.pixels, ref);
  run.blurredRmse = se.blurredRmse;
  run.blockP99 = se.blockP99;
  run.blockMax = se.blockMax;
}

RunSpec sweepSpec(const BenchConfig& config, BenchKind kind, int n, const std::string& mode) {
  RunSpec s;
  s.mode = mode;
  s.samples = n;
  const std::string prefix = mode == "rays" ? "rays" : "rays at equal time";
  if (kind == BenchKind::Glossy) {
    s.shadowSamples = config.glossySweepShadowSamples;
    s.glossySamples = n;
    s.label = fmt::format("{}, {} glossy samples ({} shadow samples fixed)", prefix, n, s.shadowSamples);
  } else {
    s.shadowSamples = n;
    s.glossySamples = config.glossyConeStandInSamples;  // no specular surface: unused
    s.label = fmt::format("{}, {} shadow samples", prefix, n);
  }
  return s;
}

std::vector<SweepPoint> sweepOf(const std::vector<BenchRun>& runs, const std::string& scene) {
  std::vector<SweepPoint> pts;
  for (const BenchRun& r : runs)
    if (r.scene == scene && r.mode == "rays" && r.samples) pts.push_back({*r.samples, r.seconds, r.rmse});
  return pts;
}

void writeRunImage(const BenchConfig& config, BenchRun& run) {
  std::string tag = run.mode;
  if (run.samples) tag += fmt::format("-{}", *run.samples);
  if (run.buffer) tag += fmt::format("-b{}", *run.buffer);
  run.image = fmt::format("images/{}-{}.png", run.scene, tag);
  writeImage((fs::path(config.outDir) / run.image).string(), run.pixels);
}

/// Cone runs; for glossy scenes without cone reflections, the labelled stand-in (cone shadows, ray reflections).
void coneRuns(const BenchConfig& config, Runner& runner, Scene& scene, const BenchScene& info,
              BenchResults& results, SceneSummary& summary) {
  for (int b : config.coneBuffers) {
    RunSpec s;
    s.mode = "cone";
    s.buffer = b;
    s.coneBuffer = b;
    s.shadows = ShadowMode::Cone;
    s.glossySamples = config.glossyConeStandInSamples;
    s.label = fmt::format("cone: buffer {}x{}", b, b);
    if (info.kind == BenchKind::Glossy) {
      s.reflections = ReflectionMode::Cone;
      s.label += " (cone shadows and cone reflections)";
      try {
        results.runs.push_back(runner.run(scene, info.name, s));
        continue;
      } catch (const std::invalid_argument& e) {
        results.skipped.push_back(fmt::format("{}: cone reflections, buffer {}: {}", info.name, b, e.what()));
        summary.coneNote = fmt::format(
            "Cone reflections are not implemented ({}). The cone rows of this scene are a STAND-IN: cone shadows "
            "with distributed-ray reflections at {} glossy samples; they do not measure glossy cone tracing.",
            e.what(), config.glossyConeStandInSamples);
        s.mode = "cone-shadows+ray-reflections";
        s.reflections = ReflectionMode::Rays;
        s.label = fmt::format("stand-in: cone shadows buffer {}x{} + ray reflections {} glossy samples", b, b,
                              config.glossyConeStandInSamples);
      }
    }
    results.runs.push_back(runner.run(scene, info.name, s));
  }
}

ConeFigures figuresFor(const BenchRun& cone, const std::vector<SweepPoint>& sweep, std::optional<double> hard,
                       int referenceSamples) {
  ConeFigures f;
  f.buffer = cone.buffer.value_or(0);
  f.mode = cone.mode;
  f.seconds = cone.seconds;
  f.rmse = cone.rmse;
  const double t = std::max(cone.seconds, 1e-9);
  const EqualQuality q = equalQualitySpeedup(sweep, t, cone.rmse);
  f.equalQualitySpeedup = q.speedup;
  f.speedupIsLowerBound = q.lowerBound;
  f.equalQualitySamples = q.samples;
  f.modelEqualQuality = noiseModelSpeedup(sweep, t, cone.rmse, referenceSamples);
  const Interpolated e = rmseAtTime(sweep, t);
  f.equalTimeErrorRatio = cone.rmse > 0 ? e.value / cone.rmse : INFINITY;
  f.equalTimeExtrapolated = e.extrapolated;
  if (hard && *hard > 0) f.costVsHard = cone.seconds / *hard;
  return f;
}

/// The pictures of one scene: cone | rays at equal time | reference, and the two error heatmaps.
void scenePictures(const BenchConfig& config, const BenchRun& cone, const BenchRun& equalTime, const BenchRun& ref,
                   SceneSummary& summary) {
  const int factor = std::max(1, 320 / std::max(1, config.width));
  const Color gap(1.0f);
  const Image a = upscaleNearest(cone.pixels, factor), b = upscaleNearest(equalTime.pixels, factor),
              c = upscaleNearest(ref.pixels, factor);
  summary.compareImage = fmt::format("{}-compare.png", summary.scene);
  writeImage((fs::path(config.outDir) / summary.compareImage).string(), sideBySide({&a, &b, &c}, 4, gap));
  // One error scale for both heatmaps, so their colours compare.
  const double scale = std::max({luminanceErrorQuantile(cone.pixels, ref.pixels, 0.99),
                                 luminanceErrorQuantile(equalTime.pixels, ref.pixels, 0.99), 1e-6});
  const Image ha = upscaleNearest(errorHeatmap(cone.pixels, ref.pixels, scale), factor);
  const Image hb = upscaleNearest(errorHeatmap(equalTime.pixels, ref.pixels, scale), factor);
  summary.heatmapImage = fmt::format("{}-heatmaps.png", summary.scene);
  writeImage((fs::path(config.outDir) / summary.heatmapImage).string(), sideBySide({&ha, &hb}, 4, gap));
  if (summary.info.kind != BenchKind::Glossy) return;
  // The floor under the spheres, where their reflections (and the highlights in them) are: the middle 60 % of the
  // width, from 55 % to 95 % of the height, at twice the pictures' scale.
  const int w = cone.pixels.width, h = cone.pixels.height;
  auto zoom = [&](const Image& img) {
    return upscaleNearest(cropImage(img, w / 5, h * 55 / 100, w * 3 / 5, h * 2 / 5), 2 * factor);
  };
  const Image za = zoom(cone.pixels), zb = zoom(equalTime.pixels), zc = zoom(ref.pixels);
  summary.cropImage = fmt::format("{}-floor-crop.png", summary.scene);
  writeImage((fs::path(config.outDir) / summary.cropImage).string(), sideBySide({&za, &zb, &zc}, 4, gap));
}

void benchScene(const BenchConfig& config, Runner& runner, const BenchScene& info, BenchResults& results) {
  int height = 0;
  Scene scene = loadBenchScene(config, info.name, height);
  if (results.height == 0) results.height = height;
  SceneSummary summary;
  summary.scene = info.name;
  summary.info = info;
  if (info.kind == BenchKind::Glossy) {
    summary.sweepVaries = "glossy_samples";
    summary.sweepFixed = fmt::format("shadow rays fixed at {} per pixel", config.glossySweepShadowSamples);
  } else {
    summary.sweepVaries = "shadow_samples";
    summary.sweepFixed = "no specular surfaces (reflection settings have no effect)";
  }
  runner.warmUp(scene);

  const size_t first = results.runs.size();
  BenchRun ref = reference(config, runner, scene, info);
  for (int n : config.sweep) results.runs.push_back(runner.run(scene, info.name, sweepSpec(config, info.kind, n, "rays")));
  coneRuns(config, runner, scene, info, results, summary);
  RunSpec hard;
  hard.mode = "hard";
  hard.shadows = ShadowMode::Hard;
  hard.reflections = ReflectionMode::Mirror;
  hard.label = info.kind == BenchKind::Glossy ? "hard shadows, mirror reflections" : "hard shadows";
  results.runs.push_back(runner.run(scene, info.name, hard));
  for (size_t i = first; i < results.runs.size(); ++i) score(results.runs[i], ref.pixels);
  summary.hardSeconds = results.runs.back().seconds;

  const std::vector<SweepPoint> sweep = sweepOf(results.runs, info.name);
  const int maxN = info.kind == BenchKind::Glossy ? config.referenceGlossySamples : config.referenceShadowSamples;
  const BenchRun* headline = nullptr;
  for (size_t i = first; i < results.runs.size(); ++i) {
    const BenchRun& r = results.runs[i];
    if (!r.buffer) continue;
    summary.cones.push_back(figuresFor(r, sweep, summary.hardSeconds, maxN));
    if (!headline || *r.buffer == config.headlineConeBuffer) headline = &r;
  }
  // The equal-time picture: the ray count whose time matches the headline cone run.
  if (headline && !sweep.empty()) {
    const int n = samplesAtTime(sweep, std::max(headline->seconds, 1e-9), maxN);
    summary.equalTimeSamples = n;
    const BenchRun coneCopy = *headline;  // the push below may move the runs
    BenchRun eq = runner.run(scene, info.name, sweepSpec(config, info.kind, n, "rays-equal-time"));
    score(eq, ref.pixels);
    scenePictures(config, coneCopy, eq, ref, summary);
    results.runs.push_back(std::move(eq));
  }
  results.runs.insert(results.runs.begin() + static_cast<std::ptrdiff_t>(first), std::move(ref));
  for (size_t i = first; i < results.runs.size(); ++i) writeRunImage(config, results.runs[i]);
  results.summaries.push_back(std::move(summary));
}

/// The ray sample counts a generated scaling row is scored at besides the row's own: 1024 and 2048 (so that the
/// equal-quality speed-up is measured, not only bounded by 1024 rays).
constexpr int kScalingSweep[] = {1024, 2048};

/// One scene of the scaling row: a scene file, or bunny-full with its bunny replaced by a generated mesh.
struct ScalingScene {
  std::string name;
  int subdivide = 0;    ///< midpoint subdivisions of the bunny
  int sphereLevels = 0; ///< > 0: a bumpy icosphere of 20 * 4^levels triangles instead of the bunny
  double roughness = 0;  ///< > 0: the mesh roughened by this many mean edge lengths (roughen)
  bool generated() const { return subdivide > 0 || sphereLevels > 0; }
  /// The runs the row makes: the cone and the ray run; generated rows a reference and the sweep besides.
  int runs() const { return 2 + (generated() ? 1 + int(std::size(kScalingSweep)) : 0); }
};

/// `s` with config.generatedLevelsLess subdivision levels taken off (at least one kept) and its name marked.
ScalingScene reduced(const BenchConfig& config, ScalingScene s) {
  if (config.generatedLevelsLess <= 0 || !s.generated()) return s;
  if (s.subdivide > 0) s.subdivide = std::max(1, s.subdivide - config.generatedLevelsLess);
  if (s.sphereLevels > 0) s.sphereLevels = std::max(1, s.sphereLevels - config.generatedLevelsLess);
  s.name += "-reduced";
  return s;
}

Scene loadScalingScene(const BenchConfig& config, const ScalingScene& s) {
  int height = 0;
  if (!s.generated()) return loadBenchScene(config, s.name, height);
  Scene scene = loadBenchScene(config, "bunny-full", height);
  for (Mesh& m : scene.meshes) {
    if (m.source.find("bunny") == std::string::npos) continue;
    if (s.sphereLevels > 0) {
      Mesh sphere = makeBumpySphere({0, 0.75f, 0}, 0.7f, s.sphereLevels, 0.12f, 9, m.material);
      sphere.objectIndex = m.objectIndex;
      m = std::move(sphere);
    } else {
      m = subdivideMidpoints(std::move(m), s.subdivide);
    }
    if (s.roughness > 0) m = roughen(std::move(m), float(s.roughness), 17);
  }
  return scene;
}

std::vector<ScalingScene> scalingScenes(const BenchConfig& config) {
  std::vector<ScalingScene> v = {{"bunny"}, {"bunny-full"}, {"bunny-dense"}};
  if (config.scalingGenerated) {
    v.push_back(reduced(config, {"bunny-235k", 3, 0, 0}));
    v.push_back(reduced(config, {"bumpy-sphere-1.3M", 0, 8, 0}));
  }
  return v;
}

/// The surface-roughness row (generated rows only): one bumpy icosphere of 327,680 triangles, smooth and roughened
/// by 0.2 and 0.5 mean edge lengths. Silhouette cones pay for every fold of the surface as seen from the apex; rays
/// do not.
std::vector<ScalingScene> roughnessScenes(const BenchConfig& config) {
  if (!config.scalingGenerated) return {};
  return {reduced(config, {"bumpy-sphere-327k", 0, 7, 0}),
          reduced(config, {"bumpy-sphere-327k-rough-0.2", 0, 7, 0.2}),
          reduced(config, {"bumpy-sphere-327k-rough-0.5", 0, 7, 0.5})};
}

/// One scaling run of `scene`: made, scored against `ref` when given, kept in `results` without its pixels.
BenchRun scalingRun(Runner& runner, Scene& scene, const std::string& name, const RunSpec& spec,
                    const std::optional<BenchRun>& ref, BenchResults& results) {
  BenchRun run = runner.run(scene, name, spec);
  run.group = "scaling";
  run.scored = ref.has_value();
  if (ref) score(run, ref->pixels);
  run.pixels = Image();
  results.runs.push_back(run);
  return run;
}

/// One scaling or roughness row: cone (fixed buffer) and rays (fixed samples); a generated mesh is also scored
/// against a reference, with rays at 1024 and 2048 samples beside.
ScalingRow measureScaling(const BenchConfig& config, Runner& runner, const ScalingScene& s, BenchResults& results) {
  Scene scene = loadScalingScene(config, s);
  const std::string& name = s.name;
  runner.warmUp(scene);
  ScalingRow row;
  row.scene = name;
  row.triangles = scene.triangleCount();
  row.roughness = s.roughness;
  std::optional<BenchRun> ref;
  if (s.generated()) {
    RunSpec refSpec = sweepSpec(config, BenchKind::Shadows, config.referenceShadowSamples, "reference");
    refSpec.label = fmt::format("scaling: reference, {} shadow samples", config.referenceShadowSamples);
    ref = runner.run(scene, name, refSpec);
  }
  RunSpec cone;
  cone.mode = "cone";
  cone.shadows = ShadowMode::Cone;
  cone.coneBuffer = config.scalingConeBuffer;
  cone.buffer = config.scalingConeBuffer;
  cone.label = fmt::format("scaling: cone buffer {}, {} triangles", cone.coneBuffer, row.triangles);
  const BenchRun c = scalingRun(runner, scene, name, cone, ref, results);
  row.coneSeconds = c.seconds;
  row.coneSetupSeconds = c.setupSeconds;
  row.primitivesPerCone = c.primitivesPerCone;
  row.edgesPerCone = c.edgesPerCone;
  std::vector<int> samples = {config.scalingRaySamples};
  if (ref) samples.insert(samples.end(), std::begin(kScalingSweep), std::end(kScalingSweep));
  for (const int n : samples) {
    RunSpec rays = sweepSpec(config, BenchKind::Shadows, n, "rays");
    rays.label = fmt::format("scaling: rays {} shadow samples, {} triangles", n, row.triangles);
    const BenchRun r = scalingRun(runner, scene, name, rays, ref, results);
    if (n == config.scalingRaySamples) {
      row.raySeconds = r.seconds;
      row.raySetupSeconds = r.setupSeconds;
    }
    if (ref) row.raySweep.push_back({n, r.seconds, r.rmse});
  }
  if (ref) {
    row.coneRmse = c.rmse;
    row.equalQuality = equalQualitySpeedup(row.raySweep, c.seconds, c.rmse);
    row.equalQualityBracket = bracketedEqualQuality(row.raySweep, c.seconds, c.rmse);
  }
  return row;
}

/// The scaling row (triangle counts from 200 to 1.3M) with its power-law exponent, and the roughness row.
void scalingRow(const BenchConfig& config, Runner& runner, BenchResults& results) {
  for (const ScalingScene& s : scalingScenes(config))
    results.scaling.push_back(measureScaling(config, runner, s, results));
  for (const ScalingScene& s : roughnessScenes(config))
    results.roughness.push_back(measureScaling(config, runner, s, results));
  std::vector<double> x, y;
  for (const ScalingRow& r : results.scaling)
    if (r.coneSeconds > 0) {
      x.push_back(std::log(double(r.triangles)));
      y.push_back(std::log(r.coneSeconds));
    }
  if (x.size() >= 2) results.scalingExponent = leastSquaresSlope(x, y);
}

}  // namespace

BenchResults runBench(const BenchConfig& configIn) {
  const auto start = Clock::now();
  BenchResults results;
  results.config = configIn;
  BenchConfig& config = results.config;
  if (config.scenes.empty()) config.scenes = suiteScenes(config.suite);
  // Every scene file is validated before anything is created or rendered: a bad last scene must not cost the
  // earlier scenes' render time, nor leave an output folder behind.
  for (const BenchScene& info : config.scenes)
    (void)loadSceneFile((fs::path(config.scenesDir) / (info.name + ".json")).string());
  prepareOutDir(config.outDir);

  const int perScene = 1 + static_cast<int>(config.sweep.size() + config.coneBuffers.size()) + 2;
  int total = perScene * static_cast<int>(config.scenes.size());
  if (config.scaling) {
    for (const ScalingScene& s : scalingScenes(config)) total += s.runs();
    for (const ScalingScene& s : roughnessScenes(config)) total += s.runs();
  }
  Runner runner(config, results, total);
  for (const BenchScene& info : config.scenes) benchScene(config, runner, info, results);
  if (config.scaling) scalingRow(config, runner, results);

  results.targets = evaluateTargets(results);
  writePlots(results);
  results.wallSeconds = std::chrono::duration<double>(Clock::now() - start).count();
  writeResultsJson(results, (fs::path(config.outDir) / "results.json").string());
  writeReport(results, (fs::path(config.outDir) / "report.md").string());
  return results;
}

}  // namespace ct
