// Motion choreography of the synthetic sequences (synth/sequence_synthesizer.h): procedural
// everyday motions of one hand and strongly interacting motions of two, smooth functions of time
// at realistic speeds; SynthesizeMotion (sequence_synthesizer.h) turns one into per-frame hand
// parameters.
#pragma once

#include <string>

namespace mbtrack {

/// Procedural motions. One hand: kWaving .. kGrasp; kEveryday strings those four together with
/// smooth transitions. Two hands (left and right together): kCrossing .. kPalmTouch;
/// kInteraction strings those five together likewise.
enum class HandMotion {
  kWaving,
  kPalmRotation,
  kFingers,
  kGrasp,
  kEveryday,
  kCrossing,     // the hands swap sides, one passing ~70 mm in front of the other
  kOneInFront,   // one hand moves in front of the other, hiding most of it, and back
  kClasping,     // palms together, each hand's fingers wrapped around the other hand
  kInterleaved,  // palms facing, fingers spread and flexed into the other hand's gaps
  kPalmTouch,    // the right index finger (others curled) touches the left palm
  kInteraction,
};
/// "waving", "palm_rotation", "fingers", "grasp", "everyday", "crossing", "one_in_front",
/// "clasping", "interleaved_fingers", "palm_touch", "interaction".
const char* HandMotionName(HandMotion motion);
/// Inverse of HandMotionName; throws std::invalid_argument naming the choices.
HandMotion ParseHandMotion(const std::string& name);
/// Whether `motion` moves two hands.
bool IsTwoHandMotion(HandMotion motion);
/// The default motion for a hand count: kEveryday for 1, kInteraction for 2.
HandMotion DefaultMotion(int hands);

/// Maximum interpenetration of the two hands' collision spheres (HandInterpenetrationMm, a sum
/// over sphere pairs) left in two-hand ground truth; larger overlaps are pushed apart.
inline constexpr double kSynthInterpenetrationToleranceMm = 3.0;

}  // namespace mbtrack
