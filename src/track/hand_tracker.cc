#include "mbtrack/track/hand_tracker.h"

#include <chrono>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "mbtrack/objective/hand_priors.h"
#include "mbtrack/optimize/particle_swarm.h"
#include "mbtrack/optimize/population.h"
#include "mbtrack/render/tile_renderer.h"
#include "mbtrack/track/hand_search.h"

namespace mbtrack {

const char* TrackStatusName(TrackStatus status) {
  switch (status) {
    case TrackStatus::kTracked:
      return "tracked";
    case TrackStatus::kInitialized:
      return "initialized";
    case TrackStatus::kLost:
      return "lost";
    case TrackStatus::kNoHand:
      return "no_hand";
    case TrackStatus::kNoDepth:
      return "no_depth";
  }
  return "?";
}

std::string HandTrackerOptions::Validate() const {
  if (particles < 2 || particles > 4096) return "particles must be in [2, 4096]";
  if (generations < 1 || generations > 10000) return "generations must be in [1, 10000]";
  if (tile < 16 || tile > 256) return "tile must be in [16, 256]";
  if (!(roi_margin >= 0 && roi_margin <= 2)) return "roi_margin must be in [0, 2]";
  if (!(c1 >= 0 && c2 >= 0 && c1 + c2 > 4)) return "PSO needs c1, c2 >= 0 and c1 + c2 > 4";
  if (randomize_every < 0) return "randomize_every must be >= 0";
  if (!(spread_position_mm >= 0) || !(spread_quaternion >= 0) || !(spread_angle_rad >= 0)) {
    return "perturbation spreads must be >= 0";
  }
  if (!(lost_objective > 0)) return "lost_objective must be > 0";
  if (init_orientations < 1 || init_generations < 1) return "initialization budget must be >= 1";
  if (auto msg = objective.Validate(); !msg.empty()) return msg;
  return segmentation.Validate();
}

HandTracker::HandTracker(const Camera& camera, HandModel model, const HandTrackerOptions& options,
                         int num_threads)
    : camera_(camera),
      options_(options),
      team_(num_threads),
      decoder_(std::make_shared<HandDecoder>(std::move(model))) {
  if (auto msg = options_.Validate(); !msg.empty()) throw std::invalid_argument(msg);
  if (auto msg = camera_.Validate(); !msg.empty()) throw std::invalid_argument(msg);
  camera_.cam_from_world = Eigen::Isometry3d::Identity();  // poses live in the camera frame
  const auto decoder = decoder_;
  objective_ = std::make_unique<DepthSkinObjective>(
      decoder_, &team_, options_.objective,
      [decoder](std::span<const double> p) { return AdjacentFingerPenalty(decoder->model(), p); });
}

HandTracker::~HandTracker() = default;

void HandTracker::SetPose(std::span<const double> params) {
  if (params.size() != kHandParams) throw std::invalid_argument("SetPose: need 27 parameters");
  std::array<double, kHandParams> p;
  std::copy(params.begin(), params.end(), p.begin());
  for (double v : p) {
    if (!std::isfinite(v)) throw std::invalid_argument("SetPose: parameters must be finite");
  }
  NormalizeHandQuaternion(p);
  pose_ = p;
}

void HandTracker::Reset() { pose_.reset(); }

void HandTracker::SetObservation(const HandSegmentation& seg, const double box[4]) {
  const Roi roi = SquareRoiAround(box[0], box[1], box[2], box[3], options_.roi_margin);
  const int t = options_.tile;
  const Camera tile_camera = ZoomToRoi(camera_, roi, t, t);
  objective_->SetObservations(
      {tile_camera}, {ObservationTile::FromImages(ResampleNearest(seg.depth_mm, roi, t, t),
                                                  ResampleNearest(seg.mask, roi, t, t))});
}

std::array<double, kHandParams> HandTracker::Optimize(const std::vector<double>& initial_population,
                                                      const Bounds& bounds, int generations,
                                                      std::uint64_t seed, double* best_score) {
  const bool free_hand[1] = {true};
  const OptimizeSummary summary = MinimizeParticleSwarm(
      *objective_, bounds, TrackingPso(options_, generations, seed, initial_population, free_hand));
  std::array<double, kHandParams> best;
  std::copy(summary.best.begin(), summary.best.end(), best.begin());
  NormalizeHandQuaternion(best);
  *best_score = summary.best_score;
  return best;
}

bool HandTracker::Initialize(const HandSegmentation& seg, HandTrackResult* result) {
  SetObservation(seg, seg.box);
  const Bounds bounds = HandModel::ParamBounds();
  // The palm centre lies behind the visible surface, by about the palm's half-thickness.
  const Eigen::Vector3d centre =
      seg.centroid_mm + seg.centroid_mm.normalized() * model().scaled_spec().palm.half_thickness_mm;
  const std::vector<double> spread = HandSpreads(options_, 1, 3.0);
  double best_score = std::numeric_limits<double>::infinity();
  std::array<double, kHandParams> best{};
  for (int k = 0; k < options_.init_orientations; ++k) {
    const Eigen::Quaterniond q = InitialOrientation(k, options_.init_orientations);
    auto start = HandModel::OpenPalmPose(centre, model().side());
    start[kHandQuaternion] = q.w();
    start[kHandQuaternion + 1] = q.x();
    start[kHandQuaternion + 2] = q.y();
    start[kHandQuaternion + 3] = q.z();
    Rng rng(SearchSeed(options_.seed, frame_, 1000 + k));
    const auto population =
        PerturbedPopulation(start, spread, options_.particles, bounds, &rng);
    double score = 0;
    const auto pose = Optimize(population, bounds, options_.init_generations,
                               SearchSeed(options_.seed, frame_, k), &score);
    if (score < best_score) {
      best_score = score;
      best = pose;
    }
  }
  result->params = best;
  result->objective = best_score;
  result->status = TrackStatus::kInitialized;
  return true;
}

HandTrackResult HandTracker::Track(const HandFrame& frame) {
  HandTrackResult result;
  const std::int64_t evaluations_before = objective_->evaluations();
  std::vector<Eigen::Vector3d> previous;
  if (pose_) previous.emplace_back((*pose_)[0], (*pose_)[1], (*pose_)[2]);
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  const HandSegmentation seg = SegmentHand(frame.depth_mm, frame.skin.empty() ? nullptr : &frame.skin,
                                           camera_, previous, options_.segmentation);
  const auto t1 = Clock::now();
  result.segmentation_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
  ++frame_;
  if (seg.valid_depth_pixels == 0 || !seg.found(options_.segmentation)) {
    result.status = seg.valid_depth_pixels == 0 ? TrackStatus::kNoDepth : TrackStatus::kNoHand;
    pose_.reset();  // when the hand comes back, start afresh
    return result;
  }
  if (!pose_) {
    Initialize(seg, &result);
  } else {
    // Zoom on the previous solution (the motion between frames stays inside the margin).
    std::vector<Primitive> prims(kHandPrimitives);
    decoder_->Decode(*pose_, prims);
    double box[4];
    if (!ProjectedBox(prims, camera_, box)) std::copy(seg.box, seg.box + 4, box);
    SetObservation(seg, box);
    const Bounds bounds = HandModel::ParamBounds();
    Rng rng(SearchSeed(options_.seed, frame_, 999));
    const auto population =
        PerturbedPopulation(*pose_, HandSpreads(options_, 1, 1.0), options_.particles, bounds, &rng);
    result.params = Optimize(population, bounds, options_.generations,
                             SearchSeed(options_.seed, frame_, 0), &result.objective);
    result.status = TrackStatus::kTracked;
  }
  result.has_pose = true;
  result.search_ms = std::chrono::duration<double, std::milli>(Clock::now() - t1).count();
  const auto kp = model().Keypoints(result.params);
  std::copy(kp.begin(), kp.end(), result.keypoints_mm.begin());
  result.evaluations = objective_->evaluations() - evaluations_before;
  if (result.objective > options_.lost_objective) {
    result.status = TrackStatus::kLost;
    pose_.reset();
  } else {
    pose_ = result.params;
  }
  return result;
}

}  // namespace mbtrack
