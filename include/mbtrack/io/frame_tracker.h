// The per-frame driver behind `mbtrack track` on depth sequences and the Python module: a
// Tracker (track/tracker.h) in the one-hand or two-hand mode with the command line's defaults
// (automatic start), skin detected in the colour frame, and each frame's outcome as a pose
// record (io/pose_records.h, TrackRecord), so every caller gets the same poses for the same
// frames and seed.
#pragma once

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "mbtrack/core/camera.h"
#include "mbtrack/core/image.h"
#include "mbtrack/io/pose_records.h"
#include "mbtrack/model/hand_size.h"
#include "mbtrack/model/hand_spec.h"
#include "mbtrack/model/primitive.h"
#include "mbtrack/observe/skin_detector.h"
#include "mbtrack/observe/skin_model.h"
#include "mbtrack/track/hand_mode.h"
#include "mbtrack/track/tracker.h"
#include "mbtrack/track/two_hand_mode.h"

namespace mbtrack {

/// The search settings `mbtrack track` uses by default: attachment B's for one hand,
/// attachment C's (45 generations, a looser confirmed-pixels verdict) for two.
HandTrackerOptions DefaultTrackerOptions(int hands);

struct FrameTrackerOptions {
  int hands = 1;                // 1, or 2 (a left and a right hand, tracked jointly)
  std::string side = "right";   // one hand: right, left, or auto (the start decides)
  std::string view = "facing";  // two hands: facing or egocentric (the sides' convention)
  double collision_weight = TwoHandTrackerOptions{}.collision_weight;  // two hands
  HandTrackerOptions tracker = DefaultTrackerOptions(1);
  HandSpec spec = HandSpec::Default();
  SkinModel skin_model = DefaultSkinModel();
  /// Applied to the raw mask: every blob, undilated (the segmentation chooses the hands and
  /// dilates), whatever keep_largest_blob and dilation_radius_px say.
  SkinDetectorOptions skin;
  bool depth_only = false;  // ignore colour even when a frame has it
  int threads = 0;          // 0 = all cores

  /// Empty when valid, else a message naming the command line's option.
  std::string Validate() const;
};

/// The skin map FrameTracker::Track computes from a colour frame (empty when the frame has no
/// colour or with depth_only): the raw mask, every blob, undilated. It depends on the frame and
/// the options alone, not on the tracker's state, so a frame source may compute it ahead while
/// the previous frame is tracked (io/frame_source.h, FrameSourceOptions::prepare). Thread-safe.
/// Throws std::invalid_argument when the colour image's size differs from the depth image's
/// (`width` x `height`).
struct TimedSkinMap {
  Image<std::uint8_t> mask;
  double ms = 0;  // the time it took
};
TimedSkinMap FrameSkinMap(const FrameTrackerOptions& options, const Image<Rgb8>& rgb, int width, int height);

/// One frame's outcome.
struct FrameOutcome {
  /// The frame's record: every hand with a pose (a lost one too, for inspection, with its
  /// status), or none and the status saying why. `ms` is left for the caller to set.
  PoseRecord record;
  TrackStatus status = TrackStatus::kNoHand;
  bool has_pose = false;
  double objective = 0;
  double skin_ms = 0;
  double segmentation_ms = 0;  // the tracker's observation: segmentation and the tile
  double search_ms = 0;
  std::vector<Primitive> primitives;       // for an overlay: every hand with a pose
  std::vector<Eigen::Vector3d> keypoints;  // (21 per hand with a pose), as in `record`
};

/// Tracks one hand or two through consecutive frames. Not thread-safe; uses options.threads
/// workers internally. Results depend on the seed only, not on the thread count.
class FrameTracker {
 public:
  /// Throws std::invalid_argument for invalid options or camera. `team`: the search's workers,
  /// shared with a frame source that reads ahead on them (FrameSourceOptions::team); null = a
  /// team of options.threads of its own.
  FrameTracker(const Camera& camera, const FrameTrackerOptions& options, std::shared_ptr<ThreadTeam> team = nullptr);
  ~FrameTracker();
  FrameTracker(FrameTracker&&) noexcept;
  FrameTracker& operator=(FrameTracker&&) noexcept;

  /// Sets the pose to track from: 27 parameters, or 54 for two hands (left then right).
  void SetPose(std::span<const double> params);
  /// Tracks one frame: depth in mm (0 = none; taken by value so a caller can move it in) and,
  /// unless empty, the registered colour image. Throws std::invalid_argument if a size does not
  /// match the camera.
  FrameOutcome Track(int frame_index, Image<float> depth_mm, const Image<Rgb8>& rgb);
  /// The same with the frame's skin map already computed by FrameSkinMap (with these options),
  /// e.g. ahead on another thread; `skin_ms` is the time it took, reported as the frame's.
  FrameOutcome Track(int frame_index, Image<float> depth_mm, Image<std::uint8_t> skin, double skin_ms);
  /// The labels of the rendered model (for an overlay's palette).
  std::vector<LabelInfo> Labels() const;
  /// The hand's size once the tracker estimated it (one hand, tracker.calibrate_size).
  std::optional<HandSize> HandSizeEstimate() const;

 private:
  FrameTrackerOptions options_;
  std::unique_ptr<Tracker> tracker_;
};

}  // namespace mbtrack
