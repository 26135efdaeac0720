// Hand-object tracking from several calibrated colour cameras: attachment A ("HOPE") end to end,
// as a mode of Tracker (track/tracker.h).
//
// The model is a hand (27 parameters) composed with a parametric object (7 pose parameters and
// its 2-3 sizes, model/object_model.h), or the hand alone (the paper's hand-only baseline,
// "PEHI", with the same cues). Per multiframe:
//   1. per view, a window around the previous solution's projection (all model primitives,
//      enlarged by roi_margin): the skin map (observe/skin_detector.h, skin blobs undilated) and
//      the distance transform of its Canny edges (observe/edge_cues.h);
//   2. each window resampled into a tile x tile observation tile and a zoomed tile camera;
//   3. PSO (64 x 40, the velocity component that would leave the box zeroed, as the paper)
//      over the joint parameters, particle 0 the previous solution and the rest perturbations of
//      it; every generation renders all particles in all views in one batch and scores Eq. 1-2
//      (objective/edge_skin_objective.h) with W = max(self-penetration, hand-object
//      penetration) of model/penetration.h;
//   4. both quaternions normalised; the best particle is the frame's solution;
//   5. the verdict (the mean skin term): above lost_skin_term the fit is reported lost, above
//      doubtful_skin_term it is doubtful; a fit doubtful for `reinit_after` frames in a row is
//      compared with the automatic start on the same multiframe (the tracked object kept when
//      the fit is not lost) and the lower E kept; while it stays doubtful the comparison comes
//      less and less often (track/hand_search.h, ReinitSchedule, as the one-hand mode's).
// All geometry is in the cameras' common world frame (mm).
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "mbtrack/core/camera.h"
#include "mbtrack/core/image.h"
#include "mbtrack/core/parallel.h"
#include "mbtrack/model/composite_decoder.h"
#include "mbtrack/model/hand_model.h"
#include "mbtrack/model/object_model.h"
#include "mbtrack/model/penetration.h"
#include "mbtrack/objective/edge_skin_objective.h"
#include "mbtrack/observe/edge_cues.h"
#include "mbtrack/observe/skin_detector.h"
#include "mbtrack/observe/skin_model.h"
#include "mbtrack/track/hand_search.h"
#include "mbtrack/track/tracker.h"

namespace mbtrack {

/// What each view contributes: colour only (skin + edges, the paper's setting), depth (skin +
/// attachment B's depth term, no edges) or both.
enum class HandObjectCues { kColor, kDepth, kBoth };
/// "color", "depth", "both".
const char* HandObjectCuesName(HandObjectCues cues);
/// Throws std::invalid_argument naming the choices for another name.
HandObjectCues ParseHandObjectCues(const std::string& name);

/// `count` of the cameras, their views as different as can be: the first, then each time the
/// one whose viewing axis is nearest orthogonal to those chosen (1 - |cos| of the angle: an
/// opposite camera sees a mirrored silhouette, little that is new). Indices, in the order
/// chosen; ties to the first.
std::vector<int> SpreadViews(std::span<const Camera> cameras, int count);

struct HandObjectTrackerOptions {
  int particles = 64;
  int generations = 40;
  double c1 = 2.8;
  double c2 = 1.3;
  int tile = 64;             // observation tile side per view, pixels
  double roi_margin = 0.25;  // window = model's projected box enlarged by this fraction per side
  /// Coarse to fine over the views: the first `coarse_generations` of every tracking search
  /// are scored on `coarse_views` of the cameras, spread around the scene (SpreadViews), and
  /// the swarm's bests rescored on all at the switch (0 = off; off too with no more cameras).
  int coarse_generations = 0;
  int coarse_views = 2;
  std::uint64_t seed = 1;
  /// Standard deviations of the per-frame perturbations.
  double spread_position_mm = 10.0;
  double spread_quaternion = 0.05;
  double spread_angle_rad = 0.12;
  double spread_object_position_mm = 8.0;
  double spread_object_quaternion = 0.05;
  double spread_object_size_mm = 2.0;
  /// Object sizes are searched in [min_object_size_mm, max_object_size_mm].
  double min_object_size_mm = 5.0;
  double max_object_size_mm = 300.0;
  /// The verdict: a solution whose skin term, averaged over the views, exceeds this is reported
  /// lost. Right fits stay below 0.19 on our synthetic and the realistic sequences, and wrong ones
  /// (hand off by more than 30 mm) mostly above (scripts/hand_object_verdict.py,
  /// docs/hand_object.md); 0.5, the earlier value, passed every wrong fit measured.
  double lost_skin_term = 0.2;
  /// Below that, a solution whose mean skin term exceeds this is doubtful: still reported, but
  /// compared with the automatic start when the re-initialization schedule says so (and trusted
  /// while it beats it). A hand turned in place (palm for back, or upside down) overlaps the
  /// skin at 0.13-0.31 while right fits stay below 0.11 (scripts/hand_object_verdict.py
  /// --flipped, docs/hand_object.md). Equal to lost_skin_term: off.
  double doubtful_skin_term = 0.12;
  /// Consecutive doubtful frames before a re-initialization (and between further ones while the
  /// fit stays doubtful); 0 = never re-initialize.
  int reinit_after = 3;
  HandObjectCues cues = HandObjectCues::kColor;
  EdgeSkinObjectiveOptions objective;  // with cues = depth, the edge weight is ignored (0)
  EdgeCueOptions edges;
  SkinDetectorOptions skin;  // defaults: up to 4 blobs, no dilation (see DefaultSkin below)

