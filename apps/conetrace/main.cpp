// conetrace: soft shadows and glossy reflections by cone tracing. Subcommands: render, compare, ...
#include <fmt/core.h>

#include <exception>

#include "commands.h"

int main(int argc, char** argv) {
  CLI::App app{"conetrace: soft shadows and glossy reflections with cone tracing"};
  app.set_version_flag("--version", std::string("conetrace ") + CONETRACE_VERSION);
  app.require_subcommand(1);

  ct::app::CommandAction action;
  ct::app::registerRender(app, action);
  ct::app::registerCompare(app, action);
  ct::app::registerConeView(app, action);
  ct::app::registerBench(app, action);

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
