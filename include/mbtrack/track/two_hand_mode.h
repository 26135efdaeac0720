// Tracking two strongly interacting hands from depth (+ skin) frames: attachment C end to end.
//
// One joint 54-parameter model (left hand 0-26, right hand 27-53) rendered as a whole, so every
// hypothesis explains the occlusions between the hands; E = Eq. 1-3 of attachment C (which is
// attachment B's E divided by 10: the same minimiser) with both hands' finger penalty and the
// interpenetration of the two hands' collision spheres (the paper dropped collision models for
// speed; here they cost ~4 ms per frame and reduce the error, docs/two_hands.md). Per frame: segment both
// hands (two skin blobs or one merged blob) -> zoom a tile on both previous hands -> PSO over
// the 54 parameters (64 x 45, particle 0 the previous solution, partial randomization of the 40
// finger angles) -> check each hand against the observation.
//
// Initialization: both hands from scratch (first frame, or when the fit as a whole fails): one
// hand at a time on the two largest regions (or the two halves of one merged region), the other
// hand out of view, then the second with the first fixed in the scene, both side assignments
// tried, then a joint refinement. A single hand lost (its rendered pixels do not match the
// observation, or it is hidden while skin is left unexplained) is re-initialized on the next
// frame while the other keeps being tracked: the lost hand searched with the other fixed, then a
// joint search. A frame that stays doubtful (the verdict, or E doubling over the recent good
// frames) is compared with a fresh start of both hands that keeps their sides.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "mbtrack/core/camera.h"
#include "mbtrack/core/parallel.h"
#include "mbtrack/model/composite_decoder.h"
#include "mbtrack/model/hand_model.h"
#include "mbtrack/objective/depth_skin_objective.h"
#include "mbtrack/objective/fit_quality.h"
#include "mbtrack/track/hand_mode.h"
#include "mbtrack/track/hand_search.h"

namespace mbtrack {

inline constexpr int kTwoHandParams = 2 * kHandParams;

/// Where the camera is: facing the person (third-person: the right hand on the image's left,
/// arms uncrossed) or at the person's eyes (egocentric: the right hand on the right).
enum class CameraView { kFacing, kEgocentric };

struct TwoHandTrackerOptions {
  /// The search and observation settings, attachment C's defaults: 64 particles x 45
  /// generations, randomization of the finger angles, the same objective constants.
  /// The verdict's threshold on each hand's confirmed pixels is 0.5 here: where the hands
  /// overlap, the dilated skin map confirms less of either. A frame whose E doubles over the
  /// recent good frames' median is doubtful: one hand in a wrong basin leaves the pixel counts
  /// good when the other hand explains most of them (docs/robustness.md, synthetic seeds 3, 10).
  HandTrackerOptions search = [] {
    HandTrackerOptions o;
    o.generations = 45;
    o.segmentation.max_regions = 2;
    o.verdict.min_precision = 0.5;
    o.verdict.max_objective_jump = 2.0;
    return o;
  }();
  /// Weight of the two hands' collision-sphere interpenetration (mm) in the prior P, next to
  /// the finger penalty (radians); 0 = off, as in the paper. 0.01 measured best
  /// (docs/two_hands.md: 8.2 mm instead of 13.1 mm over three interaction sequences).
  double collision_weight = 0.01;
  /// The view's convention for the sides at a start; the other assignment wins only when its E
  /// is lower by more than this fraction.
  CameraView view = CameraView::kFacing;
  double side_prior_margin = 0.03;

  /// Empty when valid, else a message naming the option.
  std::string Validate() const;
};

/// The two-hand mode of Tracker (track/tracker.h): a left and a right hand through frames of
/// one RGB-D camera (MultiFrame with one view), the search, starts (both hands, or a lost one
/// with the other held) and verdict run by the tracker's loop. The result's parts: left, right,
/// in the camera frame, each with its status (kNoHand: out of view, no pose) and the pixel
/// counts of the verdict (match, visible_pixels); the frame's status is kLost when any hand is
/// lost, kInitialized when any was (re-)started. Results depend only on the seed, not the
/// thread count.
class TwoHandMode final : public TrackingMode {
 public:
  /// `left` and `right` must be models of those sides. Throws std::invalid_argument for invalid
  /// options, camera or sides.
  TwoHandMode(const Camera& camera, HandModel left, HandModel right, const TwoHandTrackerOptions& options,
              int num_threads = 0);
  /// The same on a team shared with others (a frame source reading ahead on it, io/read_ahead.h).
  TwoHandMode(const Camera& camera, HandModel left, HandModel right, const TwoHandTrackerOptions& options,
              std::shared_ptr<ThreadTeam> team);
  ~TwoHandMode() override;

