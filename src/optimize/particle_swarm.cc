#include "mbtrack/optimize/particle_swarm.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <span>
#include <stdexcept>

#include "mbtrack/core/random.h"
#include "mbtrack/optimize/population.h"

namespace mbtrack {
namespace {

// Dimension-dependent checks of the options; throws std::invalid_argument.
void CheckAgainstProblem(const PsoOptions& options, const Bounds& bounds) {
  for (int dim : options.randomize_dims) {
    if (dim >= bounds.dim()) {
      throw std::invalid_argument("pso: randomize_dims holds " + std::to_string(dim) + ", but the problem has " +
                                  std::to_string(bounds.dim()) + " dimensions");
    }
  }
  if (!options.initial_population.empty()) {
    const std::string message = ValidatePopulation(options.initial_population, options.particles, bounds);
    if (!message.empty()) throw std::invalid_argument("pso: initial_" + message);
  }
  if (options.coarse.objective != nullptr && options.coarse.objective->dim() != bounds.dim()) {
    throw std::invalid_argument("pso: the coarse objective has dimension " +
                                std::to_string(options.coarse.objective->dim()) + ", the problem " +
                                std::to_string(bounds.dim()));
  }
}

}  // namespace

std::string PsoOptions::Validate() const {
  if (particles < 1) {
    return "pso: particles must be at least 1 (got " + std::to_string(particles) + ")";
  }
  if (generations < 1) {
    return "pso: generations must be at least 1 (got " + std::to_string(generations) + ")";
  }
  if (!(c1 >= 0.0) || !(c2 >= 0.0) || !std::isfinite(c1) || !std::isfinite(c2)) {
    return "pso: c1 and c2 must be finite and >= 0 (got " + std::to_string(c1) + ", " + std::to_string(c2) + ")";
  }
  if (!(c1 + c2 > 4.0)) {
    return "pso: c1 + c2 must exceed 4 for the constriction factor (got " + std::to_string(c1 + c2) + ")";
  }
  if (coarse.objective != nullptr && !(coarse.generations >= 0 && coarse.generations < generations)) {
    return "pso: coarse generations must be in [0, generations) (got " + std::to_string(coarse.generations) + " of " +
           std::to_string(generations) + ")";
  }
  if (randomize_every < 0) {
    return "pso: randomize_every must be >= 0 (got " + std::to_string(randomize_every) + ")";
  }
  if (!(randomize_fraction >= 0.0 && randomize_fraction <= 1.0)) {
    return "pso: randomize_fraction must be in [0, 1] (got " + std::to_string(randomize_fraction) + ")";
  }
  for (int dim : randomize_dims) {
    if (dim < 0) return "pso: randomize_dims must be >= 0 (got " + std::to_string(dim) + ")";
  }
  return {};
}

double ConstrictionFactor(double c1, double c2) {
  const double psi = c1 + c2;
  return 2.0 / std::abs(2.0 - psi - std::sqrt(psi * psi - 4.0 * psi));
}

OptimizeSummary MinimizeParticleSwarm(BatchObjective& objective, const Bounds& bounds, const PsoOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  CheckProblem(objective, bounds);
  if (std::string message = options.Validate(); !message.empty()) {
    throw std::invalid_argument(message);
  }
  CheckAgainstProblem(options, bounds);
  const int n = options.particles;
  const size_t d = bounds.dim();
  const double w = ConstrictionFactor(options.c1, options.c2);

  Rng rng(options.seed);
  std::vector<double> x = options.initial_population.empty() ? UniformPopulation(bounds, n, &rng)
                                                             : options.initial_population;  // positions (n x d)
  std::vector<double> v(x.size(), 0.0);                                                     // velocities (n x d)
  std::vector<double> scores(n);                                                            // scores of x (n)
  const int coarse_generations = options.coarse.objective != nullptr ? options.coarse.generations : 0;
  auto scorer = [&](int generation) -> BatchObjective& {
    return generation < coarse_generations ? *options.coarse.objective : objective;
  };
  scorer(0).Evaluate(x, scores);
  SanitizeScores(scores);
  std::vector<double> p = x;              // personal best positions (n x d)
  std::vector<double> p_scores = scores;  // (n)
  std::vector<int> order(n);              // scratch for choosing particles to randomize
  int g = static_cast<int>(std::min_element(scores.begin(), scores.end()) - scores.begin());

  OptimizeSummary summary;
  summary.method = "pso";
  summary.evaluations = n;
  auto end_generation = [&](int generation) {
    summary.best_per_generation.push_back(p_scores[g]);
    if (options.on_generation) {
      options.on_generation(
          {.generation = generation, .best_score = p_scores[g], .positions = x, .scores = scores, .velocities = v});
    }
  };
  end_generation(0);

  const bool can_randomize = options.randomize_every > 0 && !options.randomize_dims.empty();
  const int num_randomized = static_cast<int>(std::lround(options.randomize_fraction * n));
  for (int generation = 1; generation < options.generations; ++generation) {
    if (generation == coarse_generations) {  // the switch to the fine scale: rescore the bests
      objective.Evaluate(p, p_scores);
      SanitizeScores(p_scores);
      summary.evaluations += n;
      g = static_cast<int>(std::min_element(p_scores.begin(), p_scores.end()) - p_scores.begin());
    }
    const std::span<const double> swarm_best = Candidate(p, g, d);
    for (int i = 0; i < n; ++i) {
      const std::span<double> xi = Candidate(x, i, d), vi = Candidate(v, i, d);
      const std::span<const double> own_best = Candidate(p, i, d);
      for (size_t j = 0; j < d; ++j) {
        const double r1 = rng.Uniform(), r2 = rng.Uniform();
        vi[j] = w * (vi[j] + options.c1 * r1 * (own_best[j] - xi[j]) + options.c2 * r2 * (swarm_best[j] - xi[j]));
        const double moved = xi[j] + vi[j];
        const double lo = bounds.lower[j], hi = bounds.upper[j];
        if (moved >= lo && moved <= hi) {
          xi[j] = moved;
        } else if (options.bound_policy == PsoBoundPolicy::kNearestPoint) {
          const double clamped = std::clamp(moved, lo, hi);
          vi[j] = clamped - xi[j];
          xi[j] = clamped;
        } else {
          vi[j] = 0.0;
        }
      }
    }
    if (can_randomize && generation % options.randomize_every == 0) {
      // A partial Fisher-Yates shuffle picks num_randomized distinct particles.
      std::iota(order.begin(), order.end(), 0);
      for (int k = 0; k < num_randomized; ++k) {
        const int pick = k + static_cast<int>(rng.UniformInt(n - k));
        std::swap(order[k], order[pick]);
        const int dim = options.randomize_dims[rng.UniformInt(options.randomize_dims.size())];
        Candidate(x, order[k], d)[dim] = rng.Uniform(bounds.lower[dim], bounds.upper[dim]);
      }
    }
    scorer(generation).Evaluate(x, scores);
    SanitizeScores(scores);
    summary.evaluations += n;
    for (int i = 0; i < n; ++i) {
      if (!(scores[i] < p_scores[i])) continue;
      p_scores[i] = scores[i];
      const std::span<const double> xi = Candidate(x, i, d);
      std::copy(xi.begin(), xi.end(), Candidate(p, i, d).begin());
    }
    for (int i = 0; i < n; ++i) {
      if (p_scores[i] < p_scores[g]) g = i;
    }
    end_generation(generation);
  }

  summary.generations = options.generations;
  summary.best_score = p_scores[g];
  const std::span<const double> best = Candidate(p, g, d);
  summary.best.assign(best.begin(), best.end());
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace mbtrack
