// Priors on hand poses that need no image: attachment B's adjacent-finger interpenetration
// penalty kc(h) = sum over the three adjacent finger pairs (thumb excluded) of -min(phi, 0), phi
// the difference of their absolute abduction angles (radians), positive when the fingers are in
// anatomical order.
#pragma once

#include <span>

#include "mbtrack/model/hand_model.h"

namespace mbtrack {

/// kc(h) for one hand's 27 parameters, radians.
double AdjacentFingerPenalty(const HandModel& model, std::span<const double> params);

}  // namespace mbtrack
