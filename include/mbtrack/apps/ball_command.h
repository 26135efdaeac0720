// `mbtrack ball ...`: the bouncing-ball commands of issue 5 (attachment D). Each command is a
// Run* function over an options struct, so it can be tested without the command line; the CLI
// only fills the struct. Every Run* prints its report to `out` and throws std::invalid_argument
// or std::runtime_error (naming the file or value) on bad input. RegisterBallCommands (cli.h)
// puts them under `mbtrack ball`; `ball experiments` runs experiments/ball_experiments.h.
#pragma once

#include <cstdint>
#include <optional>
#include <ostream>
#include <string>
#include <utility>

#include "mbtrack/experiments/ball_experiments.h"
#include "mbtrack/experiments/ball_fit_presets.h"

namespace mbtrack {

/// `ball synth`: a random throw, its cameras, observations and ground truth.
struct BallSynthCommandOptions {
  std::string out_dir;
  std::uint64_t seed = 1;
  double noise_m = 0.0;
  double noise_px = 0.0;
  double duration_s = 4.0;
  double fps = 100.0;
  bool synchronized = false;
  std::string occlude;      // "T0,T1" seconds, or empty.
  bool images = false;      // Also render DIR/images/cam<k>/<frame>.png.
  double exposure_s = 0.0;  // Motion blur of the rendered frames.
};
void RunBallSynth(const BallSynthCommandOptions& options, std::ostream& out);

void RunBallFit(const BallFitCommandOptions& options, std::ostream& out);

/// `ball eval`: the paper's metric between a fit and the ground truth, and the spin error.
struct BallEvalCommandOptions {
  std::string fit;
  std::string groundtruth;
};
void RunBallEval(const BallEvalCommandOptions& options, std::ostream& out);

/// `ball plot`: observed vs fitted trajectory as PNG (3D panels, or one camera's image).
struct BallPlotCommandOptions {
  std::string fit;
  std::string observations;
  std::string observations2d;
  std::string cameras;
  int camera = 0;
  std::string groundtruth;  // Optional.
  std::string out;          // PNG.
};
void RunBallPlot(const BallPlotCommandOptions& options, std::ostream& out);

/// `ball detect`: ball detections of an image folder to the observation CSVs.
struct BallDetectCommandOptions {
  std::string images;  // DIR with cam<k>/<frame>.png.
  std::string cameras;
  std::string out_dir;
  int hue_lo = 170;
  int hue_hi = 15;
  int min_saturation = 120;
  int min_value = 60;
  double min_circularity = 0.7;
  double min_fill = 0.65;
};
void RunBallDetect(const BallDetectCommandOptions& options, std::ostream& out);

/// Parses "T0,T1" (seconds, T0 < T1); throws std::invalid_argument naming the value.
std::pair<double, double> ParseTimeWindow(const std::string& text);

}  // namespace mbtrack
