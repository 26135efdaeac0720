// `mbtrack ball ...`: the bouncing-ball commands of issue 5 (attachment D). Each command is a
// Run* function over an options struct, so it can be tested without the command line; the CLI
// only fills the struct. Every Run* prints its report to `out` and throws std::invalid_argument
// or std::runtime_error (naming the file or value) on bad input. RegisterBallCommands (cli.h)
// puts them under `mbtrack ball`.
#pragma once

#include <cstdint>
#include <optional>
#include <ostream>
#include <string>
#include <utility>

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
  std::string occlude;        // "T0,T1" seconds, or empty.
  bool images = false;        // Also render DIR/images/cam<k>/<frame>.png.
  double exposure_s = 0.0;    // Motion blur of the rendered frames.
};
void RunBallSynth(const BallSynthCommandOptions& options, std::ostream& out);

/// `ball fit`: the physical explanation of 3D or 2D observations.
struct BallFitCommandOptions {
  std::string observations;     // 3D CSV, or
  std::string observations2d;   // 2D CSV of camera `camera` in `cameras`.
  std::string cameras;
  int camera = 0;
  std::string out;              // FIT.json.
  std::string scene;            // Optional throw JSON whose scene properties are known.
  int threads = 0;
  std::uint64_t seed = 1;
  int population = 36;             // 36 x 600 = paper D's budget of 21,600 simulations.
  int generations = 600;
  std::string variant = "serial";  // "serial" (paper D) or "parallel".
  int stages = 4;
  int refine_simulations = 600;
  int restarts = 2;
  int depth_hops = 2;             // 2D only.
  std::string loss = "squared";   // Refinement loss: "squared" or "distance".
  double radius_m = 0.02;
  double mass_kg = 0.0027;
  double trajectory_rate_hz = 200.0;  // Sampling of the fitted trajectory in FIT.json.
  /// Layout of --observations: "auto" (detected), "csv", "tt3d" or "spindoe". The real
  /// datasets' layouts also choose their defaults below ("real" presets); csv keeps the
  /// synthetic defaults (table plane z = 0, unbounded, no priors, spin <= 300 rad/s).
  std::string format = "auto";
  /// Table plane height: empty = the format's default (csv: 0; real: estimated from the
  /// observed bounces, else the dataset's nominal height), "auto" = estimated from the bounces
  /// (an error without one), or a number (m).
  std::string table_z_m;
  /// Table extent "XMIN,XMAX,YMIN,YMAX" (m), "none" (unbounded), or empty = the format's
  /// default (csv: unbounded; real: an ITTF table centred on the origin, long side along y).
  std::string table_xy_m;
  /// K/m range "LO,HI" (1/rad, any sign), "physical" (the prior range from the ball's radius,
  /// mass and air_density, BallFitOptions), or empty = the format's default (csv: the paper's
  /// -0.02,0.02; real: physical).
  std::string magnus_range;
  double air_density_kg_m3 = 1.204;
  /// Per-axis spin bound (rad/s); <= 0: the format's default (csv 300, real 600).
  double max_spin_rad_s = 0.0;
  /// Scene priors: "none", "table-tennis" (BallTableTennisPriors), or empty = the format's
  /// default (csv none, real table-tennis).
  std::string priors;
  /// Wall-clock safety net (s, BallFitOptions::time_limit_s); < 0: the format's default
  /// (real 2, csv 10), 0: none.
  double time_limit_s = -1.0;
};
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
  std::string images;   // DIR with cam<k>/<frame>.png.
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

/// `ball experiments`: the paper's synthetic protocol, single-camera 3D, occlusion and spin
/// inference; writes experiments.md, runs.csv and PNG plots into out_dir.
struct BallExperimentsCommandOptions {
  std::string out_dir = "out/ball";
  int repetitions = 5;
  std::uint64_t seed = 1;
  int threads = 0;           // Fits run in parallel, one thread each.
  int generations = 600;     // Per fit (population 36).
  /// When set, the real-data experiments instead (RunBallRealExperiments): the folder with
  /// tt3d/ and spindoe/ (e.g. ../shared/realdata/ball).
  std::string real;
};
void RunBallExperiments(const BallExperimentsCommandOptions& options, std::ostream& out);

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

/// Parses "T0,T1" (seconds, T0 < T1); throws std::invalid_argument naming the value.
std::pair<double, double> ParseTimeWindow(const std::string& text);

}  // namespace mbtrack
