// results.json, report.md and the target checks of `conetrace bench`.
#include "bench/bench_report.h"

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "bench/bench_math.h"
#include "io/atomic_file.h"

namespace ct {
namespace {

using Json = nlohmann::ordered_json;

Json optionalNumber(std::optional<double> v) { return v && std::isfinite(*v) ? Json(*v) : Json(nullptr); }
Json optionalInt(std::optional<int> v) { return v ? Json(*v) : Json(nullptr); }

const BenchRun* findRun(const BenchResults& r, const std::string& scene, const std::string& mode,
                        std::optional<int> samples) {
  for (const BenchRun& run : r.runs)
    if (run.group == "paper" && run.scene == scene && run.mode == mode && (!samples || run.samples == samples))
      return &run;
  return nullptr;
}

std::string cpuModel() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) {
      const size_t colon = line.find(':');
      if (colon != std::string::npos) return line.substr(colon + 2);
    }
  return "unknown CPU";
}

std::string ratio(double v) { return std::isfinite(v) ? fmt::format("{:.2f}x", v) : "inf"; }

}  // namespace

const ConeFigures* headlineFigures(const SceneSummary& s, int headlineBuffer) {
  const ConeFigures* best = nullptr;
  for (const ConeFigures& f : s.cones)
    if (!best || f.buffer == headlineBuffer) best = &f;
  return best;
}

std::string speedupText(const ConeFigures& f) {
  return f.speedupIsLowerBound ? fmt::format("more than {:.1f}x", f.equalQualitySpeedup)
                               : fmt::format("{:.1f}x", f.equalQualitySpeedup);
}

namespace {

std::string modelSpeedupText(const ConeFigures& f) {
  return f.modelEqualQuality ? fmt::format("{:.1f}x ({:.0f} samples)", f.modelEqualQuality->speedup,
                                           f.modelEqualQuality->samples)
                             : std::string("- (no estimate: the sweep's error is not noise falling as 1/n, or the "
                                           "cone's is within the reference's own noise)");
}

const BenchRun* findCone(const BenchResults& results, const std::string& scene, int buffer) {
  for (const BenchRun& r : results.runs)
    if (r.scene == scene && r.mode == "cone" && r.buffer == buffer) return &r;
  return nullptr;
}

/// Why an equal-quality target was not reached, from what was measured.
std::string speedupWhy(const BenchResults& results, const SceneSummary& s, const ConeFigures& f) {
  const BenchRun* cone = findCone(results, s.scene, f.buffer);
  if (f.speedupIsLowerBound)
    return fmt::format("No distributed-ray run of the sweep (up to {} samples) reaches the cone's RMSE ({:.5f}), so only "
                       "a lower bound is measured. A longer sweep would settle it, but only down to the reference's own "
                       "noise, which a sweep run cannot beat.",
                       results.config.sweep.empty() ? 0 : results.config.sweep.back(), f.rmse);
  if (s.info.kind == BenchKind::Glossy && cone)
    return fmt::format("Each glossy pixel traces {:.1f} cones (the reflection cone, a secondary cone per shading cell "
                       "and glossy object it sees, and a shadow cone for every shading cell of every reflection "
                       "buffer), and the exact highlights of the lights integrate the lobe over each light's cap at "
                       "every pixel of a secondary cone's cell (on glossy.json about half of the instructions, a "
                       "third in the lobe-over-cap rule itself, measured with callgrind); "
                       "distributed rays with MIS find the light by light sampling at two rays per glossy sample.",
                       cone->conesPerPixel);
  return cone ? fmt::format("{:.1f} primitives drawn per cone.", cone->primitivesPerCone) : std::string();
}

}  // namespace

