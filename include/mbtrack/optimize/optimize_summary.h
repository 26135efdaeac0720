// What the population-based optimizers (PSO, DE) report: the final result as a Summary with a
// one-line and a full report, and an optional per-generation view for logs, plots and tests.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <span>
#include <string>
#include <vector>

namespace mbtrack {

/// Result of one optimizer run. A generation is one evaluated population, the initial one
/// included, so evaluations = population x generations (the papers' budgets, e.g. 64 x 25).
struct OptimizeSummary {
  /// Which algorithm and variant produced this, e.g. "pso" or "de/rand/1/bin serial".
  std::string method;
  /// Best parameters found (dim).
  std::vector<double> best;
  /// Objective value of `best`; +infinity if every evaluation returned NaN or +infinity.
  double best_score = std::numeric_limits<double>::infinity();
  /// Number of candidates scored by the objective.
  std::int64_t evaluations = 0;
  /// Number of generations run (the initial population is generation 0).
  int generations = 0;
  /// Best score seen up to and including each generation (generations entries, non-increasing).
  std::vector<double> best_per_generation;
  /// Wall-clock time of the run in seconds (informative only; never part of a comparison).
  double seconds = 0.0;

  /// E.g. "pso: best 1.234e-05 after 1600 evaluations (25 generations, 0.003 s)".
  std::string OneLine() const;
  /// Multi-line report: the one-liner, the best parameters and the convergence curve.
  std::string FullReport() const;
};

/// A view of the population after a generation was evaluated; spans are valid only during the
/// callback. The randomness of a run never depends on what a callback does.
struct GenerationReport {
  /// 0 for the initial population, then 1, 2, ...
  int generation = 0;
  /// Best score so far (equals best_per_generation[generation]).
  double best_score = 0.0;
  /// Current positions, population x dim row-major (DE: the population after selection).
  std::span<const double> positions;
  /// Scores of `positions` (population).
  std::span<const double> scores;
  /// PSO only: velocities that produced `positions` (population x dim); empty for DE.
  std::span<const double> velocities;
};

/// Called once per generation on the calling thread, e.g. to log or plot convergence.
using GenerationCallback = std::function<void(const GenerationReport&)>;

}  // namespace mbtrack
