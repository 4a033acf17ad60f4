// Each subcommand lives in its own file and registers itself with the CLI here; the files do parsing only
// and call into the library.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <optional>

namespace ct::app {

/// A registered subcommand runs this when selected; it returns the process exit code.
using CommandAction = std::function<int()>;

void registerRender(CLI::App& app, CommandAction& action);
void registerCompare(CLI::App& app, CommandAction& action);
void registerConeView(CLI::App& app, CommandAction& action);
void registerBench(CLI::App& app, CommandAction& action);

/// --glossy-buffer and --glossy-grid (the scene's glossy_buffer and glossy_grid), shared by render and cone-view so
/// that the debug view traces the render's reflection cones.
inline void addGlossyConeOptions(CLI::App* cmd, std::optional<int>& buffer, std::optional<int>& grid) {
  cmd->add_option("--glossy-buffer", buffer,
                  "Reflection cone buffer N at the first glossy bounce (cone reflections; default 3/8 of the cone buffer)")
      ->check(CLI::Range(8, 256));
  cmd->add_option("--glossy-grid", grid, "Shading grid M x M of the reflection cone buffer (cone reflections; default 5)")
      ->check(CLI::Range(1, 256));
}

/// Exit codes shared by every command.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;    ///< runtime failure (I/O, unreadable image)
inline constexpr int kExitBadInput = 2;   ///< malformed or invalid scene, bad flags

}  // namespace ct::app
