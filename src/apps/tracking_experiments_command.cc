// `mbtrack bench tracking`: the command line of the tracking experiments
// (experiments/tracking_experiments.h).
#include <CLI/CLI.hpp>
#include <memory>

#include "mbtrack/apps/cli.h"
#include "mbtrack/experiments/tracking_experiments.h"

namespace mbtrack {

void RegisterTrackingExperimentsCommand(CLI::App* bench) {
  auto o = std::make_shared<TrackingExperimentOptions>();
  CLI::App* cmd = bench->add_subcommand(
      "tracking", "Reproduce paper B's (one hand) or C's (--hands 2) experiments on synthetic data");
  cmd->add_option(
      "--experiment", o->experiment,
      "all | budget | distance | noise | viewpoint | init | baseline | collision (the last two: --hands 2)");
  cmd->add_option("--hands", o->hands, "1 (paper B) or 2 (paper C)");
  cmd->add_option("--out", o->out_dir,
                  "Folder for results.md and the PNG plots (default out/tracking, two hands out/two_hands; the "
                  "committed tables: --out docs/tracking, docs/two_hands)");
  cmd->add_option("--frames", o->frames, "Frames per sequence");
  cmd->add_option("--repetitions", o->repetitions, "Sequences per configuration");
  cmd->add_option("--threads", o->threads, "Threads (0 = all cores)");
  cmd->add_flag("--depth-only", o->depth_only, "Ignore colour (segment by depth)");
  cmd->callback([o, cmd] {
    if (o->hands == 2 && cmd->count("--out") == 0) o->out_dir = "out/two_hands";
    RunTrackingExperiments(*o);
  });
}

}  // namespace mbtrack
