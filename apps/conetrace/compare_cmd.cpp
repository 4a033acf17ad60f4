// `conetrace compare TEST REFERENCE [--heatmap OUT.png] [--heatmap-scale X] [--json]`: image metrics of a test
// image against a reference (parsing and printing only; the metrics live in io/image_compare).
#include <fmt/core.h>

#include <cmath>
#include <cstdio>
#include <exception>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "commands.h"
#include "io/image_compare.h"
#include "io/image_io.h"

namespace ct::app {

namespace {

struct CompareOptions {
  std::string testPath, referencePath, heatmapPath;
  double heatmapScale = 0;
  bool json = false;
};

int runCompare(const CompareOptions& o) {
  try {
    const Image test = readImage(o.testPath);
    const Image reference = readImage(o.referencePath);
    const ImageMetrics m = compareImages(test, reference);
    const StructuredError se = structuredError(test, reference);
    // The heatmap is written (atomically) before anything is printed: on any error, no file and no metrics.
    if (!o.heatmapPath.empty()) writeImage(o.heatmapPath, errorHeatmap(test, reference, o.heatmapScale));
    if (o.json) {
      nlohmann::json j;
      j["rmse"] = m.rmse;
      j["psnr"] = std::isinf(m.psnr) ? nlohmann::json(nullptr) : nlohmann::json(m.psnr);  // null = identical
      j["mean_rel"] = m.meanRelError;
      j["ssim"] = m.ssim;
      j["blurred_rmse"] = se.blurredRmse;
      j["block_p99"] = se.blockP99;
      j["block_max"] = se.blockMax;
      fmt::print("{}\n", j.dump(2));
    } else {
      fmt::print("rmse      {:.6f}\n", m.rmse);
      fmt::print("psnr      {:.2f} dB\n", m.psnr);  // fmt prints +infinity as "inf"
      fmt::print("mean_rel  {:.4f}\n", m.meanRelError);
      fmt::print("ssim      {:.5f}\n", m.ssim);
      fmt::print("blur_rmse {:.6f}\n", se.blurredRmse);  // after a Gaussian blur of 2 px
      fmt::print("block_p99 {:.4f}\n", se.blockP99);     // relative error of 8x8 blocks
      fmt::print("block_max {:.4f}\n", se.blockMax);
    }
    std::fflush(stdout);
    return kExitOk;
  } catch (const std::exception& e) {
    fmt::print(stderr, "conetrace compare: {}\n", e.what());
    return kExitFailure;
  }
}

}  // namespace

void registerCompare(CLI::App& app, CommandAction& action) {
  auto opts = std::make_shared<CompareOptions>();
  CLI::App* cmd = app.add_subcommand(
      "compare",
      "Compare a test image with a reference: RMSE, PSNR, mean relative error, SSIM, blurred RMSE and 8x8-block "
      "errors (.png/.exr)");
  cmd->add_option("test", opts->testPath, "Test image (.png or .exr)")->required();
  cmd->add_option("reference", opts->referencePath, "Reference image (.png or .exr)")->required();
  cmd->add_option("--heatmap", opts->heatmapPath, "Write a false-colour luminance-error heatmap (.png or .exr)")
      ->check(CLI::Validator(
          [](std::string& p) {
            return isSupportedImageExtension(p) ? std::string() : "heatmap must end in .png or .exr: " + p;
          },
          "PNG|EXR", "image extension"));
  cmd->add_option("--heatmap-scale", opts->heatmapScale,
                  "Luminance error shown as full red; <= 0 picks the 99th percentile of the error")
      ->capture_default_str();
  cmd->add_flag("--json", opts->json, "Print the metrics as a JSON object (psnr null when identical)");
  cmd->callback([opts, &action] { action = [opts] { return runCompare(*opts); }; });
}

}  // namespace ct::app
