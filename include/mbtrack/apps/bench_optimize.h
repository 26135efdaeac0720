// `mbtrack bench optimize`: PSO or DE from a uniform start on a standard test function, over
// seeds 1..K, reporting the spread of final values and the cost, so optimizer settings (e.g.
// the trackers' 64 x 25 PSO, the ball fit's 72 x 300 DE) can be compared on known problems.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mbtrack/optimize/differential_evolution.h"
#include "mbtrack/optimize/test_functions.h"

namespace mbtrack {

/// The optimizers the bench can run.
enum class BenchAlgorithm { kPso, kDe };

/// "pso" or "de"; nullopt for anything else.
std::optional<BenchAlgorithm> ParseBenchAlgorithm(std::string_view name);

/// Options of RunBenchOptimize; unset sizes take the algorithm's paper defaults.
struct BenchOptimizeOptions {
  BenchAlgorithm algorithm = BenchAlgorithm::kPso;
  TestFunction function = TestFunction::kSphere;
  /// Problem dimension (27 = one hand, 54 = two hands).
  int dim = 27;
  /// Particles (PSO) or hypotheses (DE) per generation; default 64 (PSO) or 72 (DE).
  std::optional<int> population;
  /// Generations including the initial one; default 25 (PSO) or 300 (DE).
  std::optional<int> generations;
  /// Runs with seeds 1..seeds.
  int seeds = 10;
  /// Threads that evaluate a generation; 0 = all cores.
  int threads = 0;
  /// DE only: serial (paper D) or parallel generations.
  DeVariant de_variant = DeVariant::kSerial;
  /// DE only: half-width δ of the per-generation dither of F (paper D: 1.5).
  double de_dither = DeOptions{}.dither;
  /// DE only: treatment of trial components outside the box.
  DeBoundPolicy de_bound_policy = DeOptions{}.bound_policy;

  /// Empty when valid, else a message naming the offending command-line option.
  std::string Validate() const;
};

/// Final values of the runs and what they cost.
struct BenchOptimizeResult {
  /// One line describing the configuration, e.g. "pso 64 x 25 on rastrigin, dim 27".
  std::string setup;
  /// Final best value of each run, in seed order.
  std::vector<double> finals;
  double best = 0.0;
  /// Median of `finals` (mean of the middle two for an even count).
  double median = 0.0;
  double worst = 0.0;
  /// Objective evaluations per run.
  std::int64_t evaluations_per_run = 0;
  /// Wall-clock seconds of all runs together.
  double seconds = 0.0;
  int threads = 0;

  /// Several "key: value" lines, the last one "median_best: <median>".
  std::string Report() const;
};

/// Runs the configured optimizer once per seed. Throws std::invalid_argument on invalid options.
BenchOptimizeResult RunBenchOptimize(const BenchOptimizeOptions& options);

}  // namespace mbtrack