namespace {

const ScalingRow* scalingRowOf(const BenchResults& results, const std::string& scene) {
  for (const ScalingRow& r : results.scaling)
    if (r.scene == scene) return &r;
  return nullptr;
}

/// A scaling row's equal-quality speed-up: interpolated between the ray runs that bracket the cone's RMSE,
/// "23.6x (13.3x at 1024 rays, 25.9x at 2048)"; else by the sweep's rule, "14.2x (64 rays)" or "more than 26.0x"
/// when no ray run reached it.
std::string scalingSpeedupText(const ScalingRow& r) {
  if (r.equalQualityBracket) {
    const BracketedEqualQuality& b = *r.equalQualityBracket;
    return fmt::format("{:.1f}x ({:.1f}x at {} rays, {:.1f}x at {})", b.speedup, b.below.speedup,
                       b.below.samples.value_or(0), b.above.speedup, b.above.samples.value_or(0));
  }
  if (!r.equalQuality) return "-";
  const EqualQuality& q = *r.equalQuality;
  return q.lowerBound ? fmt::format("more than {:.1f}x", q.speedup)
                      : fmt::format("{:.1f}x ({} rays)", q.speedup, q.samples.value_or(0));
}

/// The equal-quality target at a million triangles and more (issue 9).
constexpr size_t kMillion = 1000000;
constexpr double kMillionSpeedup = 16;

/// Issue 9's equal-quality target on the scaling rows of a million triangles and more, judged by the interpolated
/// figure where ray runs bracket the cone's RMSE; where none reaches it, by the bound, which counts when it is
/// itself above the target. Where the fewest rays already reach it, their figure is only an upper bound: met never.
void millionTrianglesTarget(const BenchResults& results, std::vector<TargetCheck>& out) {
  for (const ScalingRow& row : results.scaling) {
    if (!row.equalQuality || row.triangles < kMillion) continue;
    const EqualQuality& q = *row.equalQuality;
    TargetCheck t{fmt::format("scaling: {} ({} triangles): equal-quality speed-up, cone {} against rays", row.scene,
                              row.triangles, results.config.scalingConeBuffer),
                  fmt::format("> {:.0f}x", kMillionSpeedup), scalingSpeedupText(row), "", ""};
    if (row.equalQualityBracket) {
      t.status = row.equalQualityBracket->speedup > kMillionSpeedup ? "met" : "missed";
    } else if (q.lowerBound) {
      t.status = q.speedup > kMillionSpeedup ? "met" : "lower bound below target";
    } else {
      t.status = q.speedup > kMillionSpeedup ? "not measured" : "missed";
      t.measured = fmt::format("at most {:.1f}x (the fewest rays, {}, already reach the cone's RMSE)", q.speedup,
                               q.samples.value_or(0));
    }
    if (t.status != "met") t.why = fmt::format("{:.1f} edges per cone", row.edgesPerCone);
    out.push_back(t);
  }
}

/// Issue 9's targets: cone time at 235k vs 3,674 triangles, the equal-quality speed-up at 235k and 1.3M triangles.
void scalingTargets(const BenchResults& results, std::vector<TargetCheck>& out) {
  if (results.scaling.size() < 2) return;
  const ScalingRow* lo = scalingRowOf(results, "bunny-full");
  const ScalingRow* hi = scalingRowOf(results, "bunny-235k");
  if (!lo || !hi) {
    lo = &results.scaling.front();
    hi = &results.scaling.back();
  }
  const double r = lo->coneSeconds > 0 ? hi->coneSeconds / lo->coneSeconds : INFINITY;
  out.push_back({fmt::format("scaling: cone time at {} vs {} triangles", hi->triangles, lo->triangles), "<= 3x",
                 fmt::format("{} ({} vs {})", ratio(r), formatDuration(hi->coneSeconds), formatDuration(lo->coneSeconds)),
                 hi->triangles >= 50000 && r <= 3.0 ? "met" : "missed",
                 fmt::format("Dense meshes are drawn by silhouette edges: {:.1f} triangles and {:.1f} edges per cone at {} "
                             "triangles, {:.1f} and {:.1f} at {}; the edge search itself still visits the nodes along "
                             "the silhouette within the guard frustum (and where it crosses the escape plane).",
                             lo->primitivesPerCone, lo->edgesPerCone, lo->triangles, hi->primitivesPerCone,
                             hi->edgesPerCone, hi->triangles)});
  if (out.back().status == "met") out.back().why.clear();
  if (results.scalingExponent)
    out.push_back({"scaling: power-law exponent of cone time vs triangles", "<= 0.5",
                   fmt::format("{:.2f}", *results.scalingExponent), *results.scalingExponent <= 0.5 ? "met" : "missed",
                   *results.scalingExponent <= 0.5 ? "" : "See the scaling table: edges per cone and the search's node visits."});
  millionTrianglesTarget(results, out);
  for (const ScalingRow& row : results.scaling) {
    const SweepPoint* rays1024 = row.rayRun(1024);
    if (!row.coneRmse || !row.rayRun(results.config.scalingRaySamples) || !rays1024) continue;
    const bool faster = row.coneSeconds < row.raySeconds, better = *row.coneRmse <= rays1024->rmse;
    out.push_back({fmt::format("scaling: {} ({} triangles): cone {} vs rays {}", row.scene, row.triangles,
                               results.config.scalingConeBuffer, results.config.scalingRaySamples),
                   "faster, RMSE <= 1024 rays'",
                   fmt::format("{} vs {}; RMSE {:.5f} vs {:.5f} (1024 rays, {})", formatDuration(row.coneSeconds),
                               formatDuration(row.raySeconds), *row.coneRmse, rays1024->rmse,
                               formatDuration(rays1024->seconds)),
                   faster && better ? "met" : "missed",
                   faster && better ? "" : fmt::format("{:.1f} edges and {:.1f} triangles per cone", row.edgesPerCone,
                                                       row.primitivesPerCone)});
  }
}

}  // namespace

