// The options of `mbtrack ball fit` and how they configure a fit of 3D observations (the real
// datasets' presets): shared by the command and the real-data ball experiments
// (experiments/ball_experiments.h).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "mbtrack/io/ball_files.h"
#include "mbtrack/physics/ball_fit.h"

namespace mbtrack {

/// `ball fit`: the physical explanation of 3D or 2D observations.
struct BallFitCommandOptions {
  std::string observations;    // 3D CSV, or
  std::string observations2d;  // 2D CSV of camera `camera` in `cameras`.
  std::string cameras;
  int camera = 0;
  std::string out;    // FIT.json.
  std::string scene;  // Optional throw JSON whose scene properties are known.
  int threads = 0;
  std::uint64_t seed = 1;
  int population = 36;  // 36 x 600 = paper D's budget of 21,600 simulations.
  int generations = 600;
  std::string variant = "serial";  // "serial" (paper D) or "parallel".
  int stages = 4;
  int refine_simulations = 600;
  int restarts = 2;
  int depth_hops = 2;            // 2D only.
  std::string loss = "squared";  // Refinement loss: "squared" or "distance".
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

// At least this many observations for a fit: 15 unknowns, 3 numbers per 3D observation.
inline constexpr int kMinFitObservations = 6;

// "A,B,..." as `count` finite numbers; throws naming the option.
std::vector<double> ParseNumbers(const std::string& text, size_t count, const std::string& option);

// Real recordings end where the ball hits something that is not the table (a net, a
// catcher): the observations from there on are left out, with a warning.
BallObservations3d UntilNonTableImpact(const BallObservations3d& obs, const BallWorld& world, const std::string& path,
                                       std::vector<std::string>* warnings);

// The table of a 3D fit and where its height came from.
struct TableChoice {
  std::string source;  // "option", "estimated from N bounces", "format default".
  int observed_bounces = 0;
};

// Sets the world's table and the real presets (spin bound, priors) for 3D observations read
// from `path` in `format`, as RunBallFit documents. Throws for "auto" without a bounce.
TableChoice ConfigureFit3d(const BallFitCommandOptions& o, BallFileFormat format, const BallObservations3d& obs,
                           const std::string& path, BallFitOptions* fo);

}  // namespace mbtrack
