// The bouncing-ball experiments of issue 5 (attachment D): the paper's synthetic protocol and
// the real-data experiments, as experiment definitions that `mbtrack ball experiments` runs.
// Each prints its report to `out` and throws std::invalid_argument or std::runtime_error
// (naming the file or value) on bad input.
#pragma once

#include <cstdint>
#include <ostream>
#include <string>

namespace mbtrack {

/// `ball experiments`: the paper's synthetic protocol, single-camera 3D, occlusion and spin
/// inference; writes experiments.md, runs.csv and PNG plots into out_dir.
struct BallExperimentsOptions {
  std::string out_dir = "out/ball";
  int repetitions = 5;
  std::uint64_t seed = 1;
  int threads = 0;        // Fits run in parallel, one thread each.
  int generations = 600;  // Per fit (population 36).
  /// When set, the real-data experiments instead (RunBallRealExperiments): the folder with
  /// tt3d/ and spindoe/ (e.g. ../shared/realdata/ball).
  std::string real;
};
void RunBallExperiments(const BallExperimentsOptions& options, std::ostream& out);

/// `ball experiments --real DIR`: every trajectory of DIR/spindoe (spin against the measured
/// spin of index.csv, perpendicular to the flight) and DIR/tt3d (fit of the whole trajectory;
/// fit before the first bounce, prediction of the next `predict_s`), with `ball fit`'s real
/// presets; writes real.md, real_runs.csv and PNG plots into out_dir.
struct BallRealExperimentsOptions {
  std::string data_dir;
  std::string out_dir = "out/ball";
  int threads = 0;
  std::uint64_t seed = 1;
  double predict_s = 0.2;
  /// Only files whose number has this parity (0 even, 1 odd; -1 all): for tuning on a half.
  int parity = -1;
};
void RunBallRealExperiments(const BallRealExperimentsOptions& options, std::ostream& out);

}  // namespace mbtrack