std::vector<TargetCheck> evaluateTargets(const BenchResults& results) {
  std::vector<TargetCheck> out;
  const int hb = results.config.headlineConeBuffer;
  for (const SceneSummary& s : results.summaries) {
    const ConeFigures* f = headlineFigures(s, hb);
    const std::optional<double> targetSpeedup = s.info.targetSpeedup;
    if (targetSpeedup) {
      TargetCheck t;
      t.name = fmt::format("{}: equal-quality speed-up (cone buffer {})", s.scene, hb);
      t.target = fmt::format(">= {:.0f}x", *targetSpeedup);
      if (s.info.kind == BenchKind::Glossy) t.target += " with RMSE at or below 64 glossy rays";
      if (!f) {
        t.measured = "no cone run";
        t.status = "not measured";
      } else if (!s.coneNote.empty()) {
        t.measured = fmt::format("cone reflections not implemented (the stand-in run gives {}; not counted)",
                                 speedupText(*f));
        t.status = "not measured";
      } else {
        // By the noise model where it has an estimate (it neither rounds up to a sweep point nor stops at the
        // sweep's end); else by the sweep's rule, where a lower bound at or above the target still proves it.
        const bool byModel = f->modelEqualQuality.has_value();
        bool met = (byModel ? f->modelEqualQuality->speedup : f->equalQualitySpeedup) >= *targetSpeedup;
        t.measured = speedupText(*f);
        if (f->equalQualitySamples) t.measured += fmt::format(" (rays need {} samples)", *f->equalQualitySamples);
        t.measured += "; by the noise model " + modelSpeedupText(*f);
        if (s.info.kind == BenchKind::Glossy) {
          const BenchRun* r64 = findRun(results, s.scene, "rays", 64);
          if (!r64) {
            t.measured += "; no 64-glossy-ray run in the sweep";
            met = false;
          } else {
            t.measured += fmt::format("; cone RMSE {:.5f} vs 64 glossy rays {:.5f}", f->rmse, r64->rmse);
            met = met && f->rmse <= r64->rmse;
          }
        }
        t.status = met ? "met" : (f->speedupIsLowerBound && !byModel ? "lower bound below target" : "missed");
        if (!met) t.why = speedupWhy(results, s, *f);
      }
      out.push_back(t);
    }
    // Issue 6's cost against hard shadows: the paper's diffuse scenes.
    if (s.info.paper && s.info.kind == BenchKind::Shadows && f && f->costVsHard) {
      const BenchRun* cone = findCone(results, s.scene, f->buffer);
      const bool met = *f->costVsHard <= 3.0;
      out.push_back({fmt::format("{}: cone soft shadows vs hard shadows (time)", s.scene), "<= 3x",
                     fmt::format("{:.2f}x ({} vs {})", *f->costVsHard, formatDuration(f->seconds),
                                 formatDuration(s.hardSeconds.value_or(0))),
                     met ? "met" : "missed",
                     met || !cone ? ""
                                  : fmt::format("A hard shadow is one Embree ray (tens of ns). A cone sets up its view, walks "
                                                "the cone BVH, draws what it meets into a {0}x{0} buffer ({1:.1f} "
                                                "primitives per cone here, each clipped, projected and scan-converted) "
                                                "and, when partly covered, sums the buffer's weights.",
                                                f->buffer, cone->primitivesPerCone)});
    }
  }
  scalingTargets(results, out);
  return out;
}

