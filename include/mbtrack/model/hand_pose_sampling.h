// Random hand poses for tests, benchmarks and synthetic data.
#pragma once

#include <array>

#include "mbtrack/core/random.h"
#include "mbtrack/model/hand_model.h"

namespace mbtrack {

/// A pose with every angle uniform within its anatomical bounds, a uniformly random orientation
/// (unit quaternion) and the palm centre at `position_mm`.
std::array<double, kHandParams> RandomHandPose(Rng& rng, const Eigen::Vector3d& position_mm);

/// A uniformly distributed unit quaternion (w, x, y, z) (Shoemake's method).
Eigen::Quaterniond RandomRotation(Rng& rng);

}  // namespace mbtrack
