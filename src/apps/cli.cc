#include "mbtrack/apps/cli.h"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "mbtrack/apps/selection_bench.h"

namespace mbtrack {

int RunCli(int argc, char** argv) {
  CLI::App app{"mbtrack: model-based 3D tracking of hands, objects and bouncing balls"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "mbtrack 0.1.0");
  CLI::App* bench = app.add_subcommand("bench", "Benchmarks of the hot paths");
  bench->require_subcommand(1);

  RegisterRenderCommands(&app, bench);
  RegisterBenchOptimizeCommand(bench);
  RegisterBallCommands(&app);
  RegisterTrackCommands(&app);
  RegisterRecordCommand(&app);
  RegisterTrackingExperimentsCommand(bench);
  RegisterSelectionBenchCommand(bench);
  RegisterDemoCommand(&app);
  RegisterDataCommands(&app);
  RegisterPlotCommand(&app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mbtrack: error: %s\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace mbtrack