namespace {

/// results.json's "runs": every render the bench made, with its settings, time and scores.
Json runsJson(const BenchResults& results) {
  Json runs = Json::array();
  for (const BenchRun& r : results.runs) {
    Json o;
    o["scene"] = r.scene;
    o["group"] = r.group;
    o["mode"] = r.mode;
    o["label"] = r.label;
    o["samples"] = optionalInt(r.samples);
    o["buffer"] = optionalInt(r.buffer);
    o["seconds"] = r.seconds;
    o["rmse"] = r.scored ? Json(r.rmse) : Json(nullptr);
    o["ssim"] = r.scored ? Json(r.ssim) : Json(nullptr);
    o["blurred_rmse"] = r.scored ? Json(r.blurredRmse) : Json(nullptr);
    o["block_p99"] = r.scored ? Json(r.blockP99) : Json(nullptr);
    o["block_max"] = r.scored ? Json(r.blockMax) : Json(nullptr);
    o["cones_per_pixel"] = r.conesPerPixel;
    o["primitives_per_cone"] = r.primitivesPerCone;
    o["edges_per_cone"] = r.edgesPerCone;
    o["fallbacks_per_cone"] = r.fallbacksPerCone;
    o["shadows"] = r.shadows;
    o["reflections"] = r.reflections;
    o["shadow_samples"] = r.shadowSamples;
    o["glossy_samples"] = r.glossySamples;
    o["cone_buffer"] = r.coneBuffer;
    o["setup_seconds"] = r.setupSeconds;
    o["repeats"] = r.repeats;
    o["cached"] = r.cached;
    o["image"] = r.image.empty() ? Json(nullptr) : Json(r.image);
    runs.push_back(o);
  }
  return runs;
}

/// results.json's "summary": per scene the derived figures (speed-ups, equal-time errors) and its pictures.
Json summaryJson(const BenchResults& results) {
  const BenchConfig& c = results.config;
  Json summary = Json::object();
  for (const SceneSummary& s : results.summaries) {
    Json o;
    o["figure"] = s.info.figure;
    o["paper"] = s.info.paper ? Json{{"distributed", s.info.paper->rays},
                                     {"cone", s.info.paper->cone},
                                     {"ratio", s.info.paper->ratio}}
                              : Json(nullptr);
    o["sweep_varies"] = s.sweepVaries;
    o["sweep_fixed"] = s.sweepFixed;
    o["cone_note"] = s.coneNote.empty() ? Json(nullptr) : Json(s.coneNote);
    o["hard_seconds"] = optionalNumber(s.hardSeconds);
    const ConeFigures* h = headlineFigures(s, c.headlineConeBuffer);
    o["headline_buffer"] = h ? Json(h->buffer) : Json(nullptr);
    o["equal_quality_speedup"] = h ? optionalNumber(h->equalQualitySpeedup) : Json(nullptr);
    o["speedup_is_lower_bound"] = h ? Json(h->speedupIsLowerBound) : Json(nullptr);
    o["equal_quality_speedup_model"] =
        h && h->modelEqualQuality ? Json(h->modelEqualQuality->speedup) : Json(nullptr);
    o["equal_time_error_ratio"] = h ? optionalNumber(h->equalTimeErrorRatio) : Json(nullptr);
    o["cone_vs_hard"] = h ? optionalNumber(h->costVsHard) : Json(nullptr);
    o["equal_time_samples"] = optionalInt(s.equalTimeSamples);
    Json cones = Json::array();
    for (const ConeFigures& f : s.cones) {
      cones.push_back({{"buffer", f.buffer},
                       {"mode", f.mode},
                       {"seconds", f.seconds},
                       {"rmse", f.rmse},
                       {"equal_quality_speedup", optionalNumber(f.equalQualitySpeedup)},
                       {"speedup_is_lower_bound", f.speedupIsLowerBound},
                       {"equal_quality_samples", optionalInt(f.equalQualitySamples)},
                       {"equal_quality_speedup_model",
                        f.modelEqualQuality ? Json(f.modelEqualQuality->speedup) : Json(nullptr)},
                       {"equal_quality_samples_model",
                        f.modelEqualQuality ? Json(f.modelEqualQuality->samples) : Json(nullptr)},
                       {"equal_time_error_ratio", optionalNumber(f.equalTimeErrorRatio)},
                       {"equal_time_extrapolated", f.equalTimeExtrapolated},
                       {"cone_vs_hard", optionalNumber(f.costVsHard)}});
    }
    o["cones"] = cones;
    o["compare_image"] = s.compareImage;
    o["heatmap_image"] = s.heatmapImage;
    o["crop_image"] = s.cropImage;
    o["plot_image"] = s.plotImage.empty() ? Json(nullptr) : Json(s.plotImage);
    summary[s.scene] = o;
  }
  return summary;
}

/// One scaling or roughness row of results.json.
Json scalingRowJson(const ScalingRow& r, const BenchConfig& c) {
  Json o = {{"scene", r.scene},
            {"triangles", r.triangles},
            {"cone_buffer", c.scalingConeBuffer},
            {"cone_seconds", r.coneSeconds},
            {"primitives_per_cone", r.primitivesPerCone},
            {"edges_per_cone", r.edgesPerCone},
            {"ray_samples", c.scalingRaySamples},
            {"rays_seconds", r.raySeconds},
            {"cone_setup_seconds", r.coneSetupSeconds},
            {"rays_setup_seconds", r.raySetupSeconds},
            {"roughness", r.roughness}};
  if (r.coneRmse) o["cone_rmse"] = *r.coneRmse;
  if (const SweepPoint* rays = r.rayRun(c.scalingRaySamples)) o["rays_rmse"] = rays->rmse;
  if (const SweepPoint* rays1024 = r.rayRun(1024)) {
    o["rays1024_rmse"] = rays1024->rmse;
    o["rays1024_seconds"] = rays1024->seconds;
  }
  if (!r.raySweep.empty()) {
    Json sweep = Json::array();
    for (const SweepPoint& p : r.raySweep)
      sweep.push_back({{"samples", p.samples}, {"seconds", p.seconds}, {"rmse", p.rmse}});
    o["ray_sweep"] = sweep;
  }
  if (r.equalQuality) {
    o["equal_quality_speedup"] = r.equalQuality->speedup;
    o["equal_quality_lower_bound"] = r.equalQuality->lowerBound;
    o["equal_quality_samples"] = r.equalQuality->samples ? Json(*r.equalQuality->samples) : Json(nullptr);
  }
  if (r.equalQualityBracket) {
    const BracketedEqualQuality& b = *r.equalQualityBracket;
    o["equal_quality_interpolated"] = b.speedup;
    o["equal_quality_bracket"] = {{"below", b.below.speedup}, {"below_samples", b.below.samples.value_or(0)},
                                  {"above", b.above.speedup}, {"above_samples", b.above.samples.value_or(0)}};
  }
  return o;
}

/// results.json's "scaling" (the cone and ray runs per triangle count) or "roughness".
Json scalingJson(const std::vector<ScalingRow>& rows, const BenchConfig& c) {
  Json out = Json::array();
  for (const ScalingRow& r : rows) out.push_back(scalingRowJson(r, c));
  return out;
}

}  // namespace

