#include "mbtrack/core/bounds.h"

#include <cmath>

namespace mbtrack {

std::string Bounds::Validate() const {
  if (lower.size() != upper.size()) return "bounds: lower and upper have different sizes";
  if (lower.empty()) return "bounds: dimension must be at least 1";
  for (size_t i = 0; i < lower.size(); ++i) {
    if (!std::isfinite(lower[i]) || !std::isfinite(upper[i]) || lower[i] > upper[i]) {
      return "bounds: dimension " + std::to_string(i) + " has an invalid range [" + std::to_string(lower[i]) + ", " +
             std::to_string(upper[i]) + "]";
    }
  }
  return {};
}

Bounds Bounds::Uniform(int dim, double lo, double hi) {
  return {std::vector<double>(dim, lo), std::vector<double>(dim, hi)};
}

void Bounds::Append(const Bounds& other) {
  lower.insert(lower.end(), other.lower.begin(), other.lower.end());
  upper.insert(upper.end(), other.upper.begin(), other.upper.end());
}

}  // namespace mbtrack
