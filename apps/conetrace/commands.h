// Each subcommand lives in its own file and registers itself with the CLI here; the files do parsing only
// and call into the library.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>

namespace ct::app {

/// A registered subcommand runs this when selected; it returns the process exit code.
using CommandAction = std::function<int()>;

void registerRender(CLI::App& app, CommandAction& action);
void registerCompare(CLI::App& app, CommandAction& action);
void registerConeView(CLI::App& app, CommandAction& action);
void registerBench(CLI::App& app, CommandAction& action);

/// Exit codes shared by every command.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;    ///< runtime failure (I/O, unreadable image)
inline constexpr int kExitBadInput = 2;   ///< malformed or invalid scene, bad flags

}  // namespace ct::app
