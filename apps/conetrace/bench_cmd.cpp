// `conetrace bench [--suite paper] [--quick] --out DIR`: the paper-table harness (parsing only; the harness is
// src/bench/bench.h).
#include <fmt/core.h>

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "bench/bench.h"
#include "bench/bench_math.h"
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

/// ./scenes when it holds the suite, else the scenes/ folder of the source tree above the binary.
std::string findScenesDir() {
  if (fs::exists("scenes/three-spheres.json")) return "scenes";
  std::error_code ec;
  fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return "scenes";
  for (p = p.parent_path(); !p.empty() && p != p.root_path(); p = p.parent_path())
    if (fs::exists(p / "scenes" / "three-spheres.json")) return (p / "scenes").string();
  return "scenes";
}

int runBenchCommand(const BenchArgs& a) {
  BenchConfig config = a.tiny ? BenchConfig::tiny() : BenchConfig::paper(a.quick);
  config.suite = a.suite;
  config.outDir = a.out;
  config.scenesDir = a.scenes.empty() ? findScenesDir() : a.scenes;
  if (a.threads) config.threads = *a.threads;
  if (a.width) config.width = *a.width;
  config.progress = [](const std::string& line) { fmt::print(stderr, "bench {}\n", line); };
  try {
    const BenchResults r = runBench(config);
    fmt::print("bench: {} runs in {} -> {}/report.md, {}/results.json\n", r.runs.size(),
               formatDuration(r.wallSeconds), a.out, a.out);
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
  cmd->add_option("--suite", args->suite, "Scene suite")->check(CLI::IsMember({"paper"}))->capture_default_str();
  cmd->add_flag("--quick", args->quick, "Smaller images and a shorter sweep (about 2 minutes on 2 cores)");
  cmd->add_option("--out", args->out, "Output folder (created; references are cached here)")->required();
  cmd->add_option("--scenes", args->scenes, "Folder of the suite's scene files (default: ./scenes or the source tree's)");
  cmd->add_option("--threads", args->threads, "Worker threads (default: all cores)")->check(CLI::Range(1, 1024));
  cmd->add_option("--width", args->width, "Image width (default 320, quick 160); height keeps the aspect ratio")
      ->check(CLI::Range(8, 4096));
  // Hidden: a 32-pixel-wide smoke-test configuration.
  cmd->add_flag("--tiny", args->tiny, "")->group("");
  cmd->callback([&action, args] { action = [args] { return runBenchCommand(*args); }; });
}

}  // namespace ct::app
