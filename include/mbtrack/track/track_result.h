// One frame's outcome in every tracking mode (track/tracker.h): the frame's status, each part's
// pose and status, and what the search measured. One RGB-D camera reports in its camera frame,
// calibrated views in their common world frame.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "mbtrack/model/hand_spec.h"
#include "mbtrack/model/penetration.h"
#include "mbtrack/objective/edge_skin_objective.h"
#include "mbtrack/objective/fit_quality.h"

namespace mbtrack {

enum class TrackStatus {
  kTracked,      // pose estimated from the previous one, verified
  kInitialized,  // pose estimated from scratch (start, or re-initialization), verified
  kLost,         // a pose was estimated but the verdict rejects it (not trustworthy)
  kNoHand,       // too few hand pixels (or a start found no hand); no pose
  kNoDepth,      // the frame has no valid depth; no pose
};
/// "tracking", "reinitialized", "lost", "no_hand", "no_depth" (the poses file's statuses).
const char* TrackStatusName(TrackStatus status);

enum class PartKind { kHand, kObject };

/// One part of the tracked model: a hand or an object.
struct TrackedPart {
  PartKind kind = PartKind::kHand;
  Side side = Side::kRight;  // a hand's (the one-hand start may choose it)
  TrackStatus status = TrackStatus::kNoHand;
  bool has_pose = false;       // false for a hand out of view (two hands) or a frame without a pose
  std::vector<double> params;  // the part's own: a hand's 27, an object's 7 + sizes
  std::array<Eigen::Vector3d, kHandKeypoints> keypoints_mm{};  // a hand's
  std::optional<ObjectGeometry> object;                        // an object's
  double match = 0;        // a hand judged by pixel counts: its visible pixels that match
  int visible_pixels = 0;  // ... and how many it has
};

struct TrackResult {
  /// The frame as a whole: kNoDepth / kNoHand without a pose; kLost when any part is lost;
  /// kInitialized when any part was (re-)started; else kTracked.
  TrackStatus status = TrackStatus::kNoHand;
  std::vector<TrackedPart> parts;
  /// The whole model's parameters, the parts' in order (what the next frame tracks from).
  std::vector<double> params;
  double objective = 0;  // E of the search (O of Eq. 1 with calibrated colour views)
  /// Depth modes: the reported pose's pixel counts against the frame's observation (parts:
  /// the hands); `verified`: the verdict on it (good, or suspect but better than a fresh start).
  FitQuality quality;
  bool verified = false;
  /// Calibrated colour views: the terms of O and the skin term per view (terms.skin their sum).
  EdgeSkinTerms terms;
  std::vector<double> view_skin;
  /// The pose comes from a start: the first, or a fresh one that replaced a doubtful fit
  /// (whatever the verdict on it; a verified one is kInitialized).
  bool started = false;
  bool size_calibrated = false;  // one hand: this frame estimated the hand's size
  std::int64_t evaluations = 0;
  double observe_ms = 0;  // cues: segmentation, skin and edge maps, the observation tiles
  double search_ms = 0;   // searches, verdicts, any start

  bool has_pose() const {
    for (const TrackedPart& p : parts) {
      if (p.has_pose) return true;
    }
    return false;
  }
  bool lost() const { return status == TrackStatus::kLost; }
  /// The frame's status, and every part's (the modes whose parts share the frame's).
  void SetStatus(TrackStatus s) {
    status = s;
    for (TrackedPart& p : parts) p.status = s;
  }
};

}  // namespace mbtrack