  HandObjectTrackerOptions();
  /// Empty when valid, else a message naming the option.
  std::string Validate() const;
};

/// One view's cues over its window: skin (1 = skin) and edge distances (image pixels), both
/// window-sized, the window's top-left pixel at (x0, y0) of the view's image.
struct ViewCues {
  int x0 = 0, y0 = 0;
  Image<std::uint8_t> skin;
  Image<float> edge_distance_px;
  Image<float> depth_mm;  // with depth cues: the window of the view's depth (0 = none)
};

/// The hand-object mode of Tracker (track/tracker.h): a hand (and an object) through
/// multiframes of calibrated colour views (MultiFrame: one view per camera, its colour, and with
/// depth cues its depth). Without a pose a frame is the automatic start: the skin blob of every
/// view triangulated to a palm position; open hands screened in orientations relative to two
/// roughly orthogonal cameras (hand alone, skin + edges), the best refined (track/hand_search.h);
/// then the object searched from a uniform population around the palm with the hand held, and
/// everything refined jointly. A start with the hand's skin in fewer than two views gives no pose
/// (TrackStatus::kNoHand). The result's parts: the hand, then the object when there is one, in
/// the world frame; status kLost for the verdict (lost_skin_term), else kInitialized for a start.
class HandObjectMode final : public TrackingMode {
 public:
  /// `object` empty = hand only. Throws std::invalid_argument for invalid options or cameras.
  HandObjectMode(std::vector<Camera> cameras, HandModel hand, std::optional<ObjectShape> object,
                 const HandObjectTrackerOptions& options, SkinModel skin_model = DefaultSkinModel(),
                 int num_threads = 0);
  /// The same on a team shared with others (the multiframes read ahead on it, io/read_ahead.h).
  HandObjectMode(std::vector<Camera> cameras, HandModel hand, std::optional<ObjectShape> object,
                 const HandObjectTrackerOptions& options, SkinModel skin_model, std::shared_ptr<ThreadTeam> team);

  const CompositeDecoder& decoder() const { return *decoder_; }
  const HandModel& hand_model() const { return hand_; }
  const std::optional<ObjectShape>& object_shape() const { return object_; }
  const std::vector<Camera>& cameras() const { return cameras_; }

  /// The cues of view v over the window `roi` (exposed for tests and overlays); `depth_mm` may
  /// be null (colour cues).
  ViewCues ComputeCues(int v, const Image<Rgb8>& colour, const Image<float>* depth_mm, const Roi& roi) const;

