// Placeholder until the compare command lands.
#include "commands.h"
namespace ct::app {
void registerCompare(CLI::App&, CommandAction&) {}
}  // namespace ct::app
