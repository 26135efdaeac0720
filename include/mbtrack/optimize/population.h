// Populations for the population-based optimizers (PSO, DE): the uniform start of a global
// search, the "previous solution plus perturbations" start of a tracking frame (papers A, B, C),
// and the checks both optimizers apply to a problem and to a caller-given population.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "mbtrack/core/random.h"
#include "mbtrack/optimize/batch_objective.h"

namespace mbtrack {

/// Candidate i, a span of its d values, of a row-major population (a vector or a span).
template <typename Population>
auto Candidate(Population& population, int i, size_t d) {
  return std::span(population).subspan(static_cast<size_t>(i) * d, d);
}

/// n candidates uniform in the bounds, n x bounds.dim() row-major; draws in row order.
std::vector<double> UniformPopulation(const Bounds& bounds, int n, Rng* rng);

/// The start of a tracking frame: candidate 0 is `center` exactly, every other candidate is
/// center[j] + spread[j] * N(0, 1) in each dimension j, clamped into the bounds.
/// Returns n x bounds.dim() row-major. Throws std::invalid_argument if n < 1, the sizes differ
/// from bounds.dim(), a spread is negative or not finite, or `center` lies outside the bounds.
std::vector<double> PerturbedPopulation(std::span<const double> center, std::span<const double> spread, int n,
                                        const Bounds& bounds, Rng* rng);

/// Empty when `population` holds n x bounds.dim() finite values inside the bounds, else a
/// message naming the first offending candidate and dimension.
std::string ValidatePopulation(std::span<const double> population, int n, const Bounds& bounds);

/// Throws std::invalid_argument if the bounds are invalid or their dimension differs from the
/// objective's.
void CheckProblem(const BatchObjective& objective, const Bounds& bounds);

/// Maps NaN scores to +infinity, so a failed evaluation never wins a comparison.
void SanitizeScores(std::span<double> scores);

}  // namespace mbtrack
