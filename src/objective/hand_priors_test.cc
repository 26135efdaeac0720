#include "mbtrack/objective/hand_priors.h"

#include <gtest/gtest.h>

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
  EXPECT_EQ(HandInterpenetrationMm(Kinematics(left, {300, 0, 600}), r), 0.0);
  for (double dx : {120.0, 80.0, 40.0, 0.0}) {
    EXPECT_GT(HandInterpenetrationMm(Kinematics(left, {dx, 0, 600}), r), 5.0) << "dx " << dx;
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
    EXPECT_NEAR(HandInterpenetrationMm(a, b), ref, 1e-9 * (1 + ref));
    EXPECT_NEAR(HandInterpenetrationMm(b, a), ref, 1e-9 * (1 + ref));
  }
}

}  // namespace
}  // namespace mbtrack
