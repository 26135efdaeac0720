// Single-hand 26-DOF tracking from depth (+ skin) frames: attachment B end to end, with the
// verdicts that keep it on track on real data.
//
// Per frame: segment the hand (observe) -> zoom a virtual camera on the previous solution ->
// resample the observation into its tile -> PSO over the 27 parameters, particle 0 the previous
// solution and the rest perturbations of it, every generation one batched evaluation of Eq. 1-2
// -> the best pose -> the fit-quality verdict (objective/fit_quality.h: observed pixels
// explained, the model's pixels confirmed).
//
// Automatic start (single-frame pose estimation): PSO screens many orientations near the hand
// region (palm towards and away from the camera, turned about the viewing axis; both sides with
// `side_auto`), the best few are refined, the lowest E is kept. A start counts only when the
// verdict accepts it; until then the frames are reported lost. A fit the verdict doubts for
// `reinit_after` frames while the hand is in view is compared with a fresh start around its
// current position, and the better explanation kept; a doubtful fit that beats the fresh start
// is trusted, and checked again less and less often while it stays doubtful.
//
// With `calibrate_size`, the first verified frames (spaced apart) estimate the hand's size
// (track/hand_size_calibration.h); the frame that completes them is reported refitted at that
// size, and tracking goes on with the resized model.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mbtrack/core/camera.h"
#include "mbtrack/core/image.h"
#include "mbtrack/core/parallel.h"
#include "mbtrack/model/hand_model.h"
#include "mbtrack/objective/depth_skin_objective.h"
#include "mbtrack/objective/fit_quality.h"
#include "mbtrack/observe/hand_segmentation.h"
#include "mbtrack/track/hand_search.h"
#include "mbtrack/track/hand_size_calibration.h"
#include "mbtrack/track/tracker.h"

namespace mbtrack {

struct HandTrackerOptions {
  int particles = 64;
  int generations = 25;
  double c1 = 2.8;          // PSO cognitive component
  double c2 = 1.3;          // PSO social component (c1 + c2 > 4)
  int randomize_every = 3;  // partial randomization of the finger angles (0 = off)
  int tile = 64;            // side of the zoomed observation tile, pixels
  /// Coarse to fine: the first `coarse_generations` of every tracking search are scored on a
  /// `coarse_tile`-pixel tile of the same region, a quarter of the pixels at 32 (0 = off;
  /// starts always search on `tile`).
  int coarse_generations = 0;
  int coarse_tile = 32;
  double roi_margin = 0.2;  // ROI = previous hand box enlarged by this fraction per side
  std::uint64_t seed = 1;
  /// Standard deviations of the per-frame perturbations: position (mm), quaternion components,
  /// finger angles (rad). Tuned for 30 fps everyday motion.
  double spread_position_mm = 12.0;
  double spread_quaternion = 0.06;
  double spread_angle_rad = 0.15;
  /// E above this (after a frame's search) means the hand is lost: the next frame starts afresh.
  double lost_objective = 25.0;
  /// Single-frame initialization: starting orientations, each screened by a short PSO run of
  /// `init_screen_generations`; the best `init_refine` are refined for `init_generations`.
  int init_orientations = 24;
  int init_screen_generations = 15;
  int init_refine = 4;
  int init_generations = 40;
  /// Unknown side: the start tries a right and a left hand and keeps the better fit.
  bool side_auto = false;
  /// Consecutive unverified frames with the hand in view before a re-initialization (and
  /// between further ones while the fit stays bad); 0 = never re-initialize a tracked hand.
  int reinit_after = 3;
  /// Estimate the hand's size from the first verified frames (see above).
  bool calibrate_size = false;
  HandSizeCalibrationOptions size_calibration;
  FitVerdictOptions verdict;
  DepthSkinObjectiveOptions objective;
  HandSegmentationOptions segmentation;

  /// Empty when valid, else a message naming the option.
  std::string Validate() const;
};

/// The one-hand mode of Tracker (track/tracker.h): one hand through frames of one RGB-D camera
/// (MultiFrame with one view: depth, and the skin map when colour gives one). The result has
/// one part, the hand, in the camera frame; `verified` and `quality` say what the verdict made
/// of it. Frames without valid depth or without a hand give kNoDepth / kNoHand and no pose.
class HandMode final : public TrackingMode {
 public:
  /// Throws std::invalid_argument for invalid options or camera. With options.side_auto the
  /// model's side is only the first guess.
  HandMode(const Camera& camera, HandModel model, const HandTrackerOptions& options, int num_threads = 0);
  /// The same on a team shared with others (a frame source reading ahead on it, io/read_ahead.h).
  HandMode(const Camera& camera, HandModel model, const HandTrackerOptions& options, std::shared_ptr<ThreadTeam> team);
  ~HandMode() override;

