#include "mbtrack/io/frame_tracker.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>
#include <vector>

namespace mbtrack {
namespace {

Camera SmallCamera() {
  Camera c;
  c.intrinsics = {160, 120, 150, 150, 79.5, 59.5};
  return c;
}

TEST(FrameTrackerOptions, ValidateNamesTheCommandLinesOption) {
  FrameTrackerOptions o;
  EXPECT_EQ(o.Validate(), "");
  o.hands = 3;
  EXPECT_EQ(o.Validate(), "--hands must be 1 or 2");
  o = {};
  o.side = "up";
  EXPECT_NE(o.Validate().find("--side must be right, left or auto"), std::string::npos);
  o = {};
  o.view = "sideways";
  EXPECT_NE(o.Validate().find("--view"), std::string::npos);
  o = {};
  o.collision_weight = -1;
  EXPECT_EQ(o.Validate(), "--collision-weight must be >= 0");
  EXPECT_THROW(FrameTracker(SmallCamera(), o), std::invalid_argument);
}

TEST(FrameTrackerOptions, TwoHandDefaultsAreAttachmentCs) {
  EXPECT_EQ(DefaultTrackerOptions(1).generations, 25);
  EXPECT_EQ(DefaultTrackerOptions(2).generations, 45);
  EXPECT_EQ(DefaultTrackerOptions(2).verdict.min_precision, 0.5);
}

TEST(FrameTracker, EmptyFrameGivesARecordWithAStatus) {
  for (int hands : {1, 2}) {
    FrameTrackerOptions o;
    o.hands = hands;
    o.tracker = DefaultTrackerOptions(hands);
    o.threads = 1;
    FrameTracker tracker(SmallCamera(), o);
    const FrameOutcome out = tracker.Track(7, Image<float>(160, 120, 0.0f), Image<Rgb8>(160, 120, Rgb8{0, 0, 0}));
    EXPECT_EQ(out.status, TrackStatus::kNoDepth);
    EXPECT_FALSE(out.has_pose);
    EXPECT_EQ(out.record.frame, 7);
    EXPECT_EQ(out.record.status, "no_depth");
    EXPECT_TRUE(out.record.hands.empty());
    EXPECT_TRUE(out.keypoints.empty());
  }
}

TEST(FrameTracker, RejectsAColourImageOfAnotherSizeAndWrongPoseSizes) {
  FrameTracker tracker(SmallCamera(), FrameTrackerOptions{});
  EXPECT_THROW(tracker.Track(0, Image<float>(160, 120, 500.0f), Image<Rgb8>(80, 60)), std::invalid_argument);
  EXPECT_THROW(tracker.SetPose(std::vector<double>(54, 0.0)), std::invalid_argument);
}

// A skin-coloured disc in front of a wall, both with depth. (The hand selection rejects a flat
// disc, so both paths end in no_hand here; whole sequences were compared byte for byte, with
// their poses, in docs/performance.md.)
void SkinDiscFrame(Image<float>* depth_mm, Image<Rgb8>* rgb) {
  *depth_mm = Image<float>(160, 120, 900.0f);
  *rgb = Image<Rgb8>(160, 120, Rgb8{60, 90, 160});
  for (int y = 0; y < 120; ++y) {
    for (int x = 0; x < 160; ++x) {
      if ((x - 80) * (x - 80) + (y - 60) * (y - 60) > 400) continue;
      (*depth_mm)(x, y) = 600.0f;
      (*rgb)(x, y) = Rgb8{200, 140, 110};
    }
  }
}

TEST(FrameTracker, ASkinMapComputedAheadTracksLikeTheColourFrame) {
  FrameTrackerOptions o;
  o.threads = 1;
  Image<float> depth_mm;
  Image<Rgb8> rgb;
  SkinDiscFrame(&depth_mm, &rgb);
  const TimedSkinMap timed = FrameSkinMap(o, rgb, 160, 120);
  const Image<std::uint8_t>& skin = timed.mask;
  EXPECT_GE(timed.ms, 0);
  SkinDetectorOptions raw = o.skin;
  raw.keep_largest_blob = false;
  raw.dilation_radius_px = 0;
  const Image<std::uint8_t> expected = DetectSkin(o.skin_model, rgb, raw);
  ASSERT_EQ(skin.pixels().size(), expected.pixels().size());
  EXPECT_TRUE(std::equal(skin.pixels().begin(), skin.pixels().end(), expected.pixels().begin()));
  EXPECT_GT(std::count(skin.pixels().begin(), skin.pixels().end(), 1), 1000);  // the disc

  FrameTracker from_colour(SmallCamera(), o), from_skin(SmallCamera(), o);
  for (int frame = 0; frame < 2; ++frame) {
    const FrameOutcome a = from_colour.Track(frame, depth_mm, rgb);
    const FrameOutcome b = from_skin.Track(frame, depth_mm, FrameSkinMap(o, rgb, 160, 120).mask, 1.5);
    EXPECT_EQ(a.record.status, b.record.status);
    EXPECT_EQ(a.objective, b.objective);
    ASSERT_EQ(a.record.hands.size(), b.record.hands.size());
    for (size_t h = 0; h < a.record.hands.size(); ++h) EXPECT_EQ(a.record.hands[h].params, b.record.hands[h].params);
    EXPECT_EQ(b.skin_ms, 1.5);
  }
  // Without colour, or with depth only, there is no skin map; a colour image of another size is
  // an error naming both sizes.
  EXPECT_TRUE(FrameSkinMap(o, Image<Rgb8>(), 160, 120).mask.empty());
  FrameTrackerOptions depth_only = o;
  depth_only.depth_only = true;
  EXPECT_TRUE(FrameSkinMap(depth_only, rgb, 160, 120).mask.empty());
  EXPECT_THROW(FrameSkinMap(o, rgb, 320, 240), std::invalid_argument);
  EXPECT_THROW(from_skin.Track(2, depth_mm, Image<std::uint8_t>(80, 60, 0), 0), std::invalid_argument);
}

}  // namespace
}  // namespace mbtrack
