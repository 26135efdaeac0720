#include "mbtrack/objective/hand_priors.h"

#include <algorithm>
#include <cmath>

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

double HandInterpenetrationMm(HandSpheres a, HandSpheres b) {
  // Bounding spheres first: hands apart (the common case) cost two loops, not 625 pairs.
  const auto bound = [](HandSpheres spheres) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const Sphere& s : spheres) c += s.centre;
    c /= kHandCollisionSpheres;
    double r = 0;
    for (const Sphere& s : spheres) r = std::max(r, (s.centre - c).norm() + s.radius);
    return Sphere{c, r};
  };
  const Sphere ba = bound(a), bb = bound(b);
  if ((ba.centre - bb.centre).norm() >= ba.radius + bb.radius) return 0;
  double depth = 0;
  for (const Sphere& sa : a) {
    if ((sa.centre - bb.centre).norm() >= sa.radius + bb.radius) continue;
    for (const Sphere& sb : b) {
      const double r = sa.radius + sb.radius;
      const double d2 = (sa.centre - sb.centre).squaredNorm();
      if (d2 < r * r) depth += r - std::sqrt(d2);
    }
  }
  return depth;
}

}  // namespace mbtrack
