#include "mbtrack/objective/hand_priors.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "mbtrack/core/random.h"

namespace mbtrack {
namespace {

HandKinematics Kinematics(const HandModel& model, const Eigen::Vector3d& palm_mm) {
  HandKinematics k;
  model.Compute(HandModel::OpenPalmPose(palm_mm, model.side()), &k);
  return k;
}

// The brute-force definition, without the bounding-sphere shortcut.
double ReferenceInterpenetration(const HandKinematics& a, const HandKinematics& b) {
  double depth = 0;
  for (const Sphere& sa : a.collision_spheres) {
    for (const Sphere& sb : b.collision_spheres) {
      depth += std::max(0.0, sa.radius + sb.radius - (sa.centre - sb.centre).norm());
    }
  }
  return depth;
}

TEST(HandInterpenetration, ZeroForHandsApartPositiveWhenTheyOverlap) {
  const HandModel left(HandSpec::Default(), Side::kLeft), right(HandSpec::Default(), Side::kRight);
  const HandKinematics r = Kinematics(right, {0, 0, 600});
  EXPECT_EQ(HandInterpenetrationMm(Kinematics(left, {300, 0, 600}).collision_spheres, r.collision_spheres), 0.0);
  for (double dx : {120.0, 80.0, 40.0, 0.0}) {
    EXPECT_GT(HandInterpenetrationMm(Kinematics(left, {dx, 0, 600}).collision_spheres, r.collision_spheres), 5.0)
        << "dx " << dx;
  }
}

TEST(HandInterpenetration, EqualsTheBruteForceSumAndIsSymmetric) {
  const HandModel left(HandSpec::Default(), Side::kLeft), right(HandSpec::Default(), Side::kRight);
  Rng rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    auto pa = HandModel::OpenPalmPose({rng.Uniform(-100, 100), rng.Uniform(-60, 60), 600}, Side::kLeft);
    auto pb = HandModel::OpenPalmPose({0, 0, 600 + rng.Uniform(-40, 40)}, Side::kRight);
    for (int i = 7; i < kHandParams; ++i) pa[i] = rng.Uniform(0, 0.8);
    HandKinematics a, b;
    left.Compute(pa, &a);
    right.Compute(pb, &b);
    const double ref = ReferenceInterpenetration(a, b);
    EXPECT_NEAR(HandInterpenetrationMm(a.collision_spheres, b.collision_spheres), ref, 1e-9 * (1 + ref));
    EXPECT_NEAR(HandInterpenetrationMm(b.collision_spheres, a.collision_spheres), ref, 1e-9 * (1 + ref));
  }
}

// Attachment B's kc(h) by hand: absolute abduction angles (rest + parameter) of index, middle,
// ring, little; each adjacent pair out of anatomical order adds the size of its inversion.
TEST(AdjacentFingerPenalty, ZeroInOrderAndTheSumOfInversionsOtherwise) {
  const HandModel model;
  const HandSpec& spec = model.scaled_spec();
  auto params = HandModel::OpenPalmPose({0, 0, 500});
  for (int d = 1; d < kNumDigits; ++d) params[DigitParam(d)] = 0;
  // The rest pose spreads the fingers in order: no penalty.
  EXPECT_EQ(AdjacentFingerPenalty(model, params), 0.0);
  // Absolute angles index 0, middle 0.1, ring 0.3, little 0.6 rad: three inversions,
  // 0.1 + 0.2 + 0.3.
  const double absolute[kNumDigits] = {0, 0.0, 0.1, 0.3, 0.6};
  for (int d = 1; d < kNumDigits; ++d) params[DigitParam(d)] = absolute[d] - spec.digits[d].rest_abduction_rad;
  EXPECT_NEAR(AdjacentFingerPenalty(model, params), 0.6, 1e-12);
  // Only pairs count, not the order of non-neighbours: index 0.2, middle 0.1, ring 0.15,
  // little 0.05 has one inversion (middle, ring) of 0.05.
  const double one[kNumDigits] = {0, 0.2, 0.1, 0.15, 0.05};
  for (int d = 1; d < kNumDigits; ++d) params[DigitParam(d)] = one[d] - spec.digits[d].rest_abduction_rad;
  EXPECT_NEAR(AdjacentFingerPenalty(model, params), 0.05, 1e-12);
  // The thumb is excluded, and flexion does not enter.
  const double before = AdjacentFingerPenalty(model, params);
  params[DigitParam(0)] += 0.7;
  for (int d = 1; d < kNumDigits; ++d) params[DigitParam(d) + 1] += 0.4;
  EXPECT_EQ(AdjacentFingerPenalty(model, params), before);
}

TEST(AdjacentFingerPenalty, MatchesTheDefinitionOnRandomPosesOfBothSides) {
  Rng rng(11);
  for (Side side : {Side::kRight, Side::kLeft}) {
    const HandModel model(HandSpec::Default(), side);
    for (int trial = 0; trial < 200; ++trial) {
      auto params = HandModel::OpenPalmPose({0, 0, 500}, side);
      for (int i = 7; i < kHandParams; ++i) params[i] = rng.Uniform(-0.5, 0.5);
      double reference = 0;
      for (int d = 1; d + 1 < kNumDigits; ++d) {
        const double a = model.scaled_spec().digits[d].rest_abduction_rad + params[DigitParam(d)];
        const double b = model.scaled_spec().digits[d + 1].rest_abduction_rad + params[DigitParam(d + 1)];
        reference += std::max(0.0, b - a);
      }
      EXPECT_NEAR(AdjacentFingerPenalty(model, params), reference, 1e-12);
    }
  }
}

}  // namespace
}  // namespace mbtrack
