// The paper-table harness behind `conetrace bench`: renders each paper scene as a reference, a distributed-ray
// sweep, cone runs and a hard-shadow run, measures time and error, derives the equal-quality speed-up and
// writes results.json, report.md and the pictures. A library so that tests can run it at a tiny size.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "bench/bench_math.h"
#include "io/image.h"

namespace ct {

/// What the sweep of a scene varies: shadow rays (diffuse scenes) or glossy rays (glossy scenes).
enum class BenchKind { Shadows, Glossy };

/// A paper scene's own figures (Brandt, Figures 1, 8 and 10).
struct PaperFigures {
  std::string rays;          ///< the paper's distributed-ray time, as printed ("91 min")
  std::string cone;          ///< the paper's cone time ("19 min")
  double ratio = 0;          ///< rays / cone in seconds
};

/// One scene of a suite. Only paper scenes carry paper figures, and issue 6's cone <= 3x hard target applies to
/// their diffuse ones alone; any scene may carry an equal-quality speed-up target.
struct BenchScene {
  std::string name;          ///< "bunny": also the file stem (scenes/bunny.json) and the output prefix
  std::string figure;        ///< "Figure 1", or what the scene shows ("rectangle light")
  BenchKind kind = BenchKind::Shadows;
  std::optional<PaperFigures> paper;  ///< empty for the lights suite: no paper row, no paper target
  std::optional<double> targetSpeedup;  ///< equal-quality speed-up target (issues 6 and 10), if any
};

struct BenchConfig {
  std::string suite = "paper";
  bool quick = false;
  std::string scenesDir = "scenes";  ///< folder holding <name>.json and meshes/
  std::string outDir;                ///< results, report and pictures; created if missing
  int width = 320;                   ///< image width; height keeps each scene's aspect ratio
  int threads = 0;                   ///< 0 = all cores
  int referenceShadowSamples = 4096;
  int referenceGlossySamples = 4096;
  std::vector<int> sweep = {4, 8, 16, 32, 64, 128, 256, 512, 1024, 2048};  ///< ray counts of the distributed sweep
  std::vector<int> coneBuffers = {16, 32, 64};
  int headlineConeBuffer = 64;       ///< the cone run the targets and the pictures use
  int glossySweepShadowSamples = 64; ///< shadow rays held fixed while a glossy sweep varies glossy rays
  int glossyConeStandInSamples = 64; ///< glossy rays of the stand-in run when cone reflections are missing
  bool scaling = true;               ///< the triangle-count scaling row (bunny, bunny-full, bunny-dense)
  /// The scaling row's generated meshes (issue 9): bunny-full refined to 235,136 triangles and a bumpy sphere of
  /// 1,310,720, each scored against a reference with 64, 1024 and 2048 shadow rays beside the cone run; and the
  /// roughness row (a bumpy sphere of 327,680 triangles, smooth and roughened).
  bool scalingGenerated = true;
  /// Subdivision levels taken off every generated mesh (at least one level kept; names get "-reduced"): small
  /// versions of the generated rows for tests.
  int generatedLevelsLess = 0;
  int scalingConeBuffer = 64;
  int scalingRaySamples = 64;
  double shortRunSeconds = 2.0;      ///< runs faster than this are rendered twice and the minimum is kept
  std::string gnuplot = "gnuplot";   ///< the gnuplot executable; plots are skipped (and said so) when missing
  std::vector<BenchScene> scenes;    ///< empty = the suite's scenes
  /// Receives one progress line per run ("[3/27] bunny: rays 16 shadow samples"); empty = silent.
  std::function<void(const std::string&)> progress;

