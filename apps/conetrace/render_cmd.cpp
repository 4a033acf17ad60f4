// `conetrace render SCENE.json [flags]`: parses flags, loads the scene, renders, writes the image and statistics.
#include <fmt/core.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <filesystem>
#include <optional>

#include "commands.h"
#include "io/atomic_file.h"
#include "io/image_io.h"
#include "render/renderer.h"
#include "scene/scene_json.h"

namespace ct::app {
namespace {

struct RenderArgs {
  std::string scene;
  std::string output;
  std::optional<int> width, height, spp, shadowSamples, glossySamples, coneBuffer, maxDepth, threads;
  std::optional<uint64_t> seed;
  std::optional<std::string> shadows, reflections;
  std::string aov = "color";
  std::string statsJson;
  bool quiet = false;
};

std::string humanCount(uint64_t n) {
  if (n >= 10'000'000) return fmt::format("{:.1f}M", n / 1e6);
  if (n >= 10'000) return fmt::format("{:.1f}k", n / 1e3);
  return std::to_string(n);
}

int runRender(const RenderArgs& a) {
  Scene scene;
  try {
    scene = loadSceneFile(a.scene);
  } catch (const SceneError& e) {
    fmt::print(stderr, "conetrace render: {}\n", e.what());
    return kExitBadInput;
  }
  RenderSettings& rs = scene.render;
  if (a.width) rs.width = *a.width;
  if (a.height) rs.height = *a.height;
  if (a.spp) rs.spp = *a.spp;
  if (a.shadowSamples) rs.shadowSamples = *a.shadowSamples;
  if (a.glossySamples) rs.glossySamples = *a.glossySamples;
  if (a.coneBuffer) rs.coneBuffer = *a.coneBuffer;
  if (a.maxDepth) rs.maxDepth = *a.maxDepth;
  if (a.seed) rs.seed = *a.seed;
  if (a.shadows) rs.shadows = *parseShadowMode(*a.shadows);
  if (a.reflections) rs.reflections = *parseReflectionMode(*a.reflections);
  if (const std::string warning = coneDensityWarning(scene); !warning.empty())
    fmt::print(stderr, "conetrace render: {}\n", warning);

  const std::string output =
      a.output.empty() ? std::filesystem::path(a.scene).stem().string() + ".png" : a.output;
  if (!isSupportedImageExtension(output)) {
    fmt::print(stderr, "conetrace render: cannot write '{}': the output must end in .png or .exr\n", output);
    return kExitBadInput;
  }

  if (!a.statsJson.empty() && sameFile(output, a.statsJson)) {
    fmt::print(stderr, "conetrace render: --stats-json '{}' is the same file as the image '{}'\n", a.statsJson, output);
    return kExitBadInput;
  }
  // Outputs that are bound to fail are refused before rendering, so no image is written without its statistics.
  for (const std::string& target : {output, a.statsJson}) {
    if (target.empty()) continue;
    if (const std::string why = unwritableTargetReason(target); !why.empty()) {
      fmt::print(stderr, "conetrace render: {}\n", why);
      return kExitFailure;
    }
  }

  RenderOptions options;
  options.aov = a.aov == "visibility" ? Aov::Visibility : Aov::Color;
  options.threads = a.threads.value_or(0);
  options.progress = !a.quiet && isatty(STDERR_FILENO);

  RenderResult result;
  try {
    result = renderScene(scene, options);
  } catch (const std::invalid_argument& e) {
    fmt::print(stderr, "conetrace render: {}\n", e.what());
    return kExitBadInput;
  }
  try {
    // Both outputs are written to temporaries first and renamed together: a failure leaves neither.
    OutputFiles outputs;
    outputs.add(output, encodeImage(output, result.image));
    if (!a.statsJson.empty()) {
      const RenderCounters& c = result.counters;
      nlohmann::ordered_json j;
      j["scene"] = a.scene;
      j["output"] = output;
      j["render_seconds"] = result.renderSeconds;
      j["setup_seconds"] = result.setupSeconds;
      j["primary_rays"] = c.primaryRays;
      j["shadow_rays"] = c.shadowRays;
      j["reflection_rays"] = c.reflectionRays;
      j["cones"] = c.cones;
      j["cone_primitives"] = c.conePrimitives;
      j["width"] = rs.width;
      j["height"] = rs.height;
      j["spp"] = rs.spp;
      j["threads"] = result.threads;
      j["shadows"] = toString(rs.shadows);
      j["reflections"] = toString(rs.reflections);
      j["shadow_samples"] = rs.shadowSamples;
      j["glossy_samples"] = rs.glossySamples;
      j["cone_buffer"] = rs.coneBuffer;
      j["max_depth"] = rs.maxDepth;
      j["seed"] = rs.seed;
      j["aov"] = a.aov;
      outputs.add(a.statsJson, j.dump(2) + "\n");
    }
    outputs.commit();
  } catch (const std::exception& e) {
    fmt::print(stderr, "conetrace render: {}\n", e.what());
    return kExitFailure;
  }

  const RenderCounters& c = result.counters;
  fmt::print("{}x{}, {} spp, shadows {}, reflections {}: {:.2f} s render + {:.2f} s setup on {} threads; rays: "
             "{} primary, {} shadow, {} reflection; {} cones -> {}\n",
             rs.width, rs.height, rs.spp, toString(rs.shadows), toString(rs.reflections), result.renderSeconds,
             result.setupSeconds, result.threads, humanCount(c.primaryRays), humanCount(c.shadowRays),
             humanCount(c.reflectionRays), humanCount(c.cones), output);
  return kExitOk;
}

}  // namespace

void registerRender(CLI::App& app, CommandAction& action) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand("render", "Render a scene file to an image");
  cmd->add_option("scene", args->scene, "Scene file (JSON)")->required();
  cmd->add_option("-o,--output", args->output, "Output image (.png or .exr); default: the scene's name + .png");
  cmd->add_option("--width", args->width, "Image width in pixels")->check(CLI::Range(1, 16384));
  cmd->add_option("--height", args->height, "Image height in pixels")->check(CLI::Range(1, 16384));
  cmd->add_option("--spp", args->spp, "Pixel samples (stratified)")->check(CLI::Range(1, 65536));
  cmd->add_option("--shadows", args->shadows, "Shadow mode")->check(CLI::IsMember({"hard", "rays", "cone"}));
  cmd->add_option("--reflections", args->reflections, "Reflection mode")
      ->check(CLI::IsMember({"mirror", "rays", "cone"}));
  cmd->add_option("--shadow-samples", args->shadowSamples, "Shadow rays per sphere light (rays mode)")
      ->check(CLI::Range(1, 65536));
  cmd->add_option("--glossy-samples", args->glossySamples, "Glossy rays at the first bounce (rays mode)")
      ->check(CLI::Range(1, 65536));
  cmd->add_option("--cone-buffer", args->coneBuffer, "Cone buffer resolution N (N x N)")->check(CLI::Range(4, 256));
  cmd->add_option("--max-depth", args->maxDepth, "Maximum specular bounces")->check(CLI::Range(0, 64));
  cmd->add_option("--seed", args->seed, "Random seed");
  cmd->add_option("--threads", args->threads, "Worker threads (default: all cores)")->check(CLI::Range(1, 1024));
  cmd->add_option("--aov", args->aov, "What to write: color, or visibility (of light 0)")
      ->check(CLI::IsMember({"color", "visibility"}));
  cmd->add_option("--stats-json", args->statsJson, "Write render statistics to this JSON file");
  cmd->add_flag("-q,--quiet", args->quiet, "No progress line");
  cmd->callback([&action, args] { action = [args] { return runRender(*args); }; });
}

}  // namespace ct::app
