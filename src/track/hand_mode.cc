#include "mbtrack/track/hand_mode.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "mbtrack/objective/hand_priors.h"
#include "mbtrack/optimize/particle_swarm.h"
#include "mbtrack/optimize/population.h"
#include "mbtrack/render/tile_renderer.h"
#include "mbtrack/track/hand_search.h"

namespace mbtrack {
namespace {

// The verdict ignores observed pixels more than this beyond the fitted wrist (the forearm).
constexpr double kVerdictForearmMarginMm = 5.0;

// Every search of a frame draws its own reproducible streams, SearchSeed(seed, frame, number):
// these are the numbers. A tracking search draws its population from stream number +
// kPopulationStream; a start screens side model m's orientations as searches kScreenSearch * m
// and refines the best as kStartSearch.
constexpr int kTrackSearch = 0;
constexpr int kPopulationStream = 999;
constexpr int kStartSearch = 1000;
constexpr int kScreenSearch = 100;
constexpr int kSizeCalibrationSearch = 2000;

}  // namespace

std::string HandTrackerOptions::Validate() const {
  if (particles < 2 || particles > 4096) return "particles must be in [2, 4096]";
  if (generations < 1 || generations > 10000) return "generations must be in [1, 10000]";
  if (tile < 16 || tile > 256) return "tile must be in [16, 256]";
  if (coarse_generations < 0 || coarse_generations >= generations)
    return "coarse_generations must be in [0, generations)";
  if (coarse_tile < 16 || coarse_tile > tile) return "coarse_tile must be in [16, tile]";
  if (!(roi_margin >= 0 && roi_margin <= 2)) return "roi_margin must be in [0, 2]";
  if (!(c1 >= 0 && c2 >= 0 && c1 + c2 > 4)) return "PSO needs c1, c2 >= 0 and c1 + c2 > 4";
  if (randomize_every < 0) return "randomize_every must be >= 0";
  if (!(spread_position_mm >= 0) || !(spread_quaternion >= 0) || !(spread_angle_rad >= 0)) {
    return "perturbation spreads must be >= 0";
  }
  if (!(lost_objective > 0)) return "lost_objective must be > 0";
  if (init_orientations < 1 || init_generations < 1 || init_screen_generations < 1 || init_refine < 1) {
    return "initialization budget must be >= 1";
  }
  if (reinit_after < 0) return "reinit_after must be >= 0";
  if (auto msg = size_calibration.Validate(); !msg.empty()) return msg;
  if (auto msg = verdict.Validate(); !msg.empty()) return msg;
  if (auto msg = objective.Validate(); !msg.empty()) return msg;
  return segmentation.Validate();
}

HandMode::HandMode(const Camera& camera, HandModel model, const HandTrackerOptions& options, int num_threads)
    : HandMode(camera, std::move(model), options, std::make_shared<ThreadTeam>(num_threads)) {}

HandMode::HandMode(const Camera& camera, HandModel model, const HandTrackerOptions& options,
                   std::shared_ptr<ThreadTeam> team)
    : camera_(camera), options_(options), team_(std::move(team)) {
  if (!team_) throw std::invalid_argument("HandMode: no thread team");
  if (auto msg = options_.Validate(); !msg.empty()) throw std::invalid_argument(msg);
  if (auto msg = camera_.Validate(); !msg.empty()) throw std::invalid_argument(msg);
  camera_.cam_from_world = Eigen::Isometry3d::Identity();  // poses live in the camera frame
  const Side other = model.side() == Side::kRight ? Side::kLeft : Side::kRight;
  const HandSpec spec = model.scaled_spec();
  base_spec_ = spec;
  models_.push_back(MakeSideModel(std::move(model)));
  if (options_.side_auto) models_.push_back(MakeSideModel(HandModel(spec, other)));
}

HandMode::~HandMode() = default;

HandMode::SideModel HandMode::MakeSideModel(HandModel model) {
  SideModel m;
  auto decoder = std::make_shared<const HandDecoder>(std::move(model));
  m.decoder = decoder;
  auto make_objective = [&] {
    return std::make_unique<DepthSkinObjective>(decoder, team_.get(), options_.objective,
                                                [decoder](std::span<const double> p, std::span<const Sphere>) {
                                                  return AdjacentFingerPenalty(decoder->model(), p);
                                                });
  };
  m.objective = make_objective();
  if (options_.coarse_generations > 0) m.coarse_objective = make_objective();
  return m;
}

std::int64_t HandMode::evaluations() const {
  std::int64_t n = retired_evaluations_;
  for (const SideModel& m : models_) {
    n += m.objective->evaluations() + (m.coarse_objective ? m.coarse_objective->evaluations() : 0);
  }
  return n;
}

std::vector<double> HandMode::CheckPose(std::span<const double> params) const {
  if (params.size() != kHandParams) throw std::invalid_argument("SetPose: need 27 parameters");
  Params p;
  std::copy(params.begin(), params.end(), p.begin());
  for (double v : p) {
    if (!std::isfinite(v)) throw std::invalid_argument("SetPose: parameters must be finite");
  }
  NormalizeHandQuaternion(p);
  return std::vector<double>(p.begin(), p.end());
}

std::vector<LabelInfo> HandMode::Labels() const { return active().decoder->Labels(); }

std::vector<Primitive> HandMode::Primitives(std::span<const double> params) const {
  std::vector<Primitive> prims(kHandPrimitives);
  active().decoder->Decode(params, prims);
  return prims;
}

int HandMode::ModelOf(const TrackResult& fit) const {
  return fit.parts[0].side == models_[0].decoder->model().side() ? 0 : 1;
}

TrackResult HandMode::MakeFit(int m, std::span<const double> params, double objective) const {
  TrackResult fit;
  fit.params.assign(params.begin(), params.end());
  fit.objective = objective;
  fit.parts.resize(1);
  fit.parts[0].side = models_[m].decoder->model().side();
  return fit;
}

void HandMode::SetObservation(const HandSegmentation& seg, const double box[4]) {
  const Roi roi = SquareRoiAround(box[0], box[1], box[2], box[3], options_.roi_margin);
  const int t = options_.tile;
  tile_camera_ = ZoomToRoi(camera_, roi, t, t);
  tile_depth_mm_ = ResampleNearest(seg.depth_mm, roi, t, t);
  tile_skin_ = ResampleNearest(seg.mask, roi, t, t);
  const ObservationTile tile = ObservationTile::FromImages(tile_depth_mm_, tile_skin_);
  for (SideModel& m : models_) m.objective->SetObservations({tile_camera_}, {tile});
  if (options_.coarse_generations == 0) return;
  const int c = options_.coarse_tile;
  const ObservationTile coarse =
      ObservationTile::FromImages(ResampleNearest(seg.depth_mm, roi, c, c), ResampleNearest(seg.mask, roi, c, c));
  for (SideModel& m : models_) m.coarse_objective->SetObservations({ZoomToRoi(camera_, roi, c, c)}, {coarse});
}

FitQuality HandMode::Measure(const SideModel& m, std::span<const double> params) const {
  std::vector<Primitive> prims(kHandPrimitives);
  m.decoder->Decode(params, prims);
  std::array<std::uint8_t, 256> label_part{};
  for (const Primitive& p : prims) label_part[p.label] = 1;
  // What lies beyond the fitted wrist is forearm, not hand: not the model's to explain.
  const WristPlane wrist = WristPlaneOf(m.decoder->model(), params);
  Image<std::uint8_t> hand = tile_skin_;
  for (int y = 0; y < hand.height(); ++y) {
    for (int x = 0; x < hand.width(); ++x) {
      const float z = tile_depth_mm_(x, y);
      if (!hand(x, y) || !(z > 0)) continue;
      const Eigen::Vector3d p = tile_camera_.Unproject(x, y, z);
      if ((p - wrist.wrist_mm).dot(wrist.into_hand) < -kVerdictForearmMarginMm) hand(x, y) = 0;
    }
  }
  return MeasureFit(RenderImages(prims, tile_camera_), tile_depth_mm_, hand, label_part, 1,
                    options_.objective.depth.clamp_mm);
}

HandMode::Params HandMode::Optimize(SideModel& m, std::span<const double> center, double spread_scale, int generations,
                                    int search, double* best_score) {
  const bool free_hand[1] = {true};
  const std::vector<double> best =
      SearchHands(*m.objective, HandModel::ParamBounds(), options_, center, HandSpreads(options_, 1, spread_scale),
                  generations, SearchSeed(options_.seed, frame_, search + kPopulationStream),
                  SearchSeed(options_.seed, frame_, search), free_hand, best_score, m.coarse_objective.get());
  Params p;
  std::copy(best.begin(), best.end(), p.begin());
  return p;
}

TrackResult HandMode::Initialize(const HandSegmentation& seg) {
  const Bounds bounds = HandModel::ParamBounds();
  const std::uint64_t seed = SearchSeed(options_.seed, frame_, kStartSearch);
  std::vector<HandStart> starts;
  // Until a verified start has chosen the side, side_auto tries both.
  const int sides = side_decided_ ? 1 : static_cast<int>(models_.size());
  for (int s = 0; s < sides; ++s) {
    const int index = side_decided_ ? active_ : s;
    const HandModel& model = models_[index].decoder->model();
    // The palm centre lies behind the visible surface, by about the palm's half-thickness.
    const Eigen::Vector3d centre =
        seg.centroid_mm + seg.centroid_mm.normalized() * model.scaled_spec().palm.half_thickness_mm;
    const auto open = HandModel::OpenPalmPose(centre, model.side());
    ScreenHandStarts(*models_[index].objective, bounds, options_, open, 0, model.side(), centre, seed,
                     kScreenSearch * index, index, &starts);
  }
  const bool free_hand[1] = {true};
  const HandStart best = RefineHandStarts(
      std::move(starts), [this](int model) -> BatchObjective& { return *models_[model].objective; }, bounds, options_,
      seed, kStartSearch, free_hand);
  return MakeFit(best.model, best.params, best.score);
}

void HandMode::CalibrateSize(TrackResult* result) {
  const HandSizeCalibrationOptions& o = options_.size_calibration;
  if (calibration_seen_++ % o.spacing != 0) return;
  CalibrationFrame kept{tile_camera_, ObservationTile::FromImages(tile_depth_mm_, tile_skin_), {}};
  std::copy(result->params.begin(), result->params.end(), kept.params.begin());
  calibration_frames_.push_back(std::move(kept));
  if (static_cast<int>(calibration_frames_.size()) < o.frames) return;
  const HandSizeEstimate estimate =
      EstimateHandSize(base_spec_, model().side(), calibration_frames_, options_, o, team_.get(),
                       SearchSeed(options_.seed, frame_, kSizeCalibrationSearch));
  const HandSpec spec = ResizeHandSpec(base_spec_, estimate.size);
  retired_evaluations_ = evaluations();  // the count goes on over the resized models
  for (SideModel& m : models_) m = MakeSideModel(HandModel(spec, m.decoder->model().side()));
  // This frame's refit at the new size (the kept frames' last) is its pose, on its tile.
  const CalibrationFrame& last = calibration_frames_.back();
  for (SideModel& m : models_) m.objective->SetObservations({last.tile_camera}, {last.observation});
  result->params.assign(estimate.params.back().begin(), estimate.params.back().end());
  active().objective->Evaluate(result->params, std::span<double>(&result->objective, 1));
  result->quality = Measure(active(), result->params);
  result->evaluations += estimate.evaluations;
  result->size_calibrated = true;
  calibration_frames_.clear();
  size_estimate_ = estimate;
}

void HandMode::Observe(std::span<const double> pose) {
  // Zoom on the previous solution (the motion between frames stays inside the margin).
  std::vector<Primitive> prims(kHandPrimitives);
  active().decoder->Decode(pose, prims);
  double box[4];
  if (!ProjectedBox(prims, camera_, box)) std::copy(seg_.box, seg_.box + 4, box);
  SetObservation(seg_, box);
}

TrackResult HandMode::Search(std::span<const double> pose) {
  double objective = 0;
  const Params p = Optimize(models_[active_], pose, 1.0, options_.generations, kTrackSearch, &objective);
  return MakeFit(active_, p, objective);
}

std::optional<TrackResult> HandMode::Start(std::span<const double> tracked) {
  if (!tracked.empty()) {  // without a pose, the frame's segmentation had no prior
    const Image<std::uint8_t>* skin = frame_image_->skin.empty() ? nullptr : &frame_image_->skin;
    SegmentHand(frame_image_->depth_mm, skin, camera_, {}, options_.segmentation, {}, &seg_);
  }
  if (!seg_.found(options_.segmentation)) return std::nullopt;
  SetObservation(seg_, seg_.box);
  return Initialize(seg_);
}

void HandMode::Rescore(TrackResult* tracked) {
  models_[ModelOf(*tracked)].objective->Evaluate(tracked->params, std::span<double>(&tracked->objective, 1));
}

LoopVerdict HandMode::Judge(TrackResult* fit) {
  fit->quality = Measure(models_[ModelOf(*fit)], fit->params);
  return JudgeFit(fit->quality, options_.verdict) == FitVerdict::kGood ? LoopVerdict::kGood : LoopVerdict::kDoubtful;
}

std::optional<TrackStatus> HandMode::Begin(const MultiFrame& frame, std::int64_t index,
                                           const std::optional<std::vector<double>>& pose) {
  if (frame.views.size() != 1) {
    throw std::invalid_argument("Track: one hand is tracked in one view, got " + std::to_string(frame.views.size()));
  }
  const FrameView& view = frame.views[0];
  std::vector<Eigen::Vector3d> previous;
  std::vector<WristPlane> wrists;
  if (pose) {
    previous.emplace_back((*pose)[0], (*pose)[1], (*pose)[2]);
    wrists.push_back(WristPlaneOf(model(), *pose));
  }
  SegmentHand(view.depth_mm, view.skin.empty() ? nullptr : &view.skin, camera_, previous, options_.segmentation, wrists,
              &seg_);
  frame_ = index + 1;
  if (seg_.valid_depth_pixels == 0) return TrackStatus::kNoDepth;
  if (!seg_.found(options_.segmentation)) return TrackStatus::kNoHand;
  frame_image_ = &view;
  return std::nullopt;
}

void HandMode::End(TrackingStep<TrackResult>& step, bool, TrackingLoop<TrackResult>& loop) {
  frame_image_ = nullptr;
  TrackResult& result = step.fit;
  active_ = ModelOf(result);
  const FitVerdict verdict =
      result.objective > options_.lost_objective ? FitVerdict::kBad : JudgeFit(result.quality, options_.verdict);
  // A suspect fit is trusted once a fresh start has failed to explain the frame better.
  if (verdict == FitVerdict::kGood) {
    suspect_checked_ = false;
  } else if (step.kept) {
    suspect_checked_ = true;
  } else if (step.started || step.doubtful_before == 0) {
    suspect_checked_ = false;
  }
  result.verified = verdict == FitVerdict::kGood || (verdict == FitVerdict::kSuspect && suspect_checked_);
  if (verdict == FitVerdict::kGood && options_.side_auto) side_decided_ = true;
  // The size is estimated on verified fits of the decided side only (a model of the wrong size
  // may leave a suspect fit that a fresh start cannot beat).
  if (options_.calibrate_size && !size_estimate_ && result.verified && (side_decided_ || !options_.side_auto)) {
    CalibrateSize(&result);
  }
  TrackedPart& hand = result.parts[0];
  hand.side = model().side();
  hand.has_pose = true;
  hand.params = result.params;
  const auto kp = model().Keypoints(result.params);
  std::copy(kp.begin(), kp.end(), hand.keypoints_mm.begin());
  if (result.objective > options_.lost_objective) {
    result.SetStatus(TrackStatus::kLost);
    loop.Reset();  // nothing to track from: the next frame starts afresh
    Reset();
  } else {
    if (result.size_calibrated) loop.SetPose(result.params);  // the refit at the new size replaces the fit
    result.SetStatus(!result.verified ? TrackStatus::kLost
                     : step.started   ? TrackStatus::kInitialized
                                      : TrackStatus::kTracked);
  }
}

TrackResult HandMode::Empty(TrackStatus status) const {
  TrackResult result;
  result.parts.resize(1);
  result.parts[0].side = model().side();
  result.SetStatus(status);
  return result;
}

}  // namespace mbtrack
