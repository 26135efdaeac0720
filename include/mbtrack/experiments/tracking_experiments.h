// `mbtrack bench tracking`: the analogues of attachment B's Fig. 2 and Fig. 4 (one hand) and of
// attachment C's Figs. 4-7 (--hands 2) on synthetic sequences with ground truth: error against
// the PSO budget, distance, noise and viewpoint, the single-frame initialization histogram, and
// for two hands the baseline of two independent single-hand trackers and the collision term.
// Writes markdown tables and PNG plots.
#pragma once

#include <string>

namespace mbtrack {

struct TrackingExperimentOptions {
  std::string experiment = "all";  // all | budget | distance | noise | viewpoint | init | baseline | collision
  int hands = 1;                   // 1: paper B's experiments; 2: paper C's
  std::string out_dir = "out/tracking";
  int frames = 60;      // frames per synthetic sequence
  int repetitions = 3;  // sequences (seeds) per configuration
  int threads = 0;      // 0 = all cores
  bool depth_only = false;

  std::string Validate() const;
};

/// Runs the experiments; returns the markdown report (also written to out_dir/results.md).
std::string RunTrackingExperiments(const TrackingExperimentOptions& options);

}  // namespace mbtrack
