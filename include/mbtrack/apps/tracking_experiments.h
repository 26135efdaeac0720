// `mbtrack bench tracking`: the analogues of attachment B's Fig. 2 and Fig. 4 on synthetic
// sequences with ground truth: error against the PSO budget, distance, noise and viewpoint, and
// the single-frame initialization histogram. Writes markdown tables and PNG plots.
#pragma once

#include <string>

namespace mbtrack {

struct TrackingExperimentOptions {
  std::string experiment = "all";  // all | budget | distance | noise | viewpoint | init | speed
  std::string out_dir = "docs/tracking";
  int frames = 60;       // frames per synthetic sequence
  int repetitions = 3;   // sequences (seeds) per configuration
  int threads = 0;       // 0 = all cores
  bool depth_only = false;

  std::string Validate() const;
};

/// Runs the experiments; returns the markdown report (also written to out_dir/results.md).
std::string RunTrackingExperiments(const TrackingExperimentOptions& options);

}  // namespace mbtrack
