#include "mbtrack/io/frame_tracker.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace mbtrack
