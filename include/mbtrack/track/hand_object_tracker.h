// Hand-object tracking from several calibrated colour cameras: attachment A ("HOPE") end to end.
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
//   5. the verdict (the skin term): a fit lost for `reinit_after` frames in a row is compared
//      with the automatic start on the same multiframe and the lower E kept; while it stays
//      lost the comparison comes less and less often (track/hand_search.h, ReinitSchedule, as
//      the one-hand tracker's).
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
#include "mbtrack/track/tracking_loop.h"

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
  /// Consecutive lost frames before a re-initialization (and between further ones while the fit
  /// stays lost); 0 = never re-initialize.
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

struct HandObjectTrackResult {
  std::vector<double> params;                                // hand (27) then object (7 + sizes), world frame
  std::array<Eigen::Vector3d, kHandKeypoints> keypoints_mm;  // world frame
  std::optional<ObjectGeometry> object;
  EdgeSkinTerms terms;            // of the solution
  std::vector<double> view_skin;  // its skin term in each view (terms.skin is their sum)
  bool lost = false;              // the verdict (lost_skin_term): not to be trusted
  /// The pose comes from the automatic start: Initialize, or a lost fit re-initialized.
  bool reinitialized = false;
  std::int64_t evaluations = 0;
  double cues_ms = 0;    // skin + edges + distance transforms, all views
  double search_ms = 0;  // PSO: rendering, comparison, penalties
};

/// Tracks a hand (and an object) through multiframes: the mode's cues, search, start and
/// verdict run by the shared TrackingLoop (track/tracking_loop.h). Not thread-safe; uses
/// `num_threads` workers internally.
class HandObjectTracker : private TrackingProblem<HandObjectTrackResult> {
 public:
  /// `object` empty = hand only. Throws std::invalid_argument for invalid options or cameras.
  HandObjectTracker(std::vector<Camera> cameras, HandModel hand, std::optional<ObjectShape> object,
                    const HandObjectTrackerOptions& options, SkinModel skin_model = DefaultSkinModel(),
                    int num_threads = 0);
  /// The same on a team shared with others (the multiframes read ahead on it, io/read_ahead.h).
  HandObjectTracker(std::vector<Camera> cameras, HandModel hand, std::optional<ObjectShape> object,
                    const HandObjectTrackerOptions& options, SkinModel skin_model, std::shared_ptr<ThreadTeam> team);

  int num_params() const { return decoder_->num_params(); }
  const CompositeDecoder& decoder() const { return *decoder_; }
  const HandModel& hand_model() const { return hand_; }
  const std::optional<ObjectShape>& object_shape() const { return object_; }

  /// The pose to track from: num_params() values (hand, then object when there is one).
  void SetPose(std::span<const double> params);
  /// Empty before SetPose or Initialize.
  const std::optional<std::vector<double>>& pose() const { return loop_.pose(); }
  /// Finds the hand (and the object) from this multiframe alone and makes it the pose to track
  /// from: the skin blob of every view triangulated to a palm position; open hands screened in
  /// orientations relative to two roughly orthogonal cameras (hand alone, skin + edges), the
  /// best refined (track/hand_search.h); then the object searched from a uniform population
  /// around the palm with the hand held, and everything refined jointly. Throws
  /// std::runtime_error when fewer than two views show skin.
  HandObjectTrackResult Initialize(const std::vector<Image<Rgb8>>& colour,
                                   const std::vector<Image<float>>& depth_mm = {});

  /// Processes one multiframe: one colour image per camera, each of its camera's size, and with
  /// depth cues one depth image (mm, 0 = none) per camera too. Throws std::invalid_argument on
  /// a wrong count or size, std::logic_error before SetPose.
  HandObjectTrackResult Track(const std::vector<Image<Rgb8>>& colour, const std::vector<Image<float>>& depth_mm = {});

  /// The cues of view v over the window around `params` (exposed for tests and overlays);
  /// `depth_mm` may be null (colour cues).
  ViewCues ComputeCues(int v, const Image<Rgb8>& colour, const Image<float>* depth_mm, const Roi& roi) const;

 private:
  // TrackingProblem, over the multiframe in colour_ and depth_.
  void Observe(std::span<const double> pose) override;
  HandObjectTrackResult Search(std::span<const double> pose) override;
  std::optional<HandObjectTrackResult> Start(
      std::span<const double> tracked) override;    // empty (start_error_ says why) when no start
  void Rescore(HandObjectTrackResult*) override {}  // each E is on windows around its own fit
  double Objective(const HandObjectTrackResult& fit) const override { return fit.terms.total; }
  std::span<const double> ParamsOf(const HandObjectTrackResult& fit) const override { return fit.params; }
  LoopVerdict Judge(HandObjectTrackResult* fit) override {  // Finish judged it
    return fit->lost ? LoopVerdict::kDoubtful : LoopVerdict::kGood;
  }

  std::vector<double> Spreads() const;
  // The automatic start's search on the current multiframe (Initialize without making it the
  // pose). Throws std::runtime_error when fewer than two views show skin.
  HandObjectTrackResult StartOrThrow();
  // W of Eq. 1, mm: self-penetration, and with an object's parameters after the hand's, its
  // penetration by the hand (model/penetration.h), from the hand's collision spheres as the
  // decoder computed them. Called from the team's threads.
  double Penetration(std::span<const double> params, std::span<const Sphere> spheres) const;
  void CheckImages(const std::vector<Image<Rgb8>>& colour, const std::vector<Image<float>>& depth_mm) const;
  // Sets `objective`'s observations: view v's cues over rois[v] (window and tile).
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
  std::int64_t Evaluations() const;  // of every objective
  // Terms, keypoints and object of result->params against the current observations.
  void Finish(HandObjectTrackResult* result);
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
  std::shared_ptr<const CompositeDecoder> hand_decoder_;  // the hand alone, for Initialize
  std::unique_ptr<EdgeSkinObjective> hand_objective_;
  Bounds bounds_;
  TrackingLoop<HandObjectTrackResult> loop_;
  std::int64_t frame_ = 0;
  // The multiframe being processed (set by Track and Initialize, for the TrackingProblem calls).
  const std::vector<Image<Rgb8>>* colour_ = nullptr;
  const std::vector<Image<float>>* depth_ = nullptr;
  std::string start_error_;  // why the last Start gave none
};

/// ObjectDecoder parameters (centre, quaternion w x y z, sizes) of a rigid pose and sizes.
std::vector<double> ObjectParams(const Eigen::Isometry3d& world_from_object, std::span<const double> size_mm);

}  // namespace mbtrack
