// The bench harness: its derived-figure maths on known answers, and a tiny end-to-end run (files and their
// structure only; no speeds are asserted).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "bench/bench.h"
#include "bench/bench_images.h"
#include "bench/bench_math.h"
#include "bench/bench_report.h"
#include "scene/scene_json.h"

namespace ct {
namespace {

namespace fs = std::filesystem;

// A sweep with RMSE ~ 1/sqrt(samples) and time ~ samples: rmse = 0.4 / sqrt(n), t = n / 100.
std::vector<SweepPoint> idealSweep() {
  std::vector<SweepPoint> s;
  for (int n : {4, 16, 64, 256}) s.push_back({n, n / 100.0, 0.4 / std::sqrt(double(n))});
  return s;
}

TEST(BenchMath, EqualQualityPicksCheapestRunAtOrBelowTheRmse) {
  const auto sweep = idealSweep();  // rmse: 0.2, 0.1, 0.05, 0.025
  const EqualQuality q = equalQualitySpeedup(sweep, 0.02, 0.06);
  EXPECT_FALSE(q.lowerBound);
  ASSERT_TRUE(q.samples.has_value());
  EXPECT_EQ(*q.samples, 64);
  EXPECT_DOUBLE_EQ(q.speedup, 0.64 / 0.02);
  // "At or below": an exact tie counts.
  EXPECT_EQ(*equalQualitySpeedup(sweep, 0.02, 0.1).samples, 16);
}

// Rays whose error is noise alone against a reference of 4096 samples, and a cone with a known bias: the noise
// model finds the samples the rays need to match the bias, between sweep points and beyond the last one.
TEST(BenchMath, NoiseModelRecoversTheSamplesThatMatchACone) {
  const double v = 0.01, nRef = 4096;
  std::vector<SweepPoint> sweep;
  for (int n : {64, 256, 1024, 2048}) sweep.push_back({n, n / 100.0, std::sqrt(v * (1.0 / n + 1.0 / nRef))});
  for (const double need : {300.0, 1500.0, 3000.0, 20000.0}) {
    const double coneRmse = std::sqrt(v / need + v / nRef), coneSeconds = 0.5;
    const std::optional<ModelEqualQuality> m = noiseModelSpeedup(sweep, coneSeconds, coneRmse, int(nRef));
    ASSERT_TRUE(m) << need;
    EXPECT_NEAR(m->samples, need, 1e-6 * need);
    EXPECT_NEAR(m->speedup, need / 100.0 / coneSeconds, 1e-6 * m->speedup);  // t = n / 100
  }
  // A fixed cost beside the samples' (t = 0.3 + n / 100): the time follows it, between and beyond the runs.
  std::vector<SweepPoint> fixedCost;
  for (const SweepPoint& p : sweep) fixedCost.push_back({p.samples, 0.3 + p.seconds, p.rmse});
  for (const double need : {300.0, 20000.0}) {
    const std::optional<ModelEqualQuality> m = noiseModelSpeedup(fixedCost, 0.5, std::sqrt(v / need + v / nRef), int(nRef));
    ASSERT_TRUE(m) << need;
    EXPECT_NEAR(m->speedup, (0.3 + need / 100.0) / 0.5, 1e-6 * m->speedup) << need;
  }
  // Times that a fixed cost and a cost per sample cannot explain (a negative fixed cost, no growth with n): time
  // proportional to n from the largest run.
  for (const double fixed : {-0.3, 0.0}) {
    std::vector<SweepPoint> odd;
    for (const SweepPoint& p : sweep) odd.push_back({p.samples, fixed == 0 ? 1.0 : fixed + p.seconds, p.rmse});
    EXPECT_FALSE(fitAffineTime(odd)) << fixed;
    const std::optional<ModelEqualQuality> m = noiseModelSpeedup(odd, 0.5, std::sqrt(v / 3000 + v / nRef), int(nRef));
    ASSERT_TRUE(m);
    EXPECT_NEAR(m->speedup, odd.back().seconds * 3000 / 2048 / 0.5, 1e-6 * m->speedup) << fixed;
  }
  // The fit itself: exact on an affine sweep, none for a single sample count.
  const std::optional<AffineTime> affine = fitAffineTime(fixedCost);
  ASSERT_TRUE(affine);
  EXPECT_NEAR(affine->fixed, 0.3, 1e-9);
  EXPECT_NEAR(affine->perSample, 0.01, 1e-12);
  EXPECT_FALSE(fitAffineTime({sweep.back(), sweep.back()}));
  // The bench's rule rounds up to the next sweep point (1500 -> 2048 samples); the model does not.
  EXPECT_EQ(*equalQualitySpeedup(sweep, 0.5, std::sqrt(v / 1500 + v / nRef)).samples, 2048);
  // A cone whose RMSE the reference's own noise explains: no estimate.
  EXPECT_FALSE(noiseModelSpeedup(sweep, 0.5, 0.9 * std::sqrt(v / nRef), int(nRef)));
  // A sweep whose error falls faster than noise (rmse ~ n^-0.75, as stratified shadow rays on a smooth penumbra):
  // the model does not apply.
  std::vector<SweepPoint> fast;
  for (int n : {256, 1024, 2048}) fast.push_back({n, n / 100.0, 0.1 * std::pow(double(n), -0.75)});
  EXPECT_FALSE(noiseModelSpeedup(fast, 0.5, 1e-4, int(nRef)));
  EXPECT_FALSE(noiseModelSpeedup({sweep.back()}, 0.5, 0.01, int(nRef)));  // one run cannot show the 1/n
  EXPECT_FALSE(noiseModelSpeedup({}, 0.5, 0.01, int(nRef)));
  EXPECT_THROW(noiseModelSpeedup(sweep, 0.0, 0.01, int(nRef)), std::invalid_argument);
  EXPECT_THROW(noiseModelSpeedup(sweep, 0.5, 0.01, 0), std::invalid_argument);
}

TEST(BenchMath, EqualQualityIsALowerBoundWhenNoRunReachesIt) {
  const EqualQuality q = equalQualitySpeedup(idealSweep(), 0.5, 0.001);
  EXPECT_TRUE(q.lowerBound);
  EXPECT_FALSE(q.samples.has_value());
  EXPECT_DOUBLE_EQ(q.speedup, 2.56 / 0.5);  // the slowest run's time
  EXPECT_THROW(equalQualitySpeedup({}, 1.0, 0.1), std::invalid_argument);
}

TEST(BenchMath, LogLogInterpolationIsExactOnAPowerLaw) {
  // rmse = 0.4 / sqrt(100 t) is a straight line in log-log: interpolation reproduces it anywhere.
  const auto sweep = idealSweep();
  for (double t : {0.05, 0.3, 1.7}) {
    const Interpolated r = rmseAtTime(sweep, t);
    EXPECT_NEAR(r.value, 0.4 / std::sqrt(100 * t), 1e-12) << t;
    EXPECT_FALSE(r.extrapolated);
  }
  // Outside the range the end segment is extended, and flagged.
  const Interpolated lo = rmseAtTime(sweep, 0.01);
  EXPECT_NEAR(lo.value, 0.4, 1e-12);
  EXPECT_TRUE(lo.extrapolated);
  EXPECT_NEAR(samplesAtTime(sweep, 0.32, 4096), 32, 0);
  EXPECT_EQ(samplesAtTime(sweep, 1e-6, 4096), 1);     // clamped below
  EXPECT_EQ(samplesAtTime(sweep, 1e6, 4096), 4096);   // clamped above
}

TEST(BenchMath, LogLogInterpolationBetweenUnevenPoints) {
  // Two points (1 s, 0.1) and (4 s, 0.0125): slope -1.5 in log-log; at 2 s: 0.1 * 2^-1.5.
  const std::vector<SweepPoint> s = {{8, 4.0, 0.0125}, {1, 1.0, 0.1}};  // unsorted on purpose
  EXPECT_NEAR(rmseAtTime(s, 2.0).value, 0.1 * std::pow(2.0, -1.5), 1e-12);
}

TEST(BenchMath, Fnv1aKnownValues) {
  // FNV-1a 64 test vectors (Fowler/Noll/Vo): "" -> offset basis, "a" -> 0xaf63dc4c8601ec8c.
  EXPECT_EQ(fnv1a64(""), kFnvOffset);
  EXPECT_EQ(fnv1a64("a"), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(fnv1a64("foobar"), 0x85944171f73967e8ull);
  EXPECT_EQ(fnv1a64("bar", fnv1a64("foo")), fnv1a64("foobar"));  // continuation = concatenation
}

TEST(BenchMath, FormatDuration) {
  EXPECT_EQ(formatDuration(299), "4:59");
  EXPECT_EQ(formatDuration(19492), "5:24:52");
  EXPECT_EQ(formatDuration(12.34), "12.3 s");
}

// The equal-quality speed-up between the two runs that bracket the cone's RMSE, interpolated in log-log: exact on a
// power law, with the bracketing runs' own figures as the bounds.
TEST(BenchMath, BracketedEqualQualityIsExactOnAPowerLaw) {
  const std::vector<SweepPoint> s = idealSweep();  // rmse = 0.4 / sqrt(n), t = n / 100
  const auto q = bracketedEqualQuality(s, 0.1, 0.04);  // n = 100 rays: 1 s
  ASSERT_TRUE(q.has_value());
  EXPECT_NEAR(q->speedup, 10.0, 1e-9);
  EXPECT_NEAR(q->below.speedup, 6.4, 1e-9);
  EXPECT_EQ(q->below.samples, 64);
  EXPECT_NEAR(q->above.speedup, 25.6, 1e-9);
  EXPECT_EQ(q->above.samples, 256);
  EXPECT_FALSE(bracketedEqualQuality(s, 0.1, 0.001).has_value());  // no run reaches it
  EXPECT_FALSE(bracketedEqualQuality(s, 0.1, 0.5).has_value());    // the fastest run already does
  EXPECT_THROW(bracketedEqualQuality(s, 0, 0.04), std::invalid_argument);
  // Runs are taken in sample order: timing noise that makes 256 samples look faster than 64 keeps the pair.
  std::vector<SweepPoint> noisy = s;
  noisy[3].seconds = 0.5;  // 256 samples, "faster" than 64 (0.64 s)
  const auto n = bracketedEqualQuality(noisy, 0.1, 0.04);
  ASSERT_TRUE(n.has_value());
  EXPECT_EQ(n->below.samples, 64);
  EXPECT_EQ(n->above.samples, 256);
}

// The scaling row's equal-quality target at a million triangles: judged by the interpolated figure where ray runs
// bracket the cone's RMSE, else by the bound, which counts only when it is itself above 16x; rows below a million are
// not judged.
TEST(BenchReport, MillionTriangleRowIsJudgedByItsEqualQualitySpeedup) {
  const auto statusFor = [](size_t triangles, double rmse1024, double rmse2048, double seconds1024 = 1.5,
                            double seconds2048 = 3.0, double rmse64 = 0.001, double seconds64 = 0.12) {
    BenchResults results;
    ScalingRow row;
    row.scene = "dense";
    row.triangles = triangles;
    row.coneSeconds = 0.1;
    row.raySeconds = 0.12;
    row.coneRmse = 0.0001;
    row.raySweep = {{64, seconds64, rmse64}, {1024, seconds1024, rmse1024}, {2048, seconds2048, rmse2048}};
    row.equalQuality = equalQualitySpeedup(row.raySweep, row.coneSeconds, *row.coneRmse);
    row.equalQualityBracket = bracketedEqualQuality(row.raySweep, row.coneSeconds, *row.coneRmse);
    results.scaling = {row, row};
    results.scaling[0].triangles = 1000;
    std::vector<std::string> statuses;
    for (const TargetCheck& t : evaluateTargets(results))
      if (t.name.find("equal-quality speed-up, cone") != std::string::npos)
        statuses.push_back(t.status + " " + t.measured);
    return statuses;
  };
  // 2048 rays still worse than the cone: more than 3.0 / 0.1 = 30x, a bound above the target.
  EXPECT_EQ(statusFor(1310722, 0.0002, 0.00015), std::vector<std::string>{"met more than 30.0x"});
  // 2048 rays reach it, 1024 do not: log t linear in log rmse between them, half way: 1.5 sqrt(2) s, 21.2x.
  EXPECT_EQ(statusFor(1310722, 0.0002, 0.00005),
            std::vector<std::string>{"met 21.2x (15.0x at 1024 rays, 30.0x at 2048)"});
  // 1024 rays reach it exactly: 15x, missed (though 2048 rays would give 30x).
  EXPECT_EQ(statusFor(1310722, 0.0001, 0.00005),
            std::vector<std::string>{"missed 15.0x (1.2x at 64 rays, 15.0x at 1024)"});
  // No run reaches it and the slowest gives exactly 16x: not above 16x.
  EXPECT_EQ(statusFor(1310722, 0.0002, 0.00015, 1.2, 0.1 * 16),
            std::vector<std::string>{"lower bound below target more than 16.0x"});
  // No run reaches it and the slowest gives only 15.5x: a bound below the target.
  EXPECT_EQ(statusFor(1310722, 0.0002, 0.00015, 1.2, 1.55),
            std::vector<std::string>{"lower bound below target more than 15.5x"});
  // The fewest rays already reach it: their 20x is only an upper bound, so not measured; 1.2x is missed.
  EXPECT_EQ(statusFor(1310722, 0.00005, 0.00002, 4, 8, 0.0001, 2.0),
            std::vector<std::string>{"not measured at most 20.0x (the fewest rays, 64, already reach the cone's RMSE)"});
  EXPECT_EQ(statusFor(1310722, 0.00005, 0.00002, 1.5, 3.0, 0.0001),
            std::vector<std::string>{"missed at most 1.2x (the fewest rays, 64, already reach the cone's RMSE)"});
  // Below a million triangles the row is reported, not judged.
  EXPECT_TRUE(statusFor(999999, 0.0002, 0.00015).empty());
}

TEST(BenchImages, CropIsClampedToTheImage) {
  Image img(4, 3);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 4; ++x) img.at(x, y) = Color(float(x), float(y), 0);
  const Image c = cropImage(img, 1, 1, 10, 10);
  EXPECT_EQ(c.width, 3);
  EXPECT_EQ(c.height, 2);
  EXPECT_EQ(c.at(0, 0), Color(1, 1, 0));
  EXPECT_EQ(c.at(2, 1), Color(3, 2, 0));
  EXPECT_EQ(cropImage(img, 5, 0, 2, 2).width, 0);
}

TEST(BenchImages, SideBySideAndUpscale) {
  Image a(2, 1, Color(1, 0, 0)), b(1, 2, Color(0, 0, 1));
  const Image s = sideBySide({&a, &b}, 1, Color(0.5f));
  ASSERT_EQ(s.width, 4);
  ASSERT_EQ(s.height, 2);
  EXPECT_EQ(s.at(1, 0), Color(1, 0, 0));
  EXPECT_EQ(s.at(2, 0), Color(0.5f));  // gap
  EXPECT_EQ(s.at(0, 1), Color(0.5f));  // padding below the shorter image
  EXPECT_EQ(s.at(3, 1), Color(0, 0, 1));
  const Image u = upscaleNearest(b, 3);
  ASSERT_EQ(u.width, 3);
  ASSERT_EQ(u.height, 6);
  EXPECT_EQ(u.at(2, 5), Color(0, 0, 1));
}

TEST(BenchImages, ErrorQuantile) {
  Image ref(10, 1), a(10, 1);
  for (int x = 0; x < 10; ++x) a.at(x, 0) = Color(float(x));  // luminance error x (weights sum to 1)
  EXPECT_NEAR(luminanceErrorQuantile(a, ref, 0.0), 0.0, 1e-6);
  EXPECT_NEAR(luminanceErrorQuantile(a, ref, 1.0), 9.0, 1e-5);
  EXPECT_NEAR(luminanceErrorQuantile(a, ref, 0.5), 5.0, 1e-5);  // index round(0.5 * 9) = 5
}

nlohmann::json readJson(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

/// The tiny bench's scaling and roughness rows in results.json: the paper rows, then the generated ones (reduced in
/// the tiny suite) scored at the row's rays, 1024 and 2048, with their equal-quality figures as the bench's maths
/// gives them from the row's own numbers.
void expectGeneratedRows(const nlohmann::json& j, const BenchConfig& config) {
  ASSERT_EQ(j.at("scaling").size(), 5u);
  ASSERT_EQ(j.at("roughness").size(), 3u);
  std::vector<nlohmann::json> generated = {j.at("scaling")[3], j.at("scaling")[4]};
  for (const auto& row : j.at("roughness")) generated.push_back(row);
  for (const auto& row : generated) {
    const std::string name = row.at("scene").get<std::string>();
    EXPECT_NE(name.find("-reduced"), std::string::npos) << name;
    ASSERT_EQ(row.at("ray_sweep").size(), 3u) << name;
    std::vector<SweepPoint> sweep;
    for (const auto& p : row.at("ray_sweep"))
      sweep.push_back({p.at("samples").get<int>(), p.at("seconds").get<double>(), p.at("rmse").get<double>()});
    EXPECT_EQ(sweep[0].samples, config.scalingRaySamples);
    EXPECT_EQ(sweep[1].samples, 1024);
    EXPECT_EQ(sweep[2].samples, 2048);
    EXPECT_EQ(row.at("rays_rmse").get<double>(), sweep[0].rmse);
    EXPECT_EQ(row.at("rays1024_rmse").get<double>(), sweep[1].rmse);
    EXPECT_EQ(row.at("rays1024_seconds").get<double>(), sweep[1].seconds);
    const double seconds = row.at("cone_seconds").get<double>(), rmse = row.at("cone_rmse").get<double>();
    EXPECT_EQ(row.at("equal_quality_speedup").get<double>(), equalQualitySpeedup(sweep, seconds, rmse).speedup);
    const auto bracket = bracketedEqualQuality(sweep, seconds, rmse);
    ASSERT_EQ(row.contains("equal_quality_interpolated"), bracket.has_value()) << name;
    if (bracket) {
      EXPECT_EQ(row.at("equal_quality_interpolated").get<double>(), bracket->speedup);
      EXPECT_EQ(row.at("equal_quality_bracket").at("below_samples").get<int>(), bracket->below.samples.value_or(0));
    }
  }
  EXPECT_EQ(j.at("roughness")[0].at("roughness"), 0.0);
  EXPECT_EQ(j.at("roughness")[2].at("roughness"), 0.5);
  EXPECT_GT(j.at("roughness")[2].at("edges_per_cone").get<double>(),
            j.at("roughness")[0].at("edges_per_cone").get<double>());  // a rough surface folds
}

/// The tiny bench's paper runs in results.json: their keys, errors and images, for each of `scenes`.
void expectPaperRuns(const nlohmann::json& j, const fs::path& out, const std::set<std::string>& scenes) {
  std::set<std::string> seen;
  for (const auto& run : j.at("runs")) {
    for (const char* k : {"scene", "mode", "samples", "buffer", "seconds", "rmse", "ssim"})
      EXPECT_TRUE(run.contains(k)) << k;
    EXPECT_GE(run.at("seconds").get<double>(), 0.0);
    if (run.at("group") == "paper") {
      seen.insert(run.at("scene").get<std::string>());
      const double rmse = run.at("rmse").get<double>(), ssim = run.at("ssim").get<double>();
      EXPECT_GE(rmse, 0.0);
      EXPECT_LE(ssim, 1.0);
      if (run.at("mode") == "reference") {
        EXPECT_EQ(rmse, 0.0);
      }
      if (run.at("mode") == "rays") {
        EXPECT_TRUE(run.at("samples").is_number_integer());
      }
      if (run.at("mode") == "cone") {
        EXPECT_TRUE(run.at("buffer").is_number_integer());
      }
      ASSERT_TRUE(run.at("image").is_string());
      EXPECT_TRUE(fs::exists(out / run.at("image").get<std::string>()));
    }
  }
  EXPECT_EQ(seen, scenes);
}

/// The tiny bench's targets: issue 10's for the inter-reflection scene, and valid statuses with a reason when missed.
void expectTargets(const nlohmann::json& j) {
  // The inter-reflection scene has no paper figures, and so no cone-vs-hard target.
  int interreflectionTargets = 0;
  for (const auto& t : j.at("targets"))
    if (t.at("name").get<std::string>().rfind("glossy-interreflection:", 0) == 0) {
      ++interreflectionTargets;
      EXPECT_NE(t.at("target").get<std::string>().find(">= 10x with RMSE at or below 64 glossy rays"), std::string::npos)
          << t;
    }
  EXPECT_EQ(interreflectionTargets, 1);
  EXPECT_TRUE(j.at("summary").at("glossy-interreflection").at("paper").is_null());
  for (const auto& t : j.at("targets")) {
    const std::string status = t.at("status");
    EXPECT_TRUE(status == "met" || status == "missed" || status == "lower bound below target" ||
                status == "not measured")
        << status;
    // Every target that is not met says why.
    if (status != "met" && status != "not measured") {
      EXPECT_FALSE(t.at("why").get<std::string>().empty()) << t;
    }
  }
}

TEST(BenchSmoke, TinyRunWritesReportAndResults) {
  const fs::path out = fs::temp_directory_path() / ("conetrace-bench-test-" + std::to_string(getpid()));
  fs::remove_all(out);
  BenchConfig config = BenchConfig::tiny();
  config.scenesDir = std::string(CONETRACE_SOURCE_DIR) + "/scenes";
  config.outDir = out.string();
  int progressLines = 0;
  std::string lastProgress;
  config.progress = [&](const std::string& line) {
    ++progressLines;
    lastProgress = line;
  };
  const BenchResults r = runBench(config);
  // One line per run, the last one counting every run: "[N/N] ...".
  const std::string count = std::to_string(progressLines);
  EXPECT_EQ(lastProgress.rfind("[" + count + "/" + count + "]", 0), 0u) << lastProgress;

  ASSERT_TRUE(fs::exists(out / "report.md"));
  std::ifstream md(out / "report.md");
  std::stringstream text;
  text << md.rdbuf();
  for (const char* s : {"# conetrace bench", "91 min", "4:59", "5:24:52", "## Targets", "| bunny (Figure 1) |",
                        "three-spheres-compare.png", "Scaling"})
    EXPECT_NE(text.str().find(s), std::string::npos) << s;

  const nlohmann::json j = readJson(out / "results.json");
  ASSERT_TRUE(j.at("runs").is_array());
  const std::set<std::string> scenes = {"three-spheres", "bunny", "glossy", "glossy-interreflection"};
  expectPaperRuns(j, out, scenes);
  // Per scene: reference + sweep + cones + hard + the equal-time run; the three paper scaling rows' cone and ray
  // runs; the five generated rows' cone and three ray runs (their references are not kept as runs).
  EXPECT_EQ(r.runs.size(), scenes.size() * (1 + config.sweep.size() + config.coneBuffers.size() + 2) + 6 + 5 * 4);
  for (const std::string& s : scenes) {
    const auto& sum = j.at("summary").at(s);
    for (const char* k : {"equal_quality_speedup", "speedup_is_lower_bound", "equal_time_error_ratio",
                          "cone_vs_hard", "sweep_varies", "cones", "paper", "compare_image", "heatmap_image"})
      EXPECT_TRUE(sum.contains(k)) << s << "." << k;
    EXPECT_TRUE(fs::exists(out / sum.at("compare_image").get<std::string>()));
    EXPECT_TRUE(fs::exists(out / sum.at("heatmap_image").get<std::string>()));
    EXPECT_EQ(sum.at("cones").size(), config.coneBuffers.size());
  }
  EXPECT_EQ(j.at("summary").at("glossy").at("sweep_varies"), "glossy_samples");
  EXPECT_TRUE(fs::exists(out / j.at("summary").at("glossy").at("crop_image").get<std::string>()));
  EXPECT_EQ(j.at("summary").at("bunny").at("crop_image"), "");
  for (const auto& run : j.at("runs"))
    if (run.at("mode") != "reference" && run.at("group") == "paper") {
      for (const char* k : {"blurred_rmse", "block_p99", "block_max"}) EXPECT_TRUE(run.at(k).is_number()) << k;
    }
  EXPECT_EQ(j.at("summary").at("bunny").at("sweep_varies"), "shadow_samples");
  expectGeneratedRows(j, config);
  EXPECT_GE(j.at("scaling")[2].at("triangles").get<int>(), 50000);
  expectTargets(j);

  // A second run reuses the cached references (same scenes, same settings; the scaling rows keep none).
  config.progress = nullptr;
  config.scaling = false;
  const BenchResults again = runBench(config);
  int cached = 0;
  for (const BenchRun& run : again.runs) cached += run.cached;
  EXPECT_EQ(cached, int(scenes.size()));
  fs::remove_all(out);
}

// Regression: the lights suite's report printed "Paper ratio 0.0x" for its rows and held them to issue 6's
// cone-vs-hard target. It reports cone against rays alone: no paper figures, no targets.
TEST(BenchSmoke, LightsSuiteReportsItsOwnFigures) {
  const fs::path out = fs::temp_directory_path() / ("conetrace-bench-lights-" + std::to_string(getpid()));
  fs::remove_all(out);
  BenchConfig config = BenchConfig::tiny();
  config.suite = "lights";
  config.scenes = suiteScenes("lights");
  config.scaling = false;
  config.scenesDir = std::string(CONETRACE_SOURCE_DIR) + "/scenes";
  config.outDir = out.string();
  const BenchResults r = runBench(config);
  EXPECT_TRUE(r.targets.empty());

  std::ifstream md(out / "report.md");
  std::stringstream text;
  text << md.rdbuf();
  for (const char* s : {"## Cone against distributed rays", "| bunny-quad (rectangle light) |",
                        "| bunny-sun (sun, 4 degrees) |", "No target applies", "bunny-quad-compare.png"})
    EXPECT_NE(text.str().find(s), std::string::npos) << s;
  for (const char* s : {"Paper", "paper ratio", "issue 6): cone soft shadows"})
    EXPECT_EQ(text.str().find(s), std::string::npos) << s;

  const nlohmann::json j = readJson(out / "results.json");
  EXPECT_EQ(j.at("suite"), "lights");
  EXPECT_TRUE(j.at("targets").empty());
  for (const char* s : {"bunny-quad", "bunny-sun"}) {
    const auto& sum = j.at("summary").at(s);
    EXPECT_TRUE(sum.at("paper").is_null()) << s;
    EXPECT_TRUE(sum.at("equal_quality_speedup").is_number()) << s;
    EXPECT_TRUE(sum.at("equal_time_error_ratio").is_number()) << s;
    EXPECT_GT(sum.at("equal_time_error_ratio").get<double>(), 0.0) << s;
  }
  fs::remove_all(out);
}

// Regression: a missing scene was found only when its turn came, after earlier scenes had rendered, and the
// output folder (images/, reference/) was left behind although the run failed with a bad-input error.
TEST(BenchSmoke, BadSceneIsReportedBeforeTheOutputFolderIsCreated) {
  const fs::path root = fs::temp_directory_path() / ("conetrace-bench-badscene-" + std::to_string(getpid()));
  fs::remove_all(root);
  fs::create_directories(root / "scenes");
  fs::copy_file(fs::path(CONETRACE_SOURCE_DIR) / "scenes" / "three-spheres.json", root / "scenes" / "three-spheres.json");
  BenchConfig config = BenchConfig::tiny();
  config.scenesDir = (root / "scenes").string();  // bunny.json and glossy.json are missing
  config.outDir = (root / "out").string();
  EXPECT_THROW(runBench(config), SceneError);
  EXPECT_FALSE(fs::exists(root / "out"));
  fs::remove_all(root);
}

int runCli(const std::string& args) {
  const int status = std::system((std::string(CONETRACE_BINARY) + " " + args + " >/dev/null 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(BenchCli, BadFlagsExit2AndUnwritableOutExits1) {
  EXPECT_EQ(runCli("bench --no-such-flag --out /tmp/x"), 2);
  EXPECT_EQ(runCli("bench --suite nope --out /tmp/x"), 2);
  EXPECT_EQ(runCli("bench --tiny"), 2);  // --out is required
  // A regular file in the way of the output folder: cannot be created.
  const fs::path file = fs::temp_directory_path() / ("conetrace-bench-file-" + std::to_string(getpid()));
  std::ofstream(file) << "x";
  EXPECT_EQ(runCli("bench --tiny --out " + (file / "out").string()), 1);
  fs::remove(file);
}

}  // namespace
}  // namespace ct
