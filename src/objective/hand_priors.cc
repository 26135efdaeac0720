#include "mbtrack/objective/hand_priors.h"

#include <algorithm>

namespace mbtrack {

double AdjacentFingerPenalty(const HandModel& model, std::span<const double> params) {
  double penalty = 0;
  // Abduction is positive towards the thumb, so the more radial finger of each pair (index
  // before middle, ...) must have the larger absolute angle.
  for (int d = 1; d + 1 < kNumDigits; ++d) {
    const double phi = model.AbductionAngle(params, d) - model.AbductionAngle(params, d + 1);
    penalty += -std::min(phi, 0.0);
  }
  return penalty;
}

}  // namespace mbtrack
