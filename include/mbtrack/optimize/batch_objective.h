// The interface between search (PSO, DE) and everything it optimizes: a box-bounded parameter
// space and an objective that scores a whole population in one call (so the renderer can tile
// it, threads can share it, and a GPU backend could slot in).
#pragma once

#include <span>
#include <string>
#include <vector>

namespace mbtrack {

/// Per-dimension box bounds, lower[i] <= upper[i].
struct Bounds {
  std::vector<double> lower;
  std::vector<double> upper;

  int dim() const { return static_cast<int>(lower.size()); }
  /// Empty when valid, else a message naming the first bad dimension.
  std::string Validate() const;
  /// Same bounds in every one of `dim` dimensions.
  static Bounds Uniform(int dim, double lo, double hi);
};

/// Scores populations; lower is better. Implementations may parallelise internally but must
/// give the same scores whatever the thread count.
class BatchObjective {
 public:
  virtual ~BatchObjective() = default;
  /// Dimension of one candidate.
  virtual int dim() const = 0;
  /// params: n x dim() row-major (n = scores.size()); writes one score per candidate.
  virtual void Evaluate(std::span<const double> params, std::span<double> scores) = 0;
};

}  // namespace mbtrack
