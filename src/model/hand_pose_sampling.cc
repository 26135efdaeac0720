#include "mbtrack/model/hand_pose_sampling.h"

#include <cmath>
#include <numbers>

namespace mbtrack {

Eigen::Quaterniond RandomRotation(Rng& rng) {
  const double u1 = rng.Uniform(), u2 = rng.Uniform(), u3 = rng.Uniform();
  const double a = std::sqrt(1 - u1), b = std::sqrt(u1);
  const double t2 = 2 * std::numbers::pi * u2, t3 = 2 * std::numbers::pi * u3;
  return Eigen::Quaterniond(b * std::cos(t3), a * std::sin(t2), a * std::cos(t2), b * std::sin(t3));
}

std::array<double, kHandParams> RandomHandPose(Rng& rng, const Eigen::Vector3d& position_mm) {
  const Bounds bounds = HandModel::ParamBounds();
  std::array<double, kHandParams> p{};
  for (int i = 0; i < 3; ++i) p[kHandPosition + i] = position_mm[i];
  const Eigen::Quaterniond q = RandomRotation(rng);
  p[kHandQuaternion] = q.w();
  p[kHandQuaternion + 1] = q.x();
  p[kHandQuaternion + 2] = q.y();
  p[kHandQuaternion + 3] = q.z();
  for (int i = DigitParam(0); i < kHandParams; ++i) {
    p[i] = rng.Uniform(bounds.lower[i], bounds.upper[i]);
  }
  return p;
}

}  // namespace mbtrack
