// Priors on hand poses that need no image: attachment B's adjacent-finger interpenetration
// penalty kc(h) = sum over the three adjacent finger pairs (thumb excluded) of -min(phi, 0), phi
// the difference of their absolute abduction angles (radians), positive when the fingers are in
// anatomical order; and the interpenetration of two hands' collision spheres (attachment C
// mentions collision models tried and dropped for speed; issue 4 measures one).
#pragma once

#include <span>

#include "mbtrack/model/hand_model.h"

namespace mbtrack {

/// kc(h) for one hand's 27 parameters, radians.
double AdjacentFingerPenalty(const HandModel& model, std::span<const double> params);

/// Interpenetration of two hands, mm: the sum over every pair (sphere of a, sphere of b) of the
/// collision spheres of max(0, r_a + r_b - |c_a - c_b|). 0 when the hands do not touch.
double HandInterpenetrationMm(HandSpheres a, HandSpheres b);

}  // namespace mbtrack
