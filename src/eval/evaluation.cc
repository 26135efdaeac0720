#include "mbtrack/eval/evaluation.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

namespace mbtrack {
namespace {

// Sums of one hand's errors over the tracked frames.
struct HandSums {
  std::array<double, kHandKeypoints> keypoint_sum{};
  int frames = 0, tracked = 0;
};

// The estimate of a ground-truth hand, or null when there is none with a trustworthy pose.
const HandPoseRecord* FindHand(const PoseRecord& estimate, const PoseRecord& truth, const HandPoseRecord& hand) {
  const HandPoseRecord* found = nullptr;
  if (estimate.hands.size() == 1 && truth.hands.size() == 1) {
    found = &estimate.hands[0];
  } else {
    for (const HandPoseRecord& h : estimate.hands) {
      if (h.side == hand.side) found = &h;
    }
  }
  return found != nullptr && found->has_pose() ? found : nullptr;
}

constexpr int kFirstComparableKeypoint = 2;

std::string Number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

}  // namespace

const char* KeypointName(int i) {
  static const char* const kNames[kHandKeypoints] = {
      "wrist",     "thumb_cmc", "thumb_mcp",  "thumb_ip",   "thumb_tip",  "index_mcp",  "index_pip",
      "index_dip", "index_tip", "middle_mcp", "middle_pip", "middle_dip", "middle_tip", "ring_mcp",
      "ring_pip",  "ring_dip",  "ring_tip",   "little_mcp", "little_pip", "little_dip", "little_tip"};
  return kNames[i];
}

EvaluationSummary Evaluate(const std::vector<PoseRecord>& estimates, const std::vector<PoseRecord>& groundtruth) {
  EvaluationSummary s;
  std::map<int, const PoseRecord*> by_frame;
  for (const PoseRecord& e : estimates) by_frame[e.frame] = &e;
  // Hands are keyed by side; one-hand ground truth has a single key whatever its side.
  std::map<int, HandSums> sums;
  std::map<int, Side> sides;
  double total = 0, phalanx_total = 0, comparable_total = 0;
  std::int64_t total_count = 0, phalanx_count = 0, comparable_count = 0;
  std::map<int, bool> truth_frames;
  for (const PoseRecord& truth : groundtruth) {
    truth_frames[truth.frame] = true;
    if (truth.hands.empty()) {
      ++s.groundtruth_frames_without_hand;
      continue;
    }
    if (truth.hands.size() == 2) s.two_hands = true;
    const auto it = by_frame.find(truth.frame);
    const PoseRecord* estimate = it == by_frame.end() ? nullptr : it->second;
    FrameError fe;
    fe.frame = truth.frame;
    fe.failed = estimate == nullptr || !estimate->tracked();
    // Match every hand first: a frame with a hand missing adds nothing to the means.
    std::vector<const HandPoseRecord*> matched;
    for (const HandPoseRecord& hand : truth.hands) {
      const int key = truth.hands.size() == 1 ? -1 : static_cast<int>(hand.side);
      sides.emplace(key, hand.side);
      ++sums[key].frames;
      matched.push_back(fe.failed ? nullptr : FindHand(*estimate, truth, hand));
      if (matched.back() == nullptr) fe.failed = true;
    }
    double frame_sum = 0;
    int frame_count = 0;
    for (size_t i = 0; i < truth.hands.size() && !fe.failed; ++i) {
      const HandPoseRecord& hand = truth.hands[i];
      HandSums& hs = sums[truth.hands.size() == 1 ? -1 : static_cast<int>(hand.side)];
      ++hs.tracked;
      for (int k = 0; k < kHandKeypoints; ++k) {
        const double err = (matched[i]->keypoints_mm[k] - hand.keypoints_mm[k]).norm();
        hs.keypoint_sum[k] += err;
        frame_sum += err;
        ++frame_count;
        fe.max_mm = std::max(fe.max_mm, err);
      }
    }
    if (!fe.failed) {
      fe.mean_mm = frame_sum / frame_count;
    } else {
      ++s.frames_failed;
    }
    s.frames.push_back(fe);
  }
  if (s.frames.empty()) throw std::invalid_argument("the ground truth has no frame with a hand");
  for (const PoseRecord& e : estimates) s.extra_estimates += truth_frames.count(e.frame) == 0;

  for (const auto& [key, hs] : sums) {
    HandEvaluation h;
    h.side = sides.at(key);
    h.frames = hs.frames;
    h.tracked = hs.tracked;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    double all = 0, phalanx = 0, comparable = 0;
    for (int k = 0; k < kHandKeypoints; ++k) {
      h.keypoint_mean_mm[k] = hs.tracked > 0 ? hs.keypoint_sum[k] / hs.tracked : nan;
      all += hs.keypoint_sum[k];
      if (k > 0) phalanx += hs.keypoint_sum[k];
      if (k >= kFirstComparableKeypoint) comparable += hs.keypoint_sum[k];
    }
    constexpr int kComparable = kHandKeypoints - kFirstComparableKeypoint;
    h.mean_mm = hs.tracked > 0 ? all / (hs.tracked * kHandKeypoints) : nan;
    h.phalanx_mean_mm = hs.tracked > 0 ? phalanx / (hs.tracked * (kHandKeypoints - 1)) : nan;
    h.keypoints_2_20_mean_mm = hs.tracked > 0 ? comparable / (hs.tracked * kComparable) : nan;
    total += all;
    phalanx_total += phalanx;
    comparable_total += comparable;
    total_count += static_cast<std::int64_t>(hs.tracked) * kHandKeypoints;
    phalanx_count += static_cast<std::int64_t>(hs.tracked) * (kHandKeypoints - 1);
    comparable_count += static_cast<std::int64_t>(hs.tracked) * kComparable;
    s.hands.push_back(h);
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  s.mean_keypoint_error_mm = total_count > 0 ? total / total_count : nan;
  s.phalanx_mean_mm = phalanx_count > 0 ? phalanx_total / phalanx_count : nan;
  s.keypoints_2_20_mean_mm = comparable_count > 0 ? comparable_total / comparable_count : nan;
  for (size_t t = 0; t < kMaxErrorThresholdsMm.size(); ++t) {
    int within = 0;
    for (const FrameError& f : s.frames) within += !f.failed && f.max_mm < kMaxErrorThresholdsMm[t];
    s.within_pct[t] = 100.0 * within / s.frames.size();
  }
  return s;
}

double EvaluationSummary::pose_coverage_pct() const {
  return frames.empty() ? 0.0 : 100.0 * (frames.size() - frames_failed) / frames.size();
}

std::string EvaluationSummary::OneLine() const {
  std::ostringstream o;
  o << "mean " << Number(mean_keypoint_error_mm) << " mm over " << Number(pose_coverage_pct())
    << "% of frames with a pose, " << Number(within_pct[1]) << "% of " << frames.size() << " frames within 40 mm, "
    << frames_failed << " failed";
  return o.str();
}

std::string EvaluationSummary::Report() const {
  std::ostringstream o;
  o << "groundtruth_frames: " << frames.size() << "\n";
  o << "frames_failed: " << frames_failed
    << " (missing from the estimates, a status other than ok, or a hand absent)\n";
  if (groundtruth_frames_without_hand > 0) {
    o << "groundtruth_frames_without_hand: " << groundtruth_frames_without_hand << " (skipped)\n";
  }
  if (extra_estimates > 0) o << "estimates_without_groundtruth: " << extra_estimates << " (ignored)\n";
  for (const HandEvaluation& h : hands) {
    const std::string prefix = two_hands ? std::string(SideName(h.side)) + "_" : std::string();
    o << prefix << "hand_frames_tracked: " << h.tracked << " of " << h.frames << "\n";
    o << prefix << "hand_pose_coverage_pct: " << Number(h.coverage_pct()) << "\n";
    for (int k = 0; k < kHandKeypoints; ++k) {
      o << prefix << KeypointName(k) << "_mm: " << Number(h.keypoint_mean_mm[k]) << "\n";
    }
    o << prefix << "hand_mean_mm: " << Number(h.mean_mm) << "\n";
    o << prefix << "hand_phalanx_endpoints_mean_mm: " << Number(h.phalanx_mean_mm) << "\n";
    o << prefix << "hand_keypoints_2_20_mean_mm: " << Number(h.keypoints_2_20_mean_mm) << "\n";
  }
  o << "phalanx_endpoints_mean_mm: " << Number(phalanx_mean_mm) << "\n";
  o << "frames_within_20mm_max_error_pct: " << Number(within_pct[0]) << "\n";
  o << "frames_within_80mm_max_error_pct: " << Number(within_pct[2]) << "\n";
  o << "pose_coverage_pct: " << Number(pose_coverage_pct()) << "\n";
  o << "mean_errors_over: frames with a pose\n";
  o << "keypoints_2_20_mean_mm: " << Number(keypoints_2_20_mean_mm) << "\n";
  o << "mean_keypoint_error_mm: " << Number(mean_keypoint_error_mm) << "\n";
  o << "frames_within_40mm_max_error_pct: " << Number(within_pct[1]);
  return o.str();
}

}  // namespace mbtrack