  /// The model the current pose belongs to.
  const HandModel& model() const { return active().decoder->model(); }
  /// The hand's estimated size, once calibrate_size has estimated it.
  const std::optional<HandSizeEstimate>& size_estimate() const { return size_estimate_; }

  // TrackingMode.
  int num_params() const override { return kHandParams; }
  int reinit_after() const override { return options_.reinit_after; }
  std::vector<LabelInfo> Labels() const override;
  std::vector<Primitive> Primitives(std::span<const double> params) const override;
  std::vector<double> CheckPose(std::span<const double> params) const override;  // the quaternion normalised
  /// Segments the hand around the pose; throws std::invalid_argument unless the frame has one
  /// view whose depth (and skin map, when given) is of the camera's size.
  std::optional<TrackStatus> Begin(const MultiFrame& frame, std::int64_t index,
                                   const std::optional<std::vector<double>>& pose) override;
  /// The statuses (lost_objective, the suspect-but-checked rule), the side choice and the size
  /// calibration.
  void End(TrackingStep<TrackResult>& step, bool tracking, TrackingLoop<TrackResult>& loop) override;
  TrackResult Empty(TrackStatus status) const override;
  void Reset() override { suspect_checked_ = false; }
  std::int64_t evaluations() const override;

 private:
  using Params = std::array<double, kHandParams>;
  // A hand model with its decoder and objective (one per side with side_auto).
  struct SideModel {
    std::shared_ptr<const HandDecoder> decoder;
    std::unique_ptr<DepthSkinObjective> objective;
    std::unique_ptr<DepthSkinObjective> coarse_objective;  // on the coarse tile; null when off
  };
  // TrackingProblem, over the frame in frame_image_ and its segmentation seg_.
  void Observe(std::span<const double> pose) override;
  TrackResult Search(std::span<const double> pose) override;
  // A start on the whole hand region; compared with a tracked fit, on a segmentation made
  // afresh without the previous pose (the tracked pose's own may be wrong), and empty when no
  // hand is found that way.
  std::optional<TrackResult> Start(std::span<const double> tracked) override;
  void Rescore(TrackResult* tracked) override;  // on the start's (whole-region) tile
  double Objective(const TrackResult& fit) const override { return fit.objective; }
  std::span<const double> ParamsOf(const TrackResult& fit) const override { return fit.params; }
  LoopVerdict Judge(TrackResult* fit) override;  // the pixel-count verdict (lost_objective is End's)

  SideModel MakeSideModel(HandModel model);
  const SideModel& active() const { return models_[active_]; }
  // The index of the model a fit belongs to (its side).
  int ModelOf(const TrackResult& fit) const;
  // A fit of model m: its parameters and E, the hand part of that side.
  TrackResult MakeFit(int m, std::span<const double> params, double objective) const;
  // A tracking search of model m around `center`.
  Params Optimize(SideModel& m, std::span<const double> center, double spread_scale, int generations, int search,
                  double* best_score);
  void SetObservation(const HandSegmentation& seg, const double box[4]);
  // The lowest-E start over orientations (and sides).
  TrackResult Initialize(const HandSegmentation& seg);
  FitQuality Measure(const SideModel& m, std::span<const double> params) const;
  // calibrate_size: keeps a verified frame; with enough kept, resizes the models and refits
  // the result at the estimated size.
  void CalibrateSize(TrackResult* result);

  Camera camera_;
  HandTrackerOptions options_;
  HandSpec base_spec_;  // the given model's, before any size calibration
  std::shared_ptr<ThreadTeam> team_;
  std::vector<SideModel> models_;         // the given side first, then the other with side_auto
  std::int64_t retired_evaluations_ = 0;  // of the models the size calibration replaced
  int active_ = 0;
  bool side_decided_ = false;  // side_auto: a verified start chose the side
  // The current observation tile (kept for the verdict).
  Camera tile_camera_;
  Image<float> tile_depth_mm_;
  Image<std::uint8_t> tile_skin_;
  const FrameView* frame_image_ = nullptr;  // the frame being tracked (set by Begin)
  HandSegmentation seg_;                    // its segmentation
  bool suspect_checked_ = false;            // since the fit became suspect, a fresh start did not beat it
  std::int64_t frame_ = 0;                  // frames so far, this one included (for the seeds)
  std::vector<CalibrationFrame> calibration_frames_;
  int calibration_seen_ = 0;  // verified frames offered to the calibration
  std::optional<HandSizeEstimate> size_estimate_;
};

}  // namespace mbtrack
