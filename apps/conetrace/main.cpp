// conetrace: soft shadows and glossy reflections by cone tracing. Subcommands: render, compare, ...
#include <fmt/core.h>

#include <exception>

#include "commands.h"
#include "io/atomic_file.h"
#include "scene/scene_json.h"

int main(int argc, char** argv) {
  CLI::App app{"conetrace: soft shadows and glossy reflections with cone tracing"};
  app.set_version_flag("--version", std::string("conetrace ") + CONETRACE_VERSION);
  app.require_subcommand(1);

  ct::removeTemporariesOnSignals();  // SIGINT/SIGTERM/SIGHUP: no output and no temporary is left
  ct::app::CommandAction action;
  ct::app::registerRender(app, action);
  ct::app::registerCompare(app, action);
  ct::app::registerConeView(app, action);
  ct::app::registerBench(app, action);

  // A mistyped command gets a hint rather than CLI11's bare "a subcommand is required".
  if (argc > 1 && argv[1][0] != '-') {
    const std::string given = argv[1];
    std::string best;
    size_t bestDistance = 3;  // suggest only close names
    bool known = false;
    for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
      known |= sub->get_name() == given;
      const size_t d = ct::editDistance(given, sub->get_name());
      if (d < bestDistance) bestDistance = d, best = sub->get_name();
    }
    if (!known) {
      fmt::print(stderr, "conetrace: unknown command '{}'{} Commands: render, compare, cone-view, bench (see "
                 "conetrace --help).\n", given, best.empty() ? "." : fmt::format("; did you mean '{}'?", best));
      return ct::app::kExitBadInput;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : ct::app::kExitBadInput;
  }
  try {
    return action ? action() : ct::app::kExitBadInput;
  } catch (const std::exception& e) {
    fmt::print(stderr, "conetrace: error: {}\n", e.what());
    return ct::app::kExitFailure;
  }
}