  const HandModel& model(int hand) const { return hand_decoders_[hand]->model(); }
  /// Both hands' models, left then right (for pose records).
  std::span<const HandModel> models() const { return models_; }
  const CompositeDecoder& decoder() const { return *decoder_; }

  // TrackingMode.
  int num_params() const override { return kTwoHandParams; }
  int reinit_after() const override { return options_.search.reinit_after; }
  std::vector<LabelInfo> Labels() const override { return decoder_->Labels(); }
  std::vector<Primitive> Primitives(std::span<const double> params) const override;
  /// 54 parameters, left then right; the quaternions normalised.
  std::vector<double> CheckPose(std::span<const double> params) const override;
  /// Segments both hands around their poses; throws std::invalid_argument unless the frame has
  /// one view whose depth (and skin map, when given) is of the camera's size.
  std::optional<TrackStatus> Begin(const MultiFrame& frame, std::int64_t index,
                                   const std::optional<std::vector<double>>& pose) override;
  /// Per-hand poses (the loop tracks from the pair only while both have one), the E trend and
  /// the statuses.
  void End(TrackingStep<TrackResult>& step, bool tracking, TrackingLoop<TrackResult>& loop) override;
  TrackResult Empty(TrackStatus status) const override;
  void Reset() override;
  std::int64_t evaluations() const override;

 private:
  using Params = std::array<double, kTwoHandParams>;
  // TrackingProblem, over the frame's segmentation seg_.
  void Observe(std::span<const double> pose) override;
  TrackResult Search(std::span<const double> pose) override;
  // Compared with a tracked pair: both hands, the tracked sides kept. Without a pose: both
  // hands, or the one without a pose (the other held). Always gives a fit.
  std::optional<TrackResult> Start(std::span<const double> tracked) override;
  void Rescore(TrackResult* tracked) override;  // on the start's (whole-region) tile
  double Objective(const TrackResult& fit) const override { return fit.objective; }
  std::span<const double> ParamsOf(const TrackResult& fit) const override { return fit.params; }
  // Per-hand pixel counts (a hand that fails them is lost) and the E trend.
  LoopVerdict Judge(TrackResult* fit) override;
  // The loop tracks from the pair only while both hands have a pose.
  void SyncLoopPose(TrackingLoop<TrackResult>& loop) const;
  // A fit with both hands' parts (sides set, no pose yet).
  TrackResult NewFit() const;
  // `coarse`: the first generations on the coarse tile (the per-frame tracking search).
  Params Search(const Params& center, const Bounds& bounds, double spread_scale, int generations, int search,
                std::span<const bool> free_hands, double* score, bool coarse = false);
  void SetObservation(const HandSegmentation& seg, const double box[4]);
  /// Pixel box of hands first_hand .. first_hand + hands - 1 of `p`; false if none is in front.
  bool HandsBox(const Params& p, int first_hand, int hands, double box[4]) const;
  // `tracked`: both hands' current poses, when a fresh start is compared with them: their side
  // assignment replaces the view's convention as the prior, and is the only one tried unless
  // `swap`. These three fill the fit's parts (params, statuses) and E.
  void InitializeBoth(const HandSegmentation& seg, TrackResult* result, const Params* tracked = nullptr,
                      bool swap = true);
  void RecoverHand(int hand, const HandSegmentation& seg, TrackResult* result);
  Params InitializeHand(int hand, const Params& others, const Eigen::Vector3d& centre, int search_base, double* score);
  void Verify(std::span<const double> p, TrackResult* result);

  Camera camera_;
  TwoHandTrackerOptions options_;
  std::shared_ptr<ThreadTeam> team_;
  std::array<std::shared_ptr<const HandDecoder>, 2> hand_decoders_;
  std::vector<HandModel> models_;
  std::shared_ptr<const CompositeDecoder> decoder_;
  std::unique_ptr<DepthSkinObjective> objective_;
  std::unique_ptr<DepthSkinObjective> coarse_objective_;  // on the coarse tile; null when off
  std::array<std::uint8_t, 256> label_hand_{};            // composite label -> 1 + hand, 0 = none
  // The current observation tile (kept to check each hand against it).
  Camera tile_camera_;
  Image<float> tile_depth_mm_;
  Image<std::uint8_t> tile_skin_;
  // Per hand; both equal to the loop's pose while it has one.
  std::array<std::optional<std::array<double, kHandParams>>, 2> poses_;
  HandSegmentation seg_;    // the frame's
  ObjectiveTrend trend_;    // E of the recent good frames
  std::int64_t frame_ = 0;  // frames so far, this one included (for the seeds)
};

/// The pose far outside any camera's view where a hand waits while the other is initialized.
std::array<double, kHandParams> ParkedHandPose(Side side);

}  // namespace mbtrack
