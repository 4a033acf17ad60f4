// `conetrace bench [--suite paper] [--quick] --out DIR`: the paper-table harness (parsing only; the harness is
// src/bench/bench.h).
#include <fmt/core.h>

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bench/bench.h"
#include "bench/bench_math.h"
#include "bench/bench_report.h"
#include "commands.h"
#include "scene/scene_json.h"

namespace ct::app {
namespace {

namespace fs = std::filesystem;

struct BenchArgs {
  std::string suite = "paper";
  std::string out;
  std::string scenes;
  std::optional<int> threads, width;
  bool quick = false;
  bool tiny = false;
};

/// The folders searched for the suite when --scenes is not given, in order: ./scenes, the installed share folder
/// next to the binary (bin/../share/conetrace/scenes), and for a binary still in its build folder the source tree
/// it was built from (an installed or copied binary never reads the source tree).
std::vector<fs::path> sceneDirCandidates() {
  std::vector<fs::path> dirs{"scenes"};
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return dirs;
  dirs.push_back((exe.parent_path() / CONETRACE_INSTALLED_SCENES).lexically_normal());
  const fs::path build = fs::weakly_canonical(CONETRACE_BUILD_DIR, ec);
  if (!ec && exe.string().rfind(build.string() + "/", 0) == 0) dirs.emplace_back(CONETRACE_SOURCE_SCENES);
  return dirs;
}

/// The first candidate folder that holds the suite's first scene; nullopt when none does.
std::optional<std::string> findScenesDir(const std::vector<fs::path>& candidates, const std::string& firstScene) {
  for (const fs::path& d : candidates)
    if (fs::exists(d / (firstScene + ".json"))) return d.string();
  return std::nullopt;
}

int runBenchCommand(const BenchArgs& a) {
  BenchConfig config = a.tiny ? BenchConfig::tiny() : BenchConfig::paper(a.quick);
  config.suite = a.suite;
  config.scenes = suiteScenes(a.suite);
  config.scaling = config.scaling && a.suite == "paper";  // the triangle-count row belongs to the paper's bunny
  config.outDir = a.out;
  if (!a.scenes.empty()) {
    config.scenesDir = a.scenes;
  } else {
    const std::vector<fs::path> candidates = sceneDirCandidates();
    const std::optional<std::string> found = findScenesDir(candidates, config.scenes.front().name);
    if (!found) {
      std::string looked, files;
      for (const fs::path& d : candidates) looked += (looked.empty() ? "" : ", ") + d.string();
      for (const BenchScene& s : config.scenes) files += (files.empty() ? "" : ", ") + s.name + ".json";
      fmt::print(stderr, "conetrace bench: cannot find the scene suite '{}' ({}) in {}; pass --scenes DIR\n", a.suite,
                 files, looked);
      return kExitBadInput;
    }
    config.scenesDir = *found;
  }
  fmt::print(stderr, "bench: scenes from {}\n", config.scenesDir);
  if (a.threads) config.threads = *a.threads;
  if (a.width) config.width = *a.width;
  config.progress = [](const std::string& line) { fmt::print(stderr, "bench {}\n", line); };
  try {
    const BenchResults r = runBench(config);
    fmt::print("bench: {} runs in {} -> {}/report.md, {}/results.json\n", r.runs.size(),
               formatDuration(r.wallSeconds), a.out, a.out);
    for (const SceneSummary& s : r.summaries)
      if (const ConeFigures* f = headlineFigures(s, config.headlineConeBuffer))
        fmt::print("  {} ({}): cone {} RMSE {:.5f}, equal-quality speed-up {}, equal-time error ratio {:.1f}x\n",
                   s.scene, s.info.figure, formatDuration(f->seconds), f->rmse, speedupText(*f),
                   f->equalTimeErrorRatio);
    for (const TargetCheck& t : r.targets) fmt::print("  [{}] {} ({}): {}\n", t.status, t.name, t.target, t.measured);
    return kExitOk;
  } catch (const SceneError& e) {
    fmt::print(stderr, "conetrace bench: {}\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    fmt::print(stderr, "conetrace bench: {}\n", e.what());
    return kExitFailure;
  }
}

}  // namespace

void registerBench(CLI::App& app, CommandAction& action) {
  auto args = std::make_shared<BenchArgs>();
  CLI::App* cmd = app.add_subcommand(
      "bench", "Measure cone tracing against distributed ray tracing on the paper's scenes; write a report");
  cmd->add_option("--suite", args->suite, "Scene suite")->check(CLI::IsMember({"paper", "lights"}))->capture_default_str();
  cmd->add_flag("--quick", args->quick, "Smaller images and a shorter sweep (about 2 minutes on 2 cores)");
  cmd->add_option("--out", args->out, "Output folder (created; references are cached here)")->required();
  cmd->add_option("--scenes", args->scenes, "Folder of the suite's scene files (default: ./scenes, the installed share/conetrace/scenes, or the source tree's)");
  cmd->add_option("--threads", args->threads, "Worker threads (default: all cores)")->check(CLI::Range(1, 1024));
  cmd->add_option("--width", args->width, "Image width (default 320, quick 160); height keeps the aspect ratio")
      ->check(CLI::Range(8, 4096));
  cmd->add_flag("--tiny", args->tiny,
                "Smallest honest run: 32 pixels wide, references at 256 shadow / 64 glossy rays (a smoke test)");
  cmd->callback([&action, args] { action = [args] { return runBenchCommand(*args); }; });
}

}  // namespace ct::app
