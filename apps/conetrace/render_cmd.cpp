// `conetrace render SCENE.json [flags]`: parses flags, loads the scene, renders, writes the image and statistics.
#include <fmt/core.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>
#include <tuple>
#include <utility>

#include "commands.h"
#include "dist/mpi_group.h"
#include "dist/process_group.h"
#include "io/atomic_file.h"
#include "io/image_io.h"
#include "render/render_stats.h"
#include "render/renderer.h"
#include "scene/gltf_scene.h"
#include "scene/scene_json.h"

namespace ct::app {
namespace {

struct RenderArgs {
  std::string scene;
  std::string output;
  std::optional<int> width, height, spp, shadowSamples, glossySamples, coneBuffer, glossyBuffer, glossyGrid, maxDepth,
      threads;
  std::optional<uint64_t> seed;
  std::optional<std::string> shadows, reflections, tonemap, coneSilhouettes;
  std::optional<float> exposure;
  std::string aov = "color";
  std::string statsJson;
  bool quiet = false;
};

std::string humanCount(uint64_t n) {
  if (n >= 10'000'000) return fmt::format("{:.1f}M", n / 1e6);
  if (n >= 10'000) return fmt::format("{:.1f}k", n / 1e3);
  return std::to_string(n);
}

/// PNG output of colour gets the scene's look (exposure, tone curve); EXR keeps linear radiance, with a note if a
/// look was asked (none under --quiet). Other AOVs are data and are written as rendered.
void applyOutputLook(const Look& look, const std::string& output, bool quiet, Aov aov, Image& image) {
  if (look.isIdentity() || aov != Aov::Color) return;
  if (!hasPngExtension(output)) {
    if (!quiet)
      fmt::print(stderr, "conetrace render: note: exposure and tone curve apply to PNG output only; '{}' holds "
                 "linear, unscaled radiance\n", output);
    return;
  }
  for (Color& c : image.pixels) c = applyLook(look, c);
}

void applyOverrides(const RenderArgs& a, Scene& scene) {
  RenderSettings& rs = scene.render;
  if (a.spp) rs.spp = *a.spp;
  if (a.shadowSamples) rs.shadowSamples = *a.shadowSamples;
  if (a.glossySamples) rs.glossySamples = *a.glossySamples;
  if (a.coneBuffer) rs.coneBuffer = *a.coneBuffer;
  if (a.glossyBuffer) rs.glossyBuffer = *a.glossyBuffer;
  if (a.glossyGrid) rs.glossyGrid = *a.glossyGrid;
  if (a.maxDepth) rs.maxDepth = *a.maxDepth;
  if (a.seed) rs.seed = *a.seed;
  if (a.shadows) rs.shadows = *parseShadowMode(*a.shadows);
  if (a.reflections) rs.reflections = *parseReflectionMode(*a.reflections);
  if (a.coneSilhouettes) rs.coneSilhouettes = *parseConeSilhouettes(*a.coneSilhouettes);
  if (a.exposure) scene.look.exposureEv = *a.exposure;
  if (a.tonemap) scene.look.curve = *parseToneCurve(*a.tonemap);
}

/// Exit code and message of the output checks (rank 0 writes, so only rank 0 checks): outputs that are bound to
/// fail are refused before rendering, so no image is written without its statistics.
std::pair<int, std::string> checkOutputs(const RenderArgs& a, const std::string& output) {
  if (!isSupportedImageExtension(output))
    return {kExitBadInput, fmt::format("cannot write '{}': the output must end in .png or .exr", output)};
  if (!a.statsJson.empty() && sameFile(output, a.statsJson))
    return {kExitBadInput,
            fmt::format("--stats-json '{}' is the same file as the image '{}'", a.statsJson, output)};
  for (const std::string& target : {output, a.statsJson}) {
    if (target.empty()) continue;
    if (std::string why = unwritableTargetReason(target); !why.empty()) return {kExitFailure, why};
  }
  return {kExitOk, ""};
}

/// Both outputs are written to temporaries first and renamed together: a failure leaves neither.
void writeOutputs(const RenderArgs& a, const std::string& output, const Scene& scene, RenderResult& result,
                  Aov aov) {
  applyOutputLook(scene.look, output, a.quiet, aov, result.image);
  OutputFiles outputs;
  outputs.add(output, encodeImage(output, result.image));
  if (!a.statsJson.empty()) {
    nlohmann::ordered_json j;
    j["scene"] = a.scene;
    j["output"] = output;
    j.update(renderStatsJson(scene.render, result, aov));
    j["exposure"] = scene.look.exposureEv;
    j["tonemap"] = toString(scene.look.curve);
    outputs.add(a.statsJson, j.dump(2) + "\n");
  }
  outputs.commit();
}

void printSummary(const RenderSettings& rs, const RenderResult& result, const std::string& output) {
  const RenderCounters& c = result.counters;
  const std::string where = result.ranks > 1 ? fmt::format("{} threads on {} ranks", result.threads, result.ranks)
                                             : fmt::format("{} threads", result.threads);
  fmt::print("{}x{}, {} spp, shadows {}, reflections {}: {:.2f} s render + {:.2f} s setup on {}; rays: "
             "{} primary, {} shadow, {} reflection; {} cones -> {}\n",
             rs.width, rs.height, rs.spp, toString(rs.shadows), toString(rs.reflections), result.renderSeconds,
             result.setupSeconds, where, humanCount(c.primaryRays), humanCount(c.shadowRays),
             humanCount(c.reflectionRays), humanCount(c.cones), output);
  // A shadow cone's cost on dense meshes follows the silhouette edges it draws, and rough surfaces fold often.
  if (c.coneEdges > 0 && c.shadowCones > 0)
    fmt::print("silhouette edges: {} in {} shadow cones, {:.0f} per cone\n", humanCount(c.coneEdges),
               humanCount(c.shadowCones), double(c.coneEdges) / double(c.shadowCones));
}

/// Every rank of an MPI job runs this alike (a single process is a group of one); each failure before the render
/// is agreed on by all ranks, so a bad scene exits 2 everywhere with one message.
int runRender(const RenderArgs& a) {
  const std::unique_ptr<ProcessGroup> group = ProcessGroup::fromEnvironment();
  constexpr const char* kPrefix = "conetrace render: ";
  Scene scene;
  int code = kExitOk;
  std::string message;
  try {
    scene = loadSceneOrGltfFile(a.scene, {a.width, a.height});
    applyOverrides(a, scene);
  } catch (const SceneError& e) {
    code = kExitBadInput, message = e.what();
  } catch (const std::exception& e) {  // any rank returning alone would leave the others waiting in agree
    code = kExitFailure, message = e.what();
  }
  if (const int c = group->agree(code, kPrefix + message)) return c;
  if (group->isRoot() && !a.quiet)
    for (const std::string& w : scene.warnings) fmt::print(stderr, "{}warning: {}\n", kPrefix, w);
  if (const std::string warning = coneDensityWarning(scene); group->isRoot() && !a.quiet && !warning.empty())
    fmt::print(stderr, "{}{}\n", kPrefix, warning);

  const std::string output =
      a.output.empty() ? std::filesystem::path(a.scene).stem().string() + ".png" : a.output;
  if (group->isRoot()) std::tie(code, message) = checkOutputs(a, output);
  if (const int c = group->agree(code, kPrefix + message)) return c;

  RenderOptions options;
  options.aov = *parseAov(a.aov);  // CLI11 checked the name
  options.threads = a.threads.value_or(0);
  options.progress = !a.quiet && isatty(STDERR_FILENO);
  options.estimate = !a.quiet;
  RenderResult result;
  try {
    result = group->render(scene, options);
  } catch (const std::invalid_argument& e) {
    code = kExitBadInput, message = e.what();
  } catch (const std::exception& e) {
    code = kExitFailure, message = e.what();
  }
  if (const int c = group->agree(code, kPrefix + message)) return c;
  if (!group->isRoot()) return kExitOk;

  try {
    writeOutputs(a, output, scene, result, options.aov);
  } catch (const std::exception& e) {
    fmt::print(stderr, "{}{}\n", kPrefix, e.what());
    return kExitFailure;
  }
  if (!a.quiet) printSummary(scene.render, result, output);
  return kExitOk;
}

}  // namespace

void registerRender(CLI::App& app, CommandAction& action) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand(
      "render", mpiAvailable() ? "Render a scene file to an image (under mpirun: one image over all ranks)"
                               : "Render a scene file to an image");
  cmd->add_option("scene", args->scene, "Scene file (JSON), or a glTF file (.gltf, .glb)")->required();
  cmd->add_option("-o,--output", args->output, "Output image (.png or .exr); default: the scene's name + .png");
  cmd->add_option("--width", args->width, "Image width in pixels")->check(CLI::Range(1, 16384));
  cmd->add_option("--height", args->height, "Image height in pixels")->check(CLI::Range(1, 16384));
  cmd->add_option("--spp", args->spp, "Pixel samples (stratified)")->check(CLI::Range(1, 65536));
  cmd->add_option("--shadows", args->shadows, "Shadow mode")->check(CLI::IsMember(shadowModeNames()));
  cmd->add_option("--reflections", args->reflections, "Reflection mode")
      ->check(CLI::IsMember(reflectionModeNames()));
  cmd->add_option("--shadow-samples", args->shadowSamples, "Shadow rays per sphere light (rays mode)")
      ->check(CLI::Range(1, 65536));
  cmd->add_option("--glossy-samples", args->glossySamples, "Glossy rays at the first bounce (rays mode)")
      ->check(CLI::Range(1, 65536));
  cmd->add_option("--cone-buffer", args->coneBuffer, "Cone buffer resolution N (N x N)")->check(CLI::Range(4, 256));
  addGlossyConeOptions(cmd, args->glossyBuffer, args->glossyGrid);
  cmd->add_option("--cone-silhouettes", args->coneSilhouettes,
                  fmt::format("Shadow cones draw meshes by silhouette edges (on), by triangles (off, the reference), "
                              "or by silhouettes from {} triangles up (auto, the default)",
                              kSilhouetteAutoTriangles))
      ->check(CLI::IsMember(coneSilhouettesNames()));
  cmd->add_option("--max-depth", args->maxDepth, "Maximum specular bounces")->check(CLI::Range(0, 64));
  cmd->add_option("--seed", args->seed, "Random seed");
  cmd->add_option("--threads", args->threads, "Worker threads (default: all cores)")->check(CLI::Range(1, 1024));
  cmd->add_option("--aov", args->aov, "What to write: color, or visibility (of light 0)")
      ->check(CLI::IsMember(aovNames()));
  cmd->add_option("--exposure", args->exposure, "Exposure in EV for PNG output: radiance is scaled by 2^EV")
      ->check(CLI::Range(-kMaxExposureEv, kMaxExposureEv))
      ->check(CLI::Validator(
          [](std::string& s) {
            return std::isnan(std::strtod(s.c_str(), nullptr)) ? std::string("must be a number, got ") + s : std::string();
          },
          "EV"));
  cmd->add_option("--tonemap", args->tonemap, "Tone curve for PNG output (default clamp)")
      ->check(CLI::IsMember(toneCurveNames()));
  cmd->add_option("--stats-json", args->statsJson, "Write render statistics to this JSON file");
  cmd->add_flag("-q,--quiet", args->quiet, "Print nothing but errors (no progress line, estimate or summary)");
  cmd->callback([&action, args] { action = [args] { return runRender(*args); }; });
}

}  // namespace ct::app