  // TrackingMode.
  int num_params() const override { return decoder_->num_params(); }
  int reinit_after() const override { return options_.reinit_after; }
  std::vector<LabelInfo> Labels() const override { return decoder_->Labels(); }
  std::vector<Primitive> Primitives(std::span<const double> params) const override;
  std::vector<double> CheckPose(std::span<const double> params) const override;  // clamped to the bounds
  /// Throws std::invalid_argument on a wrong count of views or a view that does not match its
  /// camera (or lacks depth with depth cues).
  std::optional<TrackStatus> Begin(const MultiFrame& frame, std::int64_t index,
                                   const std::optional<std::vector<double>>& pose) override;
  void End(TrackingStep<TrackResult>& step, bool tracking, TrackingLoop<TrackResult>& loop) override;
  TrackResult Empty(TrackStatus status) const override;
  std::int64_t evaluations() const override;

 private:
  // TrackingProblem, over the multiframe in frame_.
  void Observe(std::span<const double> pose) override;
  TrackResult Search(std::span<const double> pose) override;
  std::optional<TrackResult> Start(std::span<const double> tracked) override;  // empty when no start
  void Rescore(TrackResult*) override {}  // each E is on windows around its own fit
  double Objective(const TrackResult& fit) const override { return fit.objective; }
  std::span<const double> ParamsOf(const TrackResult& fit) const override { return fit.params; }
  LoopVerdict Judge(TrackResult* fit) override;  // the mean skin term, which Finish computed

  std::vector<double> Spreads() const;
  // The automatic start's search on the current multiframe; with `object_held` (the object's
  // parameters), the hand is found and refined with that object instead of a new one. Throws
  // std::runtime_error when fewer than two views show skin.
  TrackResult StartOrThrow(std::span<const double> object_held = {});
  // W of Eq. 1, mm: self-penetration, and with an object's parameters after the hand's, its
  // penetration by the hand (model/penetration.h), from the hand's collision spheres as the
  // decoder computed them. Called from the team's threads.
  double Penetration(std::span<const double> params, std::span<const Sphere> spheres) const;
  // The views' cues in `rois` become the observations of `objective` and, when given, of
  // `coarse` (its views only).
  void ObserveWindows(const std::vector<Roi>& rois, EdgeSkinObjective* objective, EdgeSkinObjective* coarse = nullptr);
  // One PSO search (velocities zeroed at the bounds): from `center` perturbed by `spread`, or
  // from a uniform population when `center` is empty; quaternions normalised. `search` numbers
  // the frame's searches for their seeds.
  // `coarse`: the first options_.coarse_generations on it (PsoCoarseStage).
  std::vector<double> RunSwarm(EdgeSkinObjective& objective, const Bounds& bounds, std::span<const double> center,
                               std::span<const double> spread, int generations, int search, double* score,
                               EdgeSkinObjective* coarse = nullptr);
  // Terms, verdict, parts (keypoints, object) of result->params against the current observations.
  void Finish(TrackResult* result);
  // The ROI of view v around the projection of `params` (the model's primitives).
  Roi RoiAround(int v, std::span<const double> params) const;

  std::vector<Camera> cameras_;
  HandModel hand_;
  std::optional<ObjectShape> object_;
  HandObjectTrackerOptions options_;
  SkinModel skin_model_;
  std::shared_ptr<ThreadTeam> team_;
  std::shared_ptr<const CompositeDecoder> decoder_;
  HandPenetration penetration_;
  std::unique_ptr<EdgeSkinObjective> objective_;
  std::unique_ptr<EdgeSkinObjective> coarse_objective_;  // on coarse_views_ only; null when off
  std::vector<int> coarse_views_;
  std::shared_ptr<const CompositeDecoder> hand_decoder_;  // the hand alone, for the start
  std::unique_ptr<EdgeSkinObjective> hand_objective_;
  Bounds bounds_;
  std::int64_t frame_ = 0;                    // the tracker's frame index, for the seeds
  const MultiFrame* frame_images_ = nullptr;  // the multiframe being tracked (set by Begin)
  bool judged_lost_ = false;                  // the last verdict (the fit a start is compared with)
};

/// ObjectDecoder parameters (centre, quaternion w x y z, sizes) of a rigid pose and sizes.
std::vector<double> ObjectParams(const Eigen::Isometry3d& world_from_object, std::span<const double> size_mm);

}  // namespace mbtrack
