#include "mbtrack/optimize/population.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace mbtrack {

std::vector<double> UniformPopulation(const Bounds& bounds, int n, Rng* rng) {
  const int d = bounds.dim();
  std::vector<double> population(static_cast<size_t>(n) * d);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < d; ++j) {
      population[i * d + j] = rng->Uniform(bounds.lower[j], bounds.upper[j]);
    }
  }
  return population;
}

std::vector<double> PerturbedPopulation(std::span<const double> center, std::span<const double> spread, int n,
                                        const Bounds& bounds, Rng* rng) {
  const int d = bounds.dim();
  if (n < 1) throw std::invalid_argument("PerturbedPopulation: n must be at least 1");
  if (static_cast<int>(center.size()) != d || static_cast<int>(spread.size()) != d) {
    throw std::invalid_argument("PerturbedPopulation: center has " + std::to_string(center.size()) + " and spread " +
                                std::to_string(spread.size()) + " values, bounds have " + std::to_string(d) +
                                " dimensions");
  }
  for (int j = 0; j < d; ++j) {
    if (!(spread[j] >= 0.0) || !std::isfinite(spread[j])) {
      throw std::invalid_argument("PerturbedPopulation: spread of dimension " + std::to_string(j) +
                                  " must be finite and >= 0 (got " + std::to_string(spread[j]) + ")");
    }
  }
  std::string message = ValidatePopulation(center, 1, bounds);
  if (!message.empty()) throw std::invalid_argument("PerturbedPopulation: center: " + message);

  std::vector<double> population(static_cast<size_t>(n) * d);
  std::copy(center.begin(), center.end(), population.begin());
  for (int i = 1; i < n; ++i) {
    for (int j = 0; j < d; ++j) {
      population[i * d + j] = std::clamp(center[j] + spread[j] * rng->Normal(), bounds.lower[j], bounds.upper[j]);
    }
  }
  return population;
}

std::string ValidatePopulation(std::span<const double> population, int n, const Bounds& bounds) {
  const int d = bounds.dim();
  if (population.size() != static_cast<size_t>(n) * d) {
    return "population has " + std::to_string(population.size()) + " values, expected " + std::to_string(n) + " x " +
           std::to_string(d);
  }
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < d; ++j) {
      const double value = population[i * d + j];
      // Written so that NaN fails too.
      if (!(value >= bounds.lower[j] && value <= bounds.upper[j])) {
        return "population: candidate " + std::to_string(i) + ", dimension " + std::to_string(j) + ": value " +
               std::to_string(value) + " is outside [" + std::to_string(bounds.lower[j]) + ", " +
               std::to_string(bounds.upper[j]) + "]";
      }
    }
  }
  return {};
}

void CheckProblem(const BatchObjective& objective, const Bounds& bounds) {
  const std::string message = bounds.Validate();
  if (!message.empty()) throw std::invalid_argument(message);
  if (objective.dim() != bounds.dim()) {
    throw std::invalid_argument("objective has dimension " + std::to_string(objective.dim()) + " but bounds have " +
                                std::to_string(bounds.dim()));
  }
}

void SanitizeScores(std::span<double> scores) {
  for (double& score : scores) {
    if (std::isnan(score)) score = std::numeric_limits<double>::infinity();
  }
}

}  // namespace mbtrack
