#include "mbtrack/optimize/differential_evolution.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <initializer_list>
#include <span>
#include <stdexcept>

#include "mbtrack/core/random.h"
#include "mbtrack/optimize/population.h"

namespace mbtrack {
namespace {

// Folds `value` into [lo, hi] as a mirror would, with period 2 (hi - lo).
double Reflect(double value, double lo, double hi) {
  const double width = hi - lo;
  if (width <= 0.0) return lo;
  double t = std::fmod(value - lo, 2.0 * width);
  if (t < 0.0) t += 2.0 * width;
  return lo + (t > width ? 2.0 * width - t : t);
}

// Uniform index in [0, n) other than those in `excluded` (rejection; n > excluded.size()).
int DrawIndexExcept(Rng* rng, int n, std::initializer_list<int> excluded) {
  while (true) {
    const int r = static_cast<int>(rng->UniformInt(n));
    if (std::find(excluded.begin(), excluded.end(), r) == excluded.end()) return r;
  }
}

// Builds the DE/rand/1/bin trial for target i from `population` (n x d) into `trial` (d).
// Draw order per trial, fixed for reproducibility: r1, r2, r3, the forced index, one uniform per
// dimension for crossover, then one uniform per resampled component.
void BuildTrial(std::span<const double> population, int n, int i, double f, const Bounds& bounds,
                const DeOptions& options, Rng* rng, std::span<double> trial) {
  const size_t d = trial.size();
  const int r1 = DrawIndexExcept(rng, n, {i});
  const int r2 = DrawIndexExcept(rng, n, {i, r1});
  const int r3 = DrawIndexExcept(rng, n, {i, r1, r2});
  const size_t forced = rng->UniformInt(d);
  const std::span<const double> target = Candidate(population, i, d), base = Candidate(population, r1, d),
                                a = Candidate(population, r2, d), b = Candidate(population, r3, d);
  for (size_t j = 0; j < d; ++j) {
    const bool take_mutant = rng->Uniform() < options.cr || j == forced;
    trial[j] = take_mutant ? base[j] + f * (a[j] - b[j]) : target[j];
  }
  for (size_t j = 0; j < d; ++j) {
    const double lo = bounds.lower[j], hi = bounds.upper[j];
    if (trial[j] >= lo && trial[j] <= hi) continue;
    switch (options.bound_policy) {
      case DeBoundPolicy::kClamp:
        trial[j] = std::clamp(trial[j], lo, hi);
        break;
      case DeBoundPolicy::kReflect:
        trial[j] = Reflect(trial[j], lo, hi);
        break;
      case DeBoundPolicy::kResample:
        trial[j] = rng->Uniform(lo, hi);
        break;
    }
  }
}

std::string VariantName(DeVariant variant) {
  return variant == DeVariant::kSerial ? "de/rand/1/bin serial" : "de/rand/1/bin parallel";
}

}  // namespace

std::string DeOptions::Validate() const {
  if (population < 4) {
    return "de: population must be at least 4 (got " + std::to_string(population) + ")";
  }
  if (generations < 1) {
    return "de: generations must be at least 1 (got " + std::to_string(generations) + ")";
  }
  if (!std::isfinite(f)) return "de: f must be finite (got " + std::to_string(f) + ")";
  if (!(cr >= 0.0 && cr <= 1.0)) return "de: cr must be in [0, 1] (got " + std::to_string(cr) + ")";
  if (!(dither >= 0.0) || !std::isfinite(dither)) {
    return "de: dither must be finite and >= 0 (got " + std::to_string(dither) + ")";
  }
  return {};
}

OptimizeSummary MinimizeDifferentialEvolution(BatchObjective& objective, const Bounds& bounds,
                                              const DeOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  CheckProblem(objective, bounds);
  if (std::string message = options.Validate(); !message.empty()) {
    throw std::invalid_argument(message);
  }
  const int n = options.population;
  const size_t d = bounds.dim();
  if (!options.initial_population.empty()) {
    const std::string message = ValidatePopulation(options.initial_population, n, bounds);
    if (!message.empty()) throw std::invalid_argument("de: initial_" + message);
  }

  Rng rng(options.seed);
  std::vector<double> population =
      options.initial_population.empty() ? UniformPopulation(bounds, n, &rng) : options.initial_population;  // (n x d)
  std::vector<double> scores(n);                                                                             // (n)
  objective.Evaluate(population, scores);
  SanitizeScores(scores);

  OptimizeSummary summary;
  summary.method = VariantName(options.variant);
  summary.evaluations = n;
  const auto best = std::min_element(scores.begin(), scores.end()) - scores.begin();
  summary.best_score = scores[best];
  const std::span<const double> best_row = Candidate(population, static_cast<int>(best), d);
  summary.best.assign(best_row.begin(), best_row.end());

  auto end_generation = [&](int generation) {
    summary.best_per_generation.push_back(summary.best_score);
    if (options.on_generation) {
      options.on_generation({.generation = generation,
                             .best_score = summary.best_score,
                             .positions = population,
                             .scores = scores,
                             .velocities = {}});
    }
  };
  // Selection: ties go to the trial; the overall best changes only on strict improvement.
  auto select = [&](int i, std::span<const double> trial, double trial_score) {
    if (!(trial_score <= scores[i])) return;
    std::copy(trial.begin(), trial.end(), Candidate(population, i, d).begin());
    scores[i] = trial_score;
    if (trial_score < summary.best_score) {
      summary.best_score = trial_score;
      summary.best.assign(trial.begin(), trial.end());
    }
  };
  end_generation(0);

  // Serial: one trial (d); parallel: a whole generation of trials (n x d).
  const int batch = options.variant == DeVariant::kSerial ? 1 : n;
  std::vector<double> trials(static_cast<size_t>(batch) * d);
  std::vector<double> trial_scores(batch);
  for (int generation = 1; generation < options.generations; ++generation) {
    const double f =
        options.dither > 0.0 ? rng.Uniform(options.f - options.dither, options.f + options.dither) : options.f;
    if (options.variant == DeVariant::kSerial) {
      for (int i = 0; i < n; ++i) {
        BuildTrial(population, n, i, f, bounds, options, &rng, trials);
        objective.Evaluate(trials, trial_scores);
        SanitizeScores(trial_scores);
        select(i, trials, trial_scores[0]);
      }
    } else {
      for (int i = 0; i < n; ++i) {
        BuildTrial(population, n, i, f, bounds, options, &rng, Candidate(trials, i, d));
      }
      objective.Evaluate(trials, trial_scores);
      SanitizeScores(trial_scores);
      for (int i = 0; i < n; ++i) {
        select(i, Candidate(trials, i, d), trial_scores[i]);
      }
    }
    summary.evaluations += n;
    end_generation(generation);
  }
  summary.generations = options.generations;
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace mbtrack
