#include <CLI/CLI.hpp>

#include "mbtrack/apps/cli.h"

namespace mbtrack {

void RegisterRenderCommands(CLI::App* /*app*/, CLI::App* /*bench*/) {}

}  // namespace mbtrack
