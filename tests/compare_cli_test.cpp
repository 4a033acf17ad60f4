// End-to-end tests of `conetrace compare`: runs the built binary (CONETRACE_BINARY) on images written here.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_support.h"
#include "io/image.h"
#include "io/image_io.h"

using namespace ct;
namespace fs = std::filesystem;

namespace {

using CompareCli = ct::test::CliTest;
using ct::test::quoted;
using ct::test::RunResult;

/// The number after `key` at the start of a line of `text`; NaN if there is no such line.
double metricOf(const std::string& text, const std::string& key) {
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    std::istringstream ls(line);
    std::string k, value;
    if (ls >> k >> value && k == key) return std::stod(value);  // stod parses "inf"
  }
  return std::nan("");
}

}  // namespace

TEST_F(CompareCli, PrintsMetricsOfKnownOffsetAndWritesHeatmap) {
  // Every channel off by 0.1 (EXR keeps the values exact): rmse 0.1, psnr 20 dB, mean_rel 0.1 / 0.51.
  const std::string a = file("test.exr"), b = file("ref.exr"), heat = file("heat.png");
  writeImage(a, Image(16, 12, Color(0.6f)));
  writeImage(b, Image(16, 12, Color(0.5f)));
  const RunResult r = run("compare " + quoted(a) + " " + quoted(b) + " --heatmap " + quoted(heat));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NEAR(metricOf(r.out, "rmse"), 0.1, 2e-6) << r.out;
  EXPECT_NEAR(metricOf(r.out, "psnr"), 20.0, 0.006) << r.out;
  EXPECT_NEAR(metricOf(r.out, "mean_rel"), 0.1 / 0.51, 6e-5) << r.out;
  // Flat images: SSIM = (2 mu_a mu_b + C1) / (mu_a^2 + mu_b^2 + C1) with C1 = 1e-4; printed to 5 decimals.
  EXPECT_NEAR(metricOf(r.out, "ssim"), (2 * 0.6 * 0.5 + 1e-4) / (0.36 + 0.25 + 1e-4), 1e-5) << r.out;
  EXPECT_NE(r.out.find(" dB"), std::string::npos) << r.out;
  const Image h = readImage(heat);
  EXPECT_EQ(h.width, 16);
  EXPECT_EQ(h.height, 12);
  EXPECT_EQ(h.at(5, 5), Color(1, 0, 0));  // uniform error at the auto scale: full red
}

TEST_F(CompareCli, IdenticalImagesPrintInfinitePsnr) {
  const std::string a = file("a.png");
  writeImage(a, Image(8, 8, Color(0.25f, 0.5f, 0.75f)));
  const RunResult r = run("compare " + quoted(a) + " " + quoted(a));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(metricOf(r.out, "rmse"), 0.0) << r.out;
  EXPECT_NE(r.out.find("psnr      inf dB"), std::string::npos) << r.out;
  EXPECT_EQ(metricOf(r.out, "ssim"), 1.0) << r.out;
}

TEST_F(CompareCli, JsonOutputHasTheSameMetrics) {
  const std::string a = file("a.exr"), b = file("b.exr");
  writeImage(a, Image(4, 4, Color(0.5f, 0.2f, 0.2f)));
  writeImage(b, Image(4, 4, Color(0.2f)));
  const RunResult r = run("compare --json " + quoted(a) + " " + quoted(b));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j.at("rmse").get<double>(), std::sqrt(0.03), 1e-6);
  EXPECT_NEAR(j.at("psnr").get<double>(), 10 * std::log10(1 / 0.03), 1e-4);
  EXPECT_NEAR(j.at("mean_rel").get<double>(), 0.2126 * 0.3 / 0.21, 1e-6);
  EXPECT_TRUE(j.contains("ssim"));
  const RunResult same = run("compare --json " + quoted(a) + " " + quoted(a));
  ASSERT_EQ(same.exitCode, 0) << same.err;
  EXPECT_TRUE(nlohmann::json::parse(same.out).at("psnr").is_null());
}

TEST_F(CompareCli, MismatchedSizesExitOneAndWriteNoHeatmap) {
  const std::string a = file("a.png"), b = file("b.png"), heat = file("heat.png");
  writeImage(a, Image(16, 16, Color(0.5f)));
  writeImage(b, Image(8, 8, Color(0.5f)));
  const RunResult r = run("compare " + quoted(a) + " " + quoted(b) + " --heatmap " + quoted(heat));
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.err.find("conetrace compare: sizes differ: 16x16 vs 8x8"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_FALSE(fs::exists(heat));
}

TEST_F(CompareCli, MissingOrGarbageFileExitsOne) {
  const std::string a = file("a.png"), missing = file("missing.png"), garbage = file("garbage.exr");
  writeImage(a, Image(4, 4));
  std::ofstream(garbage) << "not an exr";
  RunResult r = run("compare " + quoted(a) + " " + quoted(missing));
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.err.find("conetrace compare: cannot read image '" + missing + "'"), std::string::npos) << r.err;
  r = run("compare " + quoted(garbage) + " " + quoted(a));
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.err.find("conetrace compare: cannot read image '" + garbage + "'"), std::string::npos) << r.err;
}

TEST_F(CompareCli, BadFlagsExitTwo) {
  const std::string a = file("a.png");
  writeImage(a, Image(4, 4));
  EXPECT_EQ(run("compare " + quoted(a) + " " + quoted(a) + " --no-such-flag").exitCode, 2);
  EXPECT_EQ(run("compare " + quoted(a)).exitCode, 2);  // missing reference
  EXPECT_EQ(run("compare " + quoted(a) + " " + quoted(a) + " --heatmap-scale lots").exitCode, 2);
  const std::string badHeat = file("heat.jpg");
  EXPECT_EQ(run("compare " + quoted(a) + " " + quoted(a) + " --heatmap " + quoted(badHeat)).exitCode, 2);
  EXPECT_FALSE(fs::exists(badHeat));
}