void writeResultsJson(const BenchResults& results, const std::string& path) {
  const BenchConfig& c = results.config;
  Json j;
  j["suite"] = c.suite;
  j["quick"] = c.quick;
  j["width"] = c.width;
  j["height"] = results.height;
  j["spp"] = 1;
  j["threads"] = results.threads;
  j["cpu"] = cpuModel();
  j["wall_seconds"] = results.wallSeconds;
  j["reference"] = {{"shadow_samples", c.referenceShadowSamples}, {"glossy_samples", c.referenceGlossySamples}};
  j["timing"] = fmt::format("render seconds from the renderer's timer (setup excluded), after one untimed warm-up "
                            "render per scene; runs under {} s rendered twice, minimum kept",
                            c.shortRunSeconds);
  j["runs"] = runsJson(results);
  j["summary"] = summaryJson(results);
  j["scaling"] = scalingJson(results.scaling, results.config);
  j["roughness"] = scalingJson(results.roughness, results.config);
  if (results.scalingExponent) j["scaling_exponent"] = *results.scalingExponent;
  Json targets = Json::array();
  for (const TargetCheck& t : results.targets)
    targets.push_back(
        {{"name", t.name}, {"target", t.target}, {"measured", t.measured}, {"status", t.status}, {"why", t.why}});
  j["targets"] = targets;
  j["skipped"] = results.skipped;
  j["plot_note"] = results.plotNote.empty() ? Json(nullptr) : Json(results.plotNote);
  writeTextFileAtomically(path, j.dump(2) + "\n");
}

