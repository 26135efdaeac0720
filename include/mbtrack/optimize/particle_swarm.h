// Particle Swarm Optimization with a constriction factor, as the hand trackers of papers A
// (hand + object, §2.4), B (single hand, §2.4) and C (two hands, §2.5) use it: a box-bounded,
// derivative-free minimizer whose every generation is one batch for the renderer, with the
// papers' two bound policies and B/C's partial randomization against swarm collapse.
//
//   v <- w (v + c1 r1 (P - x) + c2 r2 (G - x)),   x <- x + v,
//   w = 2 / |2 - psi - sqrt(psi^2 - 4 psi)|,      psi = c1 + c2 > 4,
// with r1, r2 ~ U[0, 1) drawn per particle and dimension, P a particle's best position so far,
// G the swarm's, and zero initial velocities.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "mbtrack/optimize/batch_objective.h"
#include "mbtrack/optimize/optimize_summary.h"

namespace mbtrack {

/// What happens when a velocity component would carry a particle out of its box.
enum class PsoBoundPolicy {
  /// Paper B: the particle moves to the nearest point inside the box (the component is
  /// clamped), and that velocity component becomes the move actually made, so x_new = x + v
  /// still holds and the next step does not start from the full outward velocity.
  kNearestPoint,
  /// Paper A: the offending velocity component is zeroed and the particle does not move in that
  /// dimension this generation.
  kZeroVelocity,
};

/// Coarse to fine: a cheaper stand-in for the objective (e.g. the same comparison on a smaller
/// tile) scores the first generations. At the switch the personal bests are rescored by the
/// objective (one more batch of `particles`), because the two scales' scores are not comparable:
/// a best found on the coarse scale must not outrank every fine score by a rounding of pixels.
struct PsoCoarseStage {
  /// Not owned; must outlive the run. Null = no coarse stage.
  BatchObjective* objective = nullptr;
  /// Generations [0, generations) are scored by `objective`; must be < PsoOptions::generations
  /// so that the result is the objective's.
  int generations = 0;
};

/// Options of MinimizeParticleSwarm; defaults are paper B's (64 particles x 25 generations).
struct PsoOptions {
  /// N: particles per generation.
  int particles = 64;
  /// G: generations, the initial population included (evaluations = particles x generations).
  int generations = 25;
  /// Cognitive component c1 (attraction to the particle's own best).
  double c1 = 2.8;
  /// Social component c2 (attraction to the swarm's best); c1 + c2 must exceed 4.
  double c2 = 1.3;
  /// Treatment of moves that would leave the box.
  PsoBoundPolicy bound_policy = PsoBoundPolicy::kNearestPoint;
  /// Partial randomization (papers B, C): every `randomize_every` generations (0 = never),
  /// round(randomize_fraction x particles) distinct particles, chosen at random, each get one
  /// dimension drawn from `randomize_dims` resampled uniformly within its bounds (velocity
  /// kept). Nothing happens while `randomize_dims` is empty.
  int randomize_every = 3;
  /// Fraction of the particles disturbed at a randomization, in [0, 1].
  double randomize_fraction = 0.5;
  /// Dimensions eligible for randomization, e.g. the 20 finger angles of a hand.
  std::vector<int> randomize_dims;
  /// Seed of the only random stream of the run.
  std::uint64_t seed = 1;
  /// Optional start (particles x dim row-major, inside the bounds), e.g. from
  /// PerturbedPopulation for tracking; empty = uniform in the bounds.
  std::vector<double> initial_population;
  /// Optional, called after every generation.
  GenerationCallback on_generation;
  /// Optional coarse-to-fine schedule; off by default.
  PsoCoarseStage coarse;

  /// Empty when valid, else a message naming the first bad option. Checks that need the
  /// problem's dimension (randomize_dims, initial_population) happen in MinimizeParticleSwarm.
  std::string Validate() const;
};

/// Clerc's constriction factor w = 2 / |2 - psi - sqrt(psi^2 - 4 psi)| for psi = c1 + c2 > 4
/// (about 0.7298 for psi = 4.1).
double ConstrictionFactor(double c1, double c2);

/// Minimizes `objective` over the box `bounds`; each generation is one Evaluate call of
/// `particles` candidates. All random draws happen on the calling thread from one
/// Rng(options.seed), so the result depends only on the seed and the scores, not on how many
/// threads the objective uses. NaN scores count as +infinity; a best changes only on strict
/// improvement. Throws std::invalid_argument on invalid options, bounds, or initial population.
OptimizeSummary MinimizeParticleSwarm(BatchObjective& objective, const Bounds& bounds, const PsoOptions& options);

}  // namespace mbtrack
