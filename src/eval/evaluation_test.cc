#include "mbtrack/eval/evaluation.h"

#include <gtest/gtest.h>

#include <sstream>

namespace mbtrack {
namespace {

HandPoseRecord Hand(Side side, double offset_x = 0) {
  HandPoseRecord h;
  h.side = side;
  for (int k = 0; k < kHandKeypoints; ++k) h.keypoints_mm[k] = {10.0 * k + offset_x, -3.0 * k, 500.0 + k};
  return h;
}

PoseRecord Record(int frame, std::vector<HandPoseRecord> hands, std::string status = "") {
  PoseRecord r;
  r.frame = frame;
  r.hands = std::move(hands);
  r.status = std::move(status);
  return r;
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

TEST(Evaluation, KnownErrorsOnHandMadeFrames) {
  std::vector<PoseRecord> truth, est;
  for (int f = 0; f < 4; ++f) truth.push_back(Record(f, {Hand(Side::kRight)}));
  est.push_back(Record(0, {Hand(Side::kRight)}));  // exact
  HandPoseRecord off = Hand(Side::kRight);
  for (auto& p : off.keypoints_mm) p += Eigen::Vector3d(3, 4, 0);  // 5 mm everywhere
  est.push_back(Record(1, {off}));
  HandPoseRecord one = Hand(Side::kRight);
  one.keypoints_mm[5].z() += 50;  // index MCP 50 mm off
  est.push_back(Record(2, {one}));
  // Frame 3 is missing; frame 9 has no ground truth.
  est.push_back(Record(9, {Hand(Side::kRight)}));

  const EvaluationSummary s = Evaluate(est, truth);
  EXPECT_EQ(s.frames.size(), 4u);
  EXPECT_EQ(s.frames_failed, 1);
  EXPECT_EQ(s.extra_estimates, 1);
  ASSERT_EQ(s.hands.size(), 1u);
  EXPECT_EQ(s.hands[0].tracked, 3);
  EXPECT_NEAR(s.hands[0].keypoint_mean_mm[0], 5.0 / 3, 1e-12);
  EXPECT_NEAR(s.hands[0].keypoint_mean_mm[5], 55.0 / 3, 1e-12);
  EXPECT_NEAR(s.mean_keypoint_error_mm, 155.0 / 63, 1e-12);
  EXPECT_NEAR(s.phalanx_mean_mm, 150.0 / 60, 1e-12);
  EXPECT_DOUBLE_EQ(s.within_pct[0], 50.0);
  EXPECT_DOUBLE_EQ(s.within_pct[1], 50.0);
  EXPECT_DOUBLE_EQ(s.within_pct[2], 75.0);
  EXPECT_TRUE(s.frames[3].failed);
  EXPECT_DOUBLE_EQ(s.frames[2].max_mm, 50.0);

  const auto lines = Lines(s.Report());
  ASSERT_GE(lines.size(), 2u);
  EXPECT_EQ(lines[lines.size() - 2], "mean_keypoint_error_mm: 2.46");
  EXPECT_EQ(lines.back(), "frames_within_40mm_max_error_pct: 50.00");
  EXPECT_NE(s.Report().find("index_mcp_mm: 18.33"), std::string::npos);
  EXPECT_NE(s.OneLine().find("1 failed"), std::string::npos);
}

TEST(Evaluation, StatusMeansFailureEvenWithKeypoints) {
  const std::vector<PoseRecord> truth = {Record(0, {Hand(Side::kRight)}), Record(1, {Hand(Side::kRight)})};
  const std::vector<PoseRecord> est = {Record(0, {Hand(Side::kRight, 1)}, "ok"),
                                       Record(1, {Hand(Side::kRight)}, "lost")};
  const EvaluationSummary s = Evaluate(est, truth);
  EXPECT_EQ(s.frames_failed, 1);
  EXPECT_NEAR(s.mean_keypoint_error_mm, 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(s.within_pct[1], 50.0);
}

TEST(Evaluation, TwoHandsAreMatchedBySideAndReportedEach) {
  const std::vector<PoseRecord> truth = {
      Record(0, {Hand(Side::kLeft), Hand(Side::kRight)}), Record(1, {Hand(Side::kLeft), Hand(Side::kRight)}),
      Record(2, {}, "no_hand"),  // nothing to measure: skipped
  };
  const std::vector<PoseRecord> est = {
      Record(0, {Hand(Side::kRight, 4), Hand(Side::kLeft, 2)}),  // order does not matter
      Record(1, {Hand(Side::kLeft, 2)}),                         // right hand missing: failed
  };
  const EvaluationSummary s = Evaluate(est, truth);
  EXPECT_TRUE(s.two_hands);
  EXPECT_EQ(s.groundtruth_frames_without_hand, 1);
  EXPECT_EQ(s.frames_failed, 1);
  ASSERT_EQ(s.hands.size(), 2u);
  for (const HandEvaluation& h : s.hands) {
    EXPECT_EQ(h.tracked, 1);
    EXPECT_EQ(h.frames, 2);
    EXPECT_NEAR(h.mean_mm, h.side == Side::kLeft ? 2.0 : 4.0, 1e-12);
  }
  EXPECT_NEAR(s.mean_keypoint_error_mm, 3.0, 1e-12);
  EXPECT_NE(s.Report().find("left_wrist_mm: 2.00"), std::string::npos);
  EXPECT_NE(s.Report().find("right_hand_mean_mm: 4.00"), std::string::npos);
}

TEST(Evaluation, OneHandRecordsMatchWhateverTheSide) {
  const std::vector<PoseRecord> truth = {Record(0, {Hand(Side::kLeft)})};
  const std::vector<PoseRecord> est = {Record(0, {Hand(Side::kRight, 1)})};
  EXPECT_NEAR(Evaluate(est, truth).mean_keypoint_error_mm, 1.0, 1e-12);
}

TEST(Evaluation, NothingTrackedGivesNanAndZeroPercent) {
  const std::vector<PoseRecord> truth = {Record(0, {Hand(Side::kRight)})};
  const std::vector<PoseRecord> est = {Record(0, {}, "no_depth")};
  const EvaluationSummary s = Evaluate(est, truth);
  EXPECT_TRUE(std::isnan(s.mean_keypoint_error_mm));
  EXPECT_EQ(s.within_pct[1], 0.0);
  EXPECT_EQ(Lines(s.Report()).back(), "frames_within_40mm_max_error_pct: 0.00");
  EXPECT_THROW(Evaluate(est, {Record(0, {}, "no_hand")}), std::invalid_argument);
}

TEST(Evaluation, CoverageAndTheKeypoints2To20Mean) {
  std::vector<PoseRecord> truth, est;
  for (int f = 0; f < 4; ++f) truth.push_back(Record(f, {Hand(Side::kRight)}));
  HandPoseRecord wrist_off = Hand(Side::kRight);
  wrist_off.keypoints_mm[0].x() += 19;  // wrist and thumb CMC off: not in the 2-20 mean
  wrist_off.keypoints_mm[1].x() += 19;
  wrist_off.keypoints_mm[8].x() += 19;  // index tip off: in it
  est.push_back(Record(0, {wrist_off}, "reinitialized"));
  est.push_back(Record(1, {Hand(Side::kRight)}, "tracking"));
  est.push_back(Record(2, {Hand(Side::kRight, 30)}, "lost"));  // a pose, but not trustworthy
  est.push_back(Record(3, {}, "no_hand"));
  const EvaluationSummary s = Evaluate(est, truth);
  EXPECT_EQ(s.frames_failed, 2);
  EXPECT_DOUBLE_EQ(s.pose_coverage_pct(), 50.0);
  EXPECT_DOUBLE_EQ(s.hands[0].coverage_pct(), 50.0);
  EXPECT_NEAR(s.keypoints_2_20_mean_mm, 19.0 / (2 * 19), 1e-12);
  EXPECT_NEAR(s.mean_keypoint_error_mm, 57.0 / (2 * 21), 1e-12);
  // A frame without a pose is a miss of every threshold.
  EXPECT_DOUBLE_EQ(s.within_pct[2], 50.0);
  const std::string report = s.Report();
  EXPECT_NE(report.find("pose_coverage_pct: 50.00\n"), std::string::npos);
  EXPECT_NE(report.find("keypoints_2_20_mean_mm: 0.50\n"), std::string::npos);
  EXPECT_NE(report.find("hand_pose_coverage_pct: 50.00\n"), std::string::npos);
}

TEST(Evaluation, ALostHandOfTwoFailsItsFrame) {
  const std::vector<PoseRecord> truth = {Record(0, {Hand(Side::kLeft), Hand(Side::kRight)})};
  std::vector<PoseRecord> est = {Record(0, {Hand(Side::kLeft), Hand(Side::kRight)}, "tracking")};
  EXPECT_EQ(Evaluate(est, truth).frames_failed, 0);
  est[0].hands[1].status = "lost";
  const EvaluationSummary s = Evaluate(est, truth);
  EXPECT_EQ(s.frames_failed, 1);
  EXPECT_DOUBLE_EQ(s.pose_coverage_pct(), 0.0);
}

TEST(Evaluation, KeypointNames) {
  EXPECT_STREQ(KeypointName(0), "wrist");
  EXPECT_STREQ(KeypointName(1), "thumb_cmc");
  EXPECT_STREQ(KeypointName(8), "index_tip");
  EXPECT_STREQ(KeypointName(20), "little_tip");
}

}  // namespace
}  // namespace mbtrack