namespace {

/// The table of headline figures: beside the paper's times when a scene has them (paper suite), else cone
/// against rays alone (lights suite).
void summaryTable(const BenchResults& results, std::ostringstream& md) {
  const int hb = results.config.headlineConeBuffer;
  const bool paper = std::any_of(results.summaries.begin(), results.summaries.end(),
                                 [](const SceneSummary& s) { return s.info.paper.has_value(); });
  md << (paper ? "## The paper's table beside ours\n\n"
               "Paper times are Brandt's (distributed ray tracing vs cone tracing, their machine and image size); "
               "ours are one run on this machine. "
               : "## Cone against distributed rays\n\nOne run on this machine. ");
  md << "*Equal-quality speed-up* = time of the cheapest distributed-ray run whose RMSE is "
        "at or below the cone run's, divided by the cone time (\"more than\" = no sweep run got there: a lower "
        "bound from the slowest run). *Equal-time error ratio* = RMSE of distributed rays at the cone's time "
        "(log-log interpolation of the sweep) / cone RMSE; above 1 means the cone image is better at equal time.\n\n";
  md << fmt::format("| Scene | {}Cone run (buffer {}) | Cone time | Cone RMSE | Rays at that RMSE | Equal-quality "
                    "speed-up | Equal-time error ratio | Cone / hard |\n|---|{}---|---|---|---|---|---|---|\n",
                    paper ? "Paper: distributed | Paper: cone | Paper ratio | " : "", hb, paper ? "---|---|---|" : "");
  for (const SceneSummary& s : results.summaries) {
    const ConeFigures* f = headlineFigures(s, hb);
    if (!f) continue;
    const std::string raysAt =
        f->equalQualitySamples ? fmt::format("{} samples", *f->equalQualitySamples) : std::string("none in sweep");
    std::string paperCells;
    if (paper)
      paperCells = s.info.paper ? fmt::format("{} | {} | {:.1f}x | ", s.info.paper->rays, s.info.paper->cone,
                                              s.info.paper->ratio)
                                : "- | - | - | ";
    md << fmt::format("| {} ({}) | {}{} | {} | {:.5f} | {} | {} | {}{} | {} |\n", s.scene, s.info.figure, paperCells,
                      s.coneNote.empty() ? "cone" : "**stand-in** (cone shadows + ray reflections)",
                      formatDuration(f->seconds), f->rmse, raysAt, speedupText(*f), ratio(f->equalTimeErrorRatio),
                      f->equalTimeExtrapolated ? " (extrapolated)" : "", f->costVsHard ? ratio(*f->costVsHard) : "-");
  }
}

/// The targets of issues 6 and 10 (paper scenes, the glossy inter-reflection scene) and issue 9 (scaling row); a
/// suite without any says so.
void targetsSection(const BenchResults& results, std::ostringstream& md) {
  md << "\n## Targets\n\n";
  if (results.targets.empty()) {
    md << "No target applies to these scenes: the paper's (issue 6) and the scaling row's (issue 9) belong to the "
          "paper suite; issue 13 asks for the figures above, cone against rays at equal quality and equal time.\n";
    return;
  }
  md << "Issue 6's for the paper's scenes, issue 10's for the glossy scenes' speed-up, issue 9's for the scaling "
        "row.\n\n"
        "| Target | Goal | Measured | Status | Why, where not met |\n|---|---|---|---|---|\n";
  for (const TargetCheck& t : results.targets)
    md << fmt::format("| {} | {} | {} | **{}** | {} |\n", t.name, t.target, t.measured, t.status, t.why);
  const long missed = std::count_if(results.targets.begin(), results.targets.end(),
                                    [](const TargetCheck& t) { return t.status != "met"; });
  md << fmt::format("\n{} of {} targets met; {} missed or not measured.\n", results.targets.size() - missed,
                    results.targets.size(), missed);
}

/// The report's section of one scene: its pictures, its runs and its cone figures.
void sceneSection(const BenchResults& results, const SceneSummary& s, std::ostringstream& md) {
  const int hb = results.config.headlineConeBuffer;
  md << fmt::format("\n## {} ({})\n\n", s.scene, s.info.figure);
  md << fmt::format("The sweep varies `{}`; {}.\n\n", s.sweepVaries, s.sweepFixed);
  if (!s.coneNote.empty()) md << "> " << s.coneNote << "\n\n";
  const ConeFigures* f = headlineFigures(s, hb);
  const BenchRun* eq = findRun(results, s.scene, "rays-equal-time", std::nullopt);
  if (!s.compareImage.empty() && f && eq) {
    md << fmt::format("![{0}: cone | rays at equal time | reference]({1})\n\n", s.scene, s.compareImage);
    md << fmt::format("*Left:* {} ({}, RMSE {:.5f}). *Middle:* distributed rays at equal time, {} {} samples "
                      "({}, RMSE {:.5f}). *Right:* the reference.\n\n",
                      s.coneNote.empty() ? fmt::format("cone, buffer {}", f->buffer) : "stand-in (cone shadows + ray reflections)",
                      formatDuration(f->seconds), f->rmse, *eq->samples,
                      s.info.kind == BenchKind::Glossy ? "glossy" : "shadow", formatDuration(eq->seconds), eq->rmse);
    md << fmt::format("![{} error heatmaps]({})\n\n*Luminance error against the reference, same colour scale in "
                      "both (black = none, red = the larger of the two 99th percentiles). Left: cone; right: rays "
                      "at equal time.*\n\n",
                      s.scene, s.heatmapImage);
    if (!s.cropImage.empty())
      md << fmt::format("![{} floor reflections]({})\n\n*The floor's reflections zoomed: cone, rays at equal time, "
                        "reference.*\n\n",
                        s.scene, s.cropImage);
  }
  if (!s.plotImage.empty())
    md << fmt::format("![{} RMSE against time]({})\n\n*RMSE against render time, log-log: the distributed-ray "
                      "sweep (line), cone runs and the hard-shadow run (points). Lower-left is better.*\n\n",
                      s.scene, s.plotImage);
  md << "| Run | Samples / buffer | Seconds | RMSE | RMSE after 2-px blur | 8x8 blocks p99 / worst | SSIM | "
        "Timed renders |\n|---|---|---|---|---|---|---|---|\n";
  for (const BenchRun& r : results.runs) {
    if (r.scene != s.scene || r.group != "paper") continue;
    const std::string sb = r.buffer ? fmt::format("buffer {}", *r.buffer)
                                    : (r.samples ? std::to_string(*r.samples) : std::string("-"));
    md << fmt::format("| {} | {} | {:.4f}{} | {:.5f} | {:.5f} | {:.1f} % / {:.1f} % | {:.4f} | {} |\n", r.label, sb,
                      r.seconds, r.cached ? " (cached)" : "", r.rmse, r.blurredRmse, 100 * r.blockP99,
                      100 * r.blockMax, r.ssim, r.repeats);
  }
  if (!s.cones.empty()) {
    md << "\n| Cone buffer | Seconds | RMSE | Equal-quality speed-up | By the noise model | Equal-time error ratio | "
          "Cone / hard |\n|---|---|---|---|---|---|---|\n";
    for (const ConeFigures& cf : s.cones)
      md << fmt::format("| {} | {:.4f} | {:.5f} | {} | {} | {}{} | {} |\n", cf.buffer, cf.seconds, cf.rmse,
                        speedupText(cf), modelSpeedupText(cf), ratio(cf.equalTimeErrorRatio),
                        cf.equalTimeExtrapolated ? " (extrap.)" : "", cf.costVsHard ? ratio(*cf.costVsHard) : "-");
    md << "\n*Equal-quality speed-up: the cheapest sweep run at or below the cone's RMSE. By the noise model: the "
          "rays' error taken as noise alone (E[rmse^2] = V (1/n + 1/n_ref), V from the sweep's largest run) and the "
          "cone's as a bias plus the reference's noise, which gives the samples the rays need between and beyond the "
          "sweep's points.*\n";
  }
}

/// One line of the scaling or roughness table.
std::string scalingTableRow(const ScalingRow& r) {
  std::string rmse = "-";
  if (r.coneRmse) {
    rmse = fmt::format("{:.5f}", *r.coneRmse);
    for (const SweepPoint& p : r.raySweep) rmse += fmt::format(" / {:.5f} ({})", p.rmse, p.samples);
  }
  return fmt::format("| {} | {} | {:.4f} | {:.1f} | {:.1f} | {:.4f} | {} | {} | {:.3f} / {:.3f} s |\n", r.scene,
                     r.triangles, r.coneSeconds, r.primitivesPerCone, r.edgesPerCone, r.raySeconds, rmse,
                     scalingSpeedupText(r), r.coneSetupSeconds, r.raySetupSeconds);
}

/// A table of scaling rows: the header, then one line per row.
void scalingTable(const std::vector<ScalingRow>& rows, std::ostringstream& md) {
  md << "| Scene | Triangles | Cone seconds | Triangles / cone | Edges / cone | Rays seconds | RMSE cone / rays "
        "(samples) | Equal quality | Setup cone / rays |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const ScalingRow& r : rows) md << scalingTableRow(r);
}

/// The report's scaling table (cone against rays per triangle count), the fitted exponent and the roughness table.
void scalingSection(const BenchResults& results, std::ostringstream& md) {
  const BenchConfig& c = results.config;
  md << fmt::format("\n## Scaling with triangle count\n\nFixed quality: cone buffer {}, distributed rays {} shadow "
                    "samples. Generated rows (bunny-full refined; a bumpy icosphere) are scored against a {}-ray "
                    "reference, with runs of 1024 and 2048 rays beside. Setup (building the acceleration structures, "
                    "not in the render times) is that of the cone and the ray run. The equal-quality speed-up is the "
                    "time at which the rays' RMSE falls to the cone's, over the cone's time: interpolated in log-log "
                    "between the ray runs around it (their figures beside), else the time of the fewest rays reaching "
                    "it (\"more than\": none does).\n\n",
                    c.scalingConeBuffer, c.scalingRaySamples, c.referenceShadowSamples);
  scalingTable(results.scaling, md);
  if (results.scalingExponent)
    md << fmt::format("\nCone time grows as triangles^{:.2f} (least squares in log-log over the rows).\n",
                      *results.scalingExponent);
  if (results.roughness.empty()) return;
  md << "\n## Surface roughness\n\nOne bumpy icosphere in the bunny's place, smooth and with every vertex moved along "
        "its normal by up to 0.2 and 0.5 mean edge lengths (as scanned and photogrammetry meshes are rough at their "
        "triangles' scale). A silhouette cone draws every fold of the surface that it sees, so its cost follows the "
        "folds, not the triangles; the rays' does not. Same settings and columns as the scaling table (not in its "
        "exponent).\n\n";
  scalingTable(results.roughness, md);
}

}  // namespace

