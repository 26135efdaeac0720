#include "mbtrack/track/hand_search.h"

#include <gtest/gtest.h>

namespace mbtrack {
namespace {

TEST(ObjectiveTrend, JumpsOnlyOverTheRecentMedianOnceEnoughFramesAreKnown) {
  ObjectiveTrend trend(2.0);
  for (int i = 0; i < ObjectiveTrend::kMinFrames - 1; ++i) {
    trend.RecordGood(5.0);
    EXPECT_FALSE(trend.Jumped(100.0)) << "after " << i + 1 << " frames";
  }
  trend.RecordGood(5.0);
  EXPECT_FALSE(trend.Jumped(10.0));  // exactly twice the median
  EXPECT_TRUE(trend.Jumped(10.01));
  // One outlier does not move the median.
  trend.RecordGood(50.0);
  EXPECT_TRUE(trend.Jumped(10.01));
  trend.Reset();
  EXPECT_FALSE(trend.Jumped(100.0));
}

TEST(ObjectiveTrend, ForgetsFramesOutsideItsWindow) {
  ObjectiveTrend trend(1.5);
  for (int i = 0; i < ObjectiveTrend::kWindow; ++i) trend.RecordGood(4.0);
  EXPECT_TRUE(trend.Jumped(8.0));
  // The hands move into a pose with a higher E for good: after a window the trend follows.
  for (int i = 0; i < ObjectiveTrend::kWindow; ++i) trend.RecordGood(8.0);
  EXPECT_FALSE(trend.Jumped(8.0));
}

TEST(ObjectiveTrend, OffNeverJumps) {
  ObjectiveTrend trend;
  for (int i = 0; i < ObjectiveTrend::kWindow; ++i) trend.RecordGood(1.0);
  EXPECT_FALSE(trend.Jumped(1e9));
}

TEST(ReinitSchedule, BacksOffWhileTheTrackedPoseKeepsWinning) {
  ReinitSchedule s(3);
  int due_at[4], n = 0;
  for (int frame = 0; frame < 60 && n < 4; ++frame) {
    if (s.Due()) {
      due_at[n++] = frame;
      s.Kept();
    }
    s.Record(false);
  }
  ASSERT_EQ(n, 4);
  EXPECT_EQ(due_at[0], 2);              // the third doubtful frame
  EXPECT_EQ(due_at[1], due_at[0] + 6);  // then 6, 12, 24 frames later
  EXPECT_EQ(due_at[2], due_at[1] + 12);
  EXPECT_EQ(due_at[3], due_at[2] + 24);
  s.Record(true);  // a good frame starts the count again
  s.Record(false);
  s.Record(false);
  EXPECT_TRUE(s.Due());
}

}  // namespace
}  // namespace mbtrack
