// The tracker of every mode: one hand or two from one RGB-D camera, a hand with an object from
// calibrated colour cameras (docs/one_tracker_plan.md).
//
// A Tracker runs the per-frame loop (track/tracking_loop.h: observe around the previous pose,
// search from it, judge the fit, compare a doubtful fit with a fresh start when due, record the
// verdict; without a pose, a start) over one TrackingMode, which supplies the model, its cues,
// searches, starts and verdict, and its own rules around the loop's step (statuses, per-part
// poses, size calibration). The Tracker owns the loop, the pose and the frame count; every mode's
// frame is a MultiFrame and every mode's outcome a TrackResult.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "mbtrack/model/decoder.h"
#include "mbtrack/model/primitive.h"
#include "mbtrack/track/multi_frame.h"
#include "mbtrack/track/track_result.h"
#include "mbtrack/track/tracking_loop.h"

namespace mbtrack {

/// What a mode supplies to Tracker beyond the loop's TrackingProblem, whose fits are the frame's
/// TrackResult (parameters, E, parts and what the verdict measured).
class TrackingMode : public TrackingProblem<TrackResult> {
 public:
  /// The whole model's parameter count.
  virtual int num_params() const = 0;
  /// Doubtful frames in a row before a fresh start is compared (ReinitSchedule; 0 = never).
  virtual int reinit_after() const = 0;
  /// The model's labels and a pose's primitives (overlays draw them).
  virtual std::vector<LabelInfo> Labels() const = 0;
  virtual std::vector<Primitive> Primitives(std::span<const double> params) const = 0;
  /// `params` as a pose to track from: checked (std::invalid_argument naming what is wrong),
  /// and normalised or clamped as the mode tracks them.
  virtual std::vector<double> CheckPose(std::span<const double> params) const = 0;
  /// Forgets what the mode keeps along with the pose (the tracker forgets the pose too).
  virtual void Reset() {}
  /// Takes the frame (the tracker's `index`-th, from 0) and observes what the loop needs before
  /// its step; `pose` is the loop's. Throws std::invalid_argument for a frame that does not
  /// match the cameras. A status (no depth, no hand) when the frame has nothing to track: the
  /// frame's result is then Empty(status) and the tracker forgets the pose.
  virtual std::optional<TrackStatus> Begin(const MultiFrame& frame, std::int64_t index,
                                           const std::optional<std::vector<double>>& pose) = 0;
  /// The mode's rules after the loop's step: statuses, parts, per-part poses; it may change the
  /// loop's pose (a part lost, a refit) or reset the loop. `tracking`: the step tracked from a
  /// pose (else it was a start).
  virtual void End(TrackingStep<TrackResult>& step, bool tracking, TrackingLoop<TrackResult>& loop) = 0;
  /// The result of a frame without a pose: every part with `status`.
  virtual TrackResult Empty(TrackStatus status) const = 0;
  /// Hypotheses scored so far, by every objective of the mode (a mode adds those of searches
  /// outside them to the result's `evaluations` in End).
  virtual std::int64_t evaluations() const = 0;
};

/// Tracks a mode's model through a sequence of multiframes. Not thread-safe; the mode's
/// objectives use its thread team. Results depend on the seed only, not on the thread count.
class Tracker {
 public:
  explicit Tracker(std::unique_ptr<TrackingMode> mode);
  ~Tracker();
  Tracker(Tracker&&) noexcept;
  Tracker& operator=(Tracker&&) noexcept;

  int num_params() const { return mode_->num_params(); }
  /// Sets the pose to track from (e.g. ground truth of the first frame); throws
  /// std::invalid_argument for a wrong count or a non-finite value.
  void SetPose(std::span<const double> params);
  /// Forgets the pose: the next frame starts afresh.
  void Reset();
  /// The pose the next frame tracks from; empty before a start or SetPose, or after a loss.
  const std::optional<std::vector<double>>& pose() const { return loop_.pose(); }
  /// Processes one multiframe: tracked from the pose, or a start without one.
  TrackResult Track(const MultiFrame& frame);

  std::vector<LabelInfo> Labels() const { return mode_->Labels(); }
  std::vector<Primitive> Primitives(std::span<const double> params) const { return mode_->Primitives(params); }
  const TrackingMode& mode() const { return *mode_; }
  /// The mode as its own type, for what only it has (std::bad_cast for another type).
  template <class Mode>
  const Mode& mode_as() const {
    return dynamic_cast<const Mode&>(*mode_);
  }

 private:
  std::unique_ptr<TrackingMode> mode_;
  TrackingLoop<TrackResult> loop_;
  std::int64_t frames_ = 0;  // frames tracked so far
};

}  // namespace mbtrack