void writeReport(const BenchResults& results, const std::string& path) {
  const BenchConfig& c = results.config;
  std::ostringstream md;
  md << "# conetrace bench: cone tracing against distributed ray tracing\n\n";
  md << fmt::format("Suite `{}`{}, {}x{} pixels, 1 sample per pixel (pixel centres: primary visibility is identical "
                    "in every run, so the error is the shadow/reflection estimate's alone), {} threads on {}. "
                    "Wall time of the whole bench: {}.\n\n",
                    c.suite, c.quick ? " (quick)" : "", c.width, results.height, results.threads, cpuModel(),
                    formatDuration(results.wallSeconds));
  md << fmt::format("References: distributed rays with {} shadow samples and {} glossy samples, cached in "
                    "`reference/` and reused while the scene file, its meshes and the settings are unchanged. "
                    "Errors are RMSE (linear RGB) and SSIM against that reference. Times are the renderer's own "
                    "render time (acceleration-structure setup excluded), after one untimed warm-up render per "
                    "scene; {}.\n\n",
                    c.referenceShadowSamples, c.referenceGlossySamples,
                    c.shortRunSeconds > 0
                        ? fmt::format("runs under {} s were rendered twice and the faster kept", c.shortRunSeconds)
                        : std::string("each run was rendered once"));

  summaryTable(results, md);
  targetsSection(results, md);

  for (const SceneSummary& s : results.summaries) sceneSection(results, s, md);
  if (!results.scaling.empty()) scalingSection(results, md);
  if (!results.skipped.empty()) {
    md << "\n## Runs not made\n\n";
    for (const std::string& s : results.skipped) md << "- " << s << "\n";
  }
  if (!results.plotNote.empty()) md << "\n## Plots\n\n" << results.plotNote << "\n";
  md << "\nAll run images are in `images/`; the numbers are in `results.json`.\n";
  writeTextFileAtomically(path, md.str());
}

}  // namespace ct