  /// The paper suite: full (320 wide, sweep 4..2048) or quick (160 wide, sweep 4..256).
  static BenchConfig paper(bool quick);
  /// A tiny configuration for smoke tests: 32 wide, references at 256 / 64 rays, sweep {4, 16}, buffers {16}.
  static BenchConfig tiny();
};

/// The scenes of a suite ("paper": three-spheres, bunny, glossy; "lights": bunny-quad, bunny-sun, the paper's
/// bunny under a rectangle light and a sun, issue 13, reported as cone against rays without targets). Throws
/// std::invalid_argument otherwise.
std::vector<BenchScene> suiteScenes(const std::string& suite);

/// One timed render.
struct BenchRun {
  std::string scene;
  std::string group = "paper";  ///< "paper" (scored against the scene's reference) or "scaling" (timed only)
  std::string mode;      ///< "reference", "rays", "cone", "hard", "rays-equal-time", "cone-shadows+ray-reflections"
  std::string label;     ///< human description ("rays, 16 shadow samples")
  std::string shadows, reflections;  ///< the renderer's modes
  int shadowSamples = 0, glossySamples = 0, coneBuffer = 0;
  std::optional<int> samples;  ///< the swept count: shadow samples, or glossy samples for glossy scenes
  std::optional<int> buffer;   ///< cone buffer resolution of cone runs
  double seconds = 0;          ///< render time (renderer's own timer, setup excluded), min over repeats
  double setupSeconds = 0;
  int repeats = 1;
  bool cached = false;         ///< a reference reused from the cache (seconds are from when it was made)
  bool scored = true;          ///< rmse/ssim are meaningful (false for scaling runs: no reference)
  double rmse = 0, ssim = 1;   ///< against the reference (0 and 1 for the reference itself)
  /// Blurred RMSE and 8x8-block relative errors against the reference (image_compare's structuredError).
  double blurredRmse = 0, blockP99 = 0, blockMax = 0;
  double conesPerPixel = 0;     ///< shadow and reflection cones traced, per pixel
  double primitivesPerCone = 0; ///< primitives drawn into cone buffers, per cone
  double edgesPerCone = 0;      ///< silhouette edges drawn into shadow cone buffers, per cone
  double fallbacksPerCone = 0;  ///< triangles of silhouette meshes drawn as triangles, per cone
  std::string image;           ///< PNG of the run, relative to outDir
  Image pixels;                ///< the render (not written to JSON)
};

/// Figures derived from one cone run against the scene's sweep and hard run.
struct ConeFigures {
  int buffer = 0;
  std::string mode;               ///< "cone" or the stand-in's mode
  double seconds = 0, rmse = 0;
  double equalQualitySpeedup = 0; ///< t(cheapest sweep run with rmse <= cone rmse) / t(cone), or a lower bound
  bool speedupIsLowerBound = false;  ///< no sweep run reached the cone's RMSE: "more than" speedup
  std::optional<int> equalQualitySamples;
  /// The same by the sweep's noise model (noiseModelSpeedup): between and beyond the sweep's points, the
  /// reference's own noise removed; empty where the reference cannot tell the cone's error.
  std::optional<ModelEqualQuality> modelEqualQuality;
  double equalTimeErrorRatio = 0; ///< rmse of rays interpolated log-log at the cone's time / cone rmse
  bool equalTimeExtrapolated = false;
  std::optional<double> costVsHard;  ///< t(cone) / t(hard)
};

struct SceneSummary {
  std::string scene;
  BenchScene info;
  std::string sweepVaries;       ///< "shadow_samples" or "glossy_samples"
  std::string sweepFixed;        ///< what is held fixed ("glossy reflections: none (diffuse scene)")
  std::vector<ConeFigures> cones;
  std::optional<double> hardSeconds;
  std::string coneNote;          ///< why cone runs are a stand-in, or empty
  std::string compareImage, heatmapImage, plotImage;  ///< relative to outDir; plot empty when skipped
  std::string cropImage;  ///< glossy scenes: the floor's reflections zoomed (cone | rays at equal time | reference)
  std::optional<int> equalTimeSamples;  ///< ray count of the equal-time picture
};

struct ScalingRow {
  std::string scene;
  size_t triangles = 0;
  double coneSeconds = 0, raySeconds = 0;
  double coneSetupSeconds = 0, raySetupSeconds = 0;  ///< acceleration-structure setup of each run (first render)
  double primitivesPerCone = 0;  ///< of the cone run: triangles (and other primitives) drawn per cone
  double edgesPerCone = 0;       ///< of the cone run: silhouette edges drawn per shadow cone
  double roughness = 0;          ///< the mesh roughened by this many mean edge lengths (roughen), or 0
  /// Generated rows only: the cone run's RMSE against the reference.
  std::optional<double> coneRmse;
  /// Generated rows only: the ray runs scored (ray samples, seconds, RMSE: the row's own, 1024 and 2048 samples), and
  /// the cone run's equal-quality speed-up against them (equalQualitySpeedup's rule).
  std::vector<SweepPoint> raySweep;
  /// The scored ray run of `samples` samples, or null.
  const SweepPoint* rayRun(int samples) const {
    for (const SweepPoint& p : raySweep)
      if (p.samples == samples) return &p;
    return nullptr;
  }
  std::optional<EqualQuality> equalQuality;
  /// The same interpolated between the ray runs that bracket the cone's RMSE, when they do.
  std::optional<BracketedEqualQuality> equalQualityBracket;
};

struct TargetCheck {
  std::string name, target, measured;
  std::string status;  ///< "met", "missed", "lower bound below target" or "not measured"
  std::string why;     ///< for a target not met: the mechanism, with the measured figures behind it
};

struct BenchResults {
  BenchConfig config;
  int height = 0;        ///< of the first scene (all paper scenes are 16:9)
  int threads = 1;
  std::vector<BenchRun> runs;
  std::vector<SceneSummary> summaries;
  std::vector<ScalingRow> scaling;
  std::vector<ScalingRow> roughness;  ///< one mesh smooth and roughened (generated rows only; not in the exponent)
  std::optional<double> scalingExponent;  ///< least-squares slope of log(cone seconds) against log(triangles)
  std::vector<std::string> skipped;  ///< runs not made, with the reason
  std::vector<TargetCheck> targets;
  std::string plotNote;              ///< why plots are missing, or empty
  double wallSeconds = 0;
};

/// Runs the suite and writes results.json, report.md and the pictures into config.outDir.
/// Throws std::runtime_error when outDir cannot be created or written (checked before any render), or a
/// SceneError for a bad scene file.
BenchResults runBench(const BenchConfig& config);

}  // namespace ct
