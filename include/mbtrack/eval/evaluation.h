// Accuracy of estimated hand poses against ground truth, as the field reports it: mean 3D
// keypoint error (per keypoint and overall), the paper's own metric (attachment B §3: the mean
// distance of the phalanx endpoints, keypoints 1-20 of the 21-point order, i.e. everything but
// the wrist), and the fraction of frames whose worst keypoint error is under 20, 40 and 80 mm.
//
// Failures: a ground-truth frame counts as failed when the estimates have no record for it,
// when the record's status says it has no trustworthy pose ("lost", "no_hand", ...), or when a
// hand of the ground truth is absent from it (or marked lost). A failed frame is outside every
// threshold, so a tracker that gives up does not look better; the mean errors are over the
// frames with a pose, and the report gives that share (pose coverage) next to them.
// Hand models place the wrist and the thumb CMC differently, so the report also gives the mean
// over keypoints 2-20, the figure to compare across models (e.g. against captured meshes). Ground-truth frames without
// a hand are skipped; estimates of frames the ground truth lacks are ignored (and counted).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "mbtrack/io/pose_records.h"

namespace mbtrack {

/// Name of keypoint i of the 21-point order: "wrist", "thumb_cmc", ..., "little_tip".
const char* KeypointName(int i);

/// The thresholds on the worst keypoint error of a frame.
inline constexpr std::array<double, 3> kMaxErrorThresholdsMm = {20.0, 40.0, 80.0};

/// Errors of one hand (one side, or the only hand of one-hand records).
struct HandEvaluation {
  Side side = Side::kRight;
  int frames = 0;                                         // ground-truth frames showing this hand
  int tracked = 0;                                        // of them, frames with a trustworthy estimate of it
  std::array<double, kHandKeypoints> keypoint_mean_mm{};  // over tracked frames
  double mean_mm = 0;                                     // over all 21 keypoints
  double phalanx_mean_mm = 0;                             // over keypoints 1-20 (the paper's metric)
  double keypoints_2_20_mean_mm = 0;                      // over keypoints 2-20 (comparable across hand models)
  double coverage_pct() const { return frames > 0 ? 100.0 * tracked / frames : 0.0; }
};

/// Errors of one ground-truth frame (over all its hands).
struct FrameError {
  int frame = 0;
  bool failed = false;
  double mean_mm = 0;  // mean over keypoints (0 when failed)
  double max_mm = 0;   // worst keypoint (0 when failed)
};

struct EvaluationSummary {
  bool two_hands = false;  // the ground truth uses the two-hand form
  std::vector<HandEvaluation> hands;
  std::vector<FrameError> frames;  // ground-truth frames with a hand, in frame order
  int frames_failed = 0;
  int groundtruth_frames_without_hand = 0;
  int extra_estimates = 0;            // estimates of frames the ground truth lacks
  double mean_keypoint_error_mm = 0;  // over every tracked keypoint of every hand (NaN if none)
  double phalanx_mean_mm = 0;         // the same over keypoints 1-20
  double keypoints_2_20_mean_mm = 0;  // the same over keypoints 2-20
  /// Share of the ground-truth frames with a pose of every hand (= not failed).
  double pose_coverage_pct() const;
  std::array<double, kMaxErrorThresholdsMm.size()> within_pct{};  // per threshold

  /// e.g. "mean 5.21 mm, 97.0% of 100 frames within 40 mm, 1 failed".
  std::string OneLine() const;
  /// Per-hand, per-keypoint lines; the last two are exactly "mean_keypoint_error_mm: X" and
  /// "frames_within_40mm_max_error_pct: Y".
  std::string Report() const;
};

/// Compares estimates with ground truth (both sorted by frame, as ReadPoseRecords returns).
/// When both records of a frame hold one hand they are compared whatever their sides; otherwise
/// hands are matched by side. Throws std::invalid_argument if the ground truth has no frame
/// with a hand.
EvaluationSummary Evaluate(const std::vector<PoseRecord>& estimates, const std::vector<PoseRecord>& groundtruth);

}  // namespace mbtrack
