// The interface between search (PSO, DE) and everything it optimizes: a box-bounded parameter
// space and an objective that scores a whole population in one call (so the renderer can tile
// it, threads can share it, and a GPU backend could slot in).
#pragma once

#include <span>

#include "mbtrack/core/bounds.h"

namespace mbtrack {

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
