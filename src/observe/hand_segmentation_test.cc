#include "mbtrack/observe/hand_segmentation.h"

#include <gtest/gtest.h>

namespace mbtrack {
namespace {

// A 640x480 frame: a wall at 2 m and two square "hands" (60x60 px) at the given depths, the
// first centred at column 200, the second at column 440.
struct TwoBlobFrame {
  Image<float> depth{640, 480, 2000.0f};
  Image<std::uint8_t> skin{640, 480, 0};
  TwoBlobFrame(float first_mm, float second_mm) {
    for (int y = 210; y < 270; ++y) {
      for (int x = 0; x < 60; ++x) {
        depth(170 + x, y) = first_mm;
        depth(410 + x, y) = second_mm;
        skin(170 + x, y) = skin(410 + x, y) = 1;
      }
    }
  }
};

TEST(HandSegmentation, KeepsBothHandsOfTwoBlobsAroundEitherPreviousPalm) {
  const Camera camera;
  const TwoBlobFrame f(600, 900);
  HandSegmentationOptions o;
  o.max_regions = 2;
  // Skin: depth gated around each previous palm, 300 mm apart in depth.
  const Eigen::Vector3d palms[2] = {camera.Unproject(200, 240, 600), camera.Unproject(440, 240, 900)};
  const HandSegmentation both = SegmentHand(f.depth, &f.skin, camera, palms, o);
  EXPECT_EQ(both.pixels, 2 * 3600);
  const HandSegmentation near_only = SegmentHand(f.depth, &f.skin, camera, std::span(palms, 1), o);
  EXPECT_EQ(near_only.pixels, 3600);  // the far blob is outside the first palm's window
  // Regions largest first, with their 3D centroids.
  const std::vector<MaskRegion> regions = LargestRegions(both, camera, 2);
  ASSERT_EQ(regions.size(), 2u);
  EXPECT_EQ(regions[0].pixels, 3600);
  EXPECT_NEAR(regions[0].centroid_mm.z() + regions[1].centroid_mm.z(), 1500, 1e-3);
  EXPECT_EQ(LargestRegions(both, camera, 1).size(), 1u);
}

TEST(HandSegmentation, DepthOnlyFirstFrameKeepsAsManyRegionsAsHands) {
  const Camera camera;
  const TwoBlobFrame f(600, 620);  // two hands side by side, nearest surfaces
  HandSegmentationOptions o;
  const HandSegmentation one = SegmentHand(f.depth, nullptr, camera, {}, o);
  EXPECT_EQ(one.pixels, 3600);
  o.max_regions = 2;
  const HandSegmentation two = SegmentHand(f.depth, nullptr, camera, {}, o);
  EXPECT_EQ(two.pixels, 7200);
  EXPECT_LT(two.box[0], 200);
  EXPECT_GT(two.box[2], 440);
  HandSegmentationOptions bad;
  bad.max_regions = 0;
  EXPECT_FALSE(bad.Validate().empty());
}

}  // namespace
}  // namespace mbtrack
