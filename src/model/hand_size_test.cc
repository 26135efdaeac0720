#include "mbtrack/model/hand_size.h"

#include <gtest/gtest.h>

#include <cmath>

#include "mbtrack/core/random.h"
#include "mbtrack/model/hand_model.h"

namespace mbtrack {
namespace {

// Keypoints of the 21-point convention: 5, 9, 13, 17 the finger MCPs; 2-4 the thumb's MCP, IP, tip.
double Distance(const std::array<Eigen::Vector3d, kHandKeypoints>& k, int a, int b) { return (k[a] - k[b]).norm(); }

std::array<double, kHandParams> RandomPose(Rng& rng) {
  std::array<double, kHandParams> p{};
  const Bounds b = HandModel::ParamBounds();
  for (int i = 0; i < kHandParams; ++i) p[i] = rng.Uniform(b.lower[i], b.upper[i]);
  p[0] = p[1] = 0;
  p[2] = 500;
  return p;
}

TEST(HandSize, TheDefaultSizeLeavesTheSpecAlone) {
  const HandSpec a = HandSpec::Default(), b = ResizeHandSpec(a, {});
  Rng rng(5);
  const auto p = RandomPose(rng);
  const auto ka = HandModel(a).Keypoints(p), kb = HandModel(b).Keypoints(p);
  for (int i = 0; i < kHandKeypoints; ++i) EXPECT_NEAR((ka[i] - kb[i]).norm(), 0.0, 1e-12);
}

TEST(HandSize, EachFactorChangesItsOwnDimensionsOnly) {
  Rng rng(7);
  const HandSpec base = HandSpec::Default();
  for (int trial = 0; trial < 20; ++trial) {
    const auto p = RandomPose(rng);
    const HandSize size{rng.Uniform(0.8, 1.2), rng.Uniform(0.8, 1.3), rng.Uniform(0.9, 1.1)};
    const auto k0 = HandModel(base).Keypoints(p), k = HandModel(ResizeHandSpec(base, size)).Keypoints(p);
    // Bone lengths of the fingers and the thumb's phalanges: scale x finger_length.
    for (int digit = 0; digit < kNumDigits; ++digit) {
      const int first = 1 + 4 * digit;
      for (int j = digit == 0 ? 1 : 0; j < 3; ++j) {
        EXPECT_NEAR(Distance(k, first + j, first + j + 1),
                    size.scale * size.finger_length * Distance(k0, first + j, first + j + 1), 1e-9);
      }
    }
    // The MCPs lie in the palm's plane: their spread across it grows with the width, their
    // offsets along it only with the scale.
    const HandModel resized(ResizeHandSpec(base, size));
    const auto &d0 = base.digits, d = resized.scaled_spec().digits;
    for (int f = 1; f < kNumDigits; ++f) {
      EXPECT_NEAR(d[f].base_mm.x(), size.scale * size.palm_width * d0[f].base_mm.x(), 1e-9);
      EXPECT_NEAR(d[f].base_mm.y(), size.scale * d0[f].base_mm.y(), 1e-9);
    }
    EXPECT_NEAR(resized.scaled_spec().palm.half_width_mm, size.scale * size.palm_width * base.palm.half_width_mm, 1e-9);
    EXPECT_NEAR(resized.scaled_spec().palm.half_thickness_mm, size.scale * base.palm.half_thickness_mm, 1e-9);
  }
}

TEST(HandSize, InvalidFactorsAreRejectedWithTheirName) {
  EXPECT_NE((HandSize{0.4, 1, 1}.Validate().find("scale")), std::string::npos);
  EXPECT_NE((HandSize{1, std::nan(""), 1}.Validate().find("palm_width")), std::string::npos);
  EXPECT_NE((HandSize{1, 1, 2.5}.Validate().find("finger_length")), std::string::npos);
  EXPECT_THROW(ResizeHandSpec(HandSpec::Default(), {1, 1, 0}), std::invalid_argument);
}

}  // namespace
}  // namespace mbtrack
