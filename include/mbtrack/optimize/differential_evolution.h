// Differential Evolution, DE/rand/1/bin with a per-generation dither of F, as used by paper D
// (bouncing ball, §3.3) through the SwarmOps library: a box-bounded, derivative-free global
// minimizer for the physics layer's fits of initial state and scene properties.
//
// Paper D defaults (N_G, N_H, F, CR, δ) = (300, 72, 0.9, 0.9, 1.5). δ is read as SwarmOps reads
// its "FRange": at every generation F_g is drawn uniformly from [F − δ, F + δ] and used for every
// mutation of that generation (docs/optimizers.md explains why).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "mbtrack/optimize/batch_objective.h"
#include "mbtrack/optimize/optimize_summary.h"

namespace mbtrack {

/// How a generation is formed.
enum class DeVariant {
  /// Paper D's choice: trial i may use vectors replaced earlier in the same generation, so
  /// trials are built and scored one at a time (n = 1 per Evaluate call).
  kSerial,
  /// Classic DE: a generation of trials built from the previous population only and scored in
  /// one Evaluate call of n = population candidates.
  kParallel,
};

/// What happens to a trial component that mutation put outside its bounds.
enum class DeBoundPolicy {
  /// Move it to the nearest bound (what SwarmOps, and so paper D, does).
  kClamp,
  /// Mirror it back into the box at the bound it crossed (repeatedly if it overshot the whole
  /// range), so it keeps the distance it overshot without piling up on the bound.
  kReflect,
  /// Draw it anew uniformly within its bounds.
  kResample,
};

/// Options of MinimizeDifferentialEvolution; defaults are paper D's.
struct DeOptions {
  /// N_H: hypotheses per generation (at least 4: rand/1 needs three others than the target).
  int population = 72;
  /// N_G: generations, the initial population included (evaluations = population x generations).
  int generations = 300;
  /// Differential weight F, the midpoint of the dither range.
  double f = 0.9;
  /// Crossover probability CR in [0, 1].
  double cr = 0.9;
  /// δ >= 0: half-width of the uniform per-generation dither of F; 0 disables dithering.
  double dither = 1.5;
  /// Serial (paper D) or parallel generations.
  DeVariant variant = DeVariant::kSerial;
  /// Treatment of trial components outside the bounds.
  DeBoundPolicy bound_policy = DeBoundPolicy::kClamp;
  /// Seed of the only random stream of the run.
  std::uint64_t seed = 1;
  /// Optional start (population x dim row-major, inside the bounds); empty = uniform in bounds.
  std::vector<double> initial_population;
  /// Optional, called after every generation.
  GenerationCallback on_generation;

  /// Empty when valid, else a message naming the first bad option. Checks that need the
  /// problem's dimension (initial_population) happen in MinimizeDifferentialEvolution.
  std::string Validate() const;
};

/// Minimizes `objective` over the box `bounds`. All random draws happen on the calling thread
/// from one Rng(options.seed), so the result depends only on the seed and the scores, not on
/// how many threads the objective uses. NaN scores count as +infinity. A trial replaces its
/// target when it scores lower or equal (so the population can drift across plateaus).
/// Throws std::invalid_argument on invalid options, bounds, or initial population.
OptimizeSummary MinimizeDifferentialEvolution(BatchObjective& objective, const Bounds& bounds,
                                              const DeOptions& options);

}  // namespace mbtrack
