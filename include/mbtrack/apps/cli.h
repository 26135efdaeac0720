// The `mbtrack` command-line tool: a thin dispatcher over the Run* functions of each command.
#pragma once

namespace CLI {
class App;
}

namespace mbtrack {

/// Parses argv, runs the chosen command, returns the process exit code. Never throws: errors
/// are printed as "mbtrack: error: ..." with exit code 1 (2 for command-line usage errors).
int RunCli(int argc, char** argv);

// Each command family registers its subcommands on the app (or on the `bench` group).
void RegisterRenderCommands(CLI::App* app, CLI::App* bench);
void RegisterBenchOptimizeCommand(CLI::App* bench);
void RegisterBallCommands(CLI::App* app);
void RegisterTrackCommands(CLI::App* app);
void RegisterRecordCommand(CLI::App* app);
void RegisterTrackingExperimentsCommand(CLI::App* bench);
void RegisterDemoCommand(CLI::App* app);
void RegisterDataCommands(CLI::App* app);
void RegisterPlotCommand(CLI::App* app);

}  // namespace mbtrack
