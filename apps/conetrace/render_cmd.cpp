// Placeholder until the render command lands.
#include "commands.h"
namespace ct::app {
void registerRender(CLI::App&, CommandAction&) {}
}  // namespace ct::app
