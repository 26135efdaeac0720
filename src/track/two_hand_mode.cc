#include "mbtrack/track/two_hand_mode.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "mbtrack/objective/hand_priors.h"
#include "mbtrack/observe/skin_detector.h"
#include "mbtrack/optimize/population.h"
#include "mbtrack/render/tile_renderer.h"
#include "mbtrack/track/hand_search.h"

namespace mbtrack {
namespace {

// Pixels around a tracked hand's silhouette that the skin blob's dilation (5 px) may cover.
constexpr int kExplainedMarginPx = 7;

// Every search of a frame draws its own reproducible streams, SearchSeed(seed, frame, number):
// these are the numbers. A start of both hands numbers its searches from kStartSearch times
// 1 + the side assignment tried; a search's population is drawn from stream
// kPopulationStream + its number, its PSO from the number itself.
constexpr int kTrackSearch = 0;
constexpr int kStartSearch = 1000;  // + 0: the nearer hand, + kSecondHand, + kJointRefine
constexpr int kSecondHand = 100;
constexpr int kJointRefine = 200;
constexpr int kRecoverSearch = 3000;  // the lost hand, + kSecondHand: the other alone, + kJointRefine
constexpr int kPopulationStream = 100000;

// Where a hand waits while it is out of view or the other is initialized: far to the side of
// and behind every view of the camera frame (|x| <= 5000 mm is the position bound).
constexpr double kParkedPalmMm[3] = {4900, 0, 200};

std::span<const double> Hand(std::span<const double> p, int hand) { return p.subspan(hand * kHandParams, kHandParams); }

// The palm centre lies behind the visible surface by about the palm's half-thickness.
Eigen::Vector3d PalmBehind(const Eigen::Vector3d& surface_mm, const HandModel& model) {
  return surface_mm + surface_mm.normalized() * model.scaled_spec().palm.half_thickness_mm;
}

// Centroids (camera frame) of the hand pixels with depth inside `box`, left and right of
// column `split_u`; false if a side has no such pixel.
bool SplitCentroids(const HandSegmentation& seg, const Camera& camera, const double box[4], double split_u,
                    Eigen::Vector3d out[2]) {
  Eigen::Vector3d sum[2] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  int count[2] = {0, 0};
  for (int y = static_cast<int>(box[1]); y <= static_cast<int>(box[3]); ++y) {
    for (int x = static_cast<int>(box[0]); x <= static_cast<int>(box[2]); ++x) {
      const float z = seg.depth_mm(x, y);
      if (!seg.mask(x, y) || z <= 0) continue;
      const int side = x < split_u ? 0 : 1;
      sum[side] += camera.Unproject(x, y, z);
      ++count[side];
    }
  }
  if (count[0] == 0 || count[1] == 0) return false;
  out[0] = sum[0] / count[0];
  out[1] = sum[1] / count[1];
  return true;
}

}  // namespace

std::array<double, kHandParams> ParkedHandPose(Side side) {
  return HandModel::OpenPalmPose(Eigen::Vector3d(kParkedPalmMm[0], kParkedPalmMm[1], kParkedPalmMm[2]), side);
}

std::string TwoHandTrackerOptions::Validate() const {
  if (auto msg = search.Validate(); !msg.empty()) return msg;
  if (!(collision_weight >= 0 && std::isfinite(collision_weight))) return "collision weight must be finite and >= 0";
  if (!(side_prior_margin >= 0 && side_prior_margin < 1)) return "side_prior_margin must be in [0, 1)";
  return {};
}

TwoHandMode::TwoHandMode(const Camera& camera, HandModel left, HandModel right, const TwoHandTrackerOptions& options,
                         int num_threads)
    : TwoHandMode(camera, std::move(left), std::move(right), options, std::make_shared<ThreadTeam>(num_threads)) {}

TwoHandMode::TwoHandMode(const Camera& camera, HandModel left, HandModel right, const TwoHandTrackerOptions& options,
                         std::shared_ptr<ThreadTeam> team)
    : camera_(camera), options_(options), team_(std::move(team)) {
  if (!team_) throw std::invalid_argument("TwoHandMode: no thread team");
  if (auto msg = options_.Validate(); !msg.empty()) throw std::invalid_argument(msg);
  if (auto msg = camera_.Validate(); !msg.empty()) throw std::invalid_argument(msg);
  trend_ = ObjectiveTrend(options_.search.verdict.max_objective_jump);
  if (left.side() != Side::kLeft || right.side() != Side::kRight) {
    throw std::invalid_argument("two-hand tracking needs a left and a right hand model, in that order");
  }
  camera_.cam_from_world = Eigen::Isometry3d::Identity();  // poses live in the camera frame
  models_ = {left, right};
  hand_decoders_ = {std::make_shared<HandDecoder>(std::move(left)), std::make_shared<HandDecoder>(std::move(right))};
  decoder_ = std::make_shared<CompositeDecoder>(
      std::vector<std::shared_ptr<const Decoder>>{hand_decoders_[0], hand_decoders_[1]});
  std::vector<Primitive> prims(decoder_->num_primitives());
  Params any{};
  for (int h = 0; h < 2; ++h) {
    const auto parked = ParkedHandPose(models_[h].side());
    std::copy(parked.begin(), parked.end(), any.begin() + h * kHandParams);
  }
  decoder_->Decode(any, prims);
  for (int h = 0; h < 2; ++h) {
    for (int i = 0; i < kHandPrimitives; ++i) {
      label_hand_[prims[decoder_->primitive_offset(h) + i].label] = static_cast<std::uint8_t>(1 + h);
    }
  }
  const double collision = options_.collision_weight;
  const HandModel l = models_[0], r = models_[1];
  auto make_objective = [&] {
    return std::make_unique<DepthSkinObjective>(
        decoder_, team_.get(), options_.search.objective,
        [l, r, collision](std::span<const double> p, std::span<const Sphere> spheres) {
          double penalty = AdjacentFingerPenalty(l, Hand(p, 0)) + AdjacentFingerPenalty(r, Hand(p, 1));
          if (collision > 0) {  // the decoder's spheres: left hand's, then right hand's
            penalty +=
                collision * HandInterpenetrationMm(spheres.first<kHandCollisionSpheres>(),
                                                   spheres.subspan<kHandCollisionSpheres, kHandCollisionSpheres>());
          }
          return penalty;
        });
  };
  objective_ = make_objective();
  if (options_.search.coarse_generations > 0) coarse_objective_ = make_objective();
}

TwoHandMode::~TwoHandMode() = default;

std::int64_t TwoHandMode::evaluations() const {
  return objective_->evaluations() + (coarse_objective_ ? coarse_objective_->evaluations() : 0);
}

std::vector<double> TwoHandMode::CheckPose(std::span<const double> params) const {
  if (params.size() != kTwoHandParams) throw std::invalid_argument("SetPose: need 54 parameters (left, right)");
  for (double v : params) {
    if (!std::isfinite(v)) throw std::invalid_argument("SetPose: parameters must be finite");
  }
  std::vector<double> pose(params.begin(), params.end());
  for (int h = 0; h < 2; ++h) NormalizeHandQuaternion(std::span<double>(pose).subspan(h * kHandParams, kHandParams));
  return pose;
}

std::vector<Primitive> TwoHandMode::Primitives(std::span<const double> params) const {
  std::vector<Primitive> prims(decoder_->num_primitives());
  decoder_->Decode(params, prims);
  return prims;
}

void TwoHandMode::Reset() {
  poses_ = {};
  trend_.Reset();
}

void TwoHandMode::SyncLoopPose(TrackingLoop<TrackResult>& loop) const {
  if (!poses_[0] || !poses_[1]) {
    loop.SetPose(std::nullopt);
    return;
  }
  std::vector<double> p(kTwoHandParams);
  for (int h = 0; h < 2; ++h) std::copy(poses_[h]->begin(), poses_[h]->end(), p.begin() + h * kHandParams);
  loop.SetPose(std::move(p));
}

TrackResult TwoHandMode::NewFit() const {
  TrackResult fit;
  fit.parts.resize(2);
  for (int h = 0; h < 2; ++h) fit.parts[h].side = models_[h].side();
  return fit;
}

void TwoHandMode::SetObservation(const HandSegmentation& seg, const double box[4]) {
  const Roi roi = SquareRoiAround(box[0], box[1], box[2], box[3], options_.search.roi_margin);
  const int t = options_.search.tile;
  tile_camera_ = ZoomToRoi(camera_, roi, t, t);
  tile_depth_mm_ = ResampleNearest(seg.depth_mm, roi, t, t);
  tile_skin_ = ResampleNearest(seg.mask, roi, t, t);
  objective_->SetObservations({tile_camera_}, {ObservationTile::FromImages(tile_depth_mm_, tile_skin_)});
  if (!coarse_objective_) return;
  const int c = options_.search.coarse_tile;
  coarse_objective_->SetObservations(
      {ZoomToRoi(camera_, roi, c, c)},
      {ObservationTile::FromImages(ResampleNearest(seg.depth_mm, roi, c, c), ResampleNearest(seg.mask, roi, c, c))});
}

bool TwoHandMode::HandsBox(const Params& p, int first_hand, int hands, double box[4]) const {
  std::vector<Primitive> prims(decoder_->num_primitives());
  decoder_->Decode(p, prims);
  // The hands' primitives are contiguous, left then right.
  return ProjectedBox(std::span(prims).subspan(decoder_->primitive_offset(first_hand), hands * kHandPrimitives),
                      camera_, box);
}

TwoHandMode::Params TwoHandMode::Search(const Params& center, const Bounds& bounds, double spread_scale,
                                        int generations, int search, std::span<const bool> free_hands, double* score,
                                        bool coarse) {
  std::vector<double> spread = HandSpreads(options_.search, 2, spread_scale);
  for (int h = 0; h < 2; ++h) {
    if (!free_hands[h]) std::fill_n(spread.begin() + h * kHandParams, kHandParams, 0.0);
  }
  const std::vector<double> best = SearchHands(*objective_, bounds, options_.search, center, spread, generations,
                                               SearchSeed(options_.search.seed, frame_, kPopulationStream + search),
                                               SearchSeed(options_.search.seed, frame_, search), free_hands, score,
                                               coarse ? coarse_objective_.get() : nullptr);
  Params p;
  std::copy(best.begin(), best.end(), p.begin());
  return p;
}

TwoHandMode::Params TwoHandMode::InitializeHand(int hand, const Params& others, const Eigen::Vector3d& centre,
                                                int search_base, double* score) {
  Bounds bounds = decoder_->ParamBounds();
  FreezeHand(&bounds, 1 - hand, Hand(std::span<const double>(others), 1 - hand));
  const bool free_hands[2] = {hand == 0, hand == 1};
  const std::uint64_t seed = SearchSeed(options_.search.seed, frame_, search_base);
  std::vector<HandStart> starts;
  ScreenHandStarts(*objective_, bounds, options_.search, others, hand, models_[hand].side(), centre, seed, 0, 0,
                   &starts);
  const HandStart best = RefineHandStarts(
      std::move(starts), [this](int) -> BatchObjective& { return *objective_; }, bounds, options_.search, seed, 1,
      free_hands);
  *score = best.score;
  Params p;
  std::copy(best.params.begin(), best.params.end(), p.begin());
  return p;
}

void TwoHandMode::InitializeBoth(const HandSegmentation& seg, TrackResult* result, const Params* tracked, bool swap) {
  SetObservation(seg, seg.box);
  // Two regions: one hand each; one merged region: its halves left and right of its centroid.
  const std::vector<MaskRegion> regions = LargestRegions(seg, camera_, 2);
  Eigen::Vector3d centres[2];  // image left, image right
  bool split = false;
  // A second region much smaller than the first is a speck or a fingertip, not a hand.
  if (regions.size() == 2 && regions[0].with_depth > 0 && regions[1].with_depth > 0 &&
      regions[1].pixels >= std::max(options_.search.segmentation.min_pixels, regions[0].pixels / 10)) {
    const bool first_left = regions[0].centroid_mm.x() / regions[0].centroid_mm.z() <
                            regions[1].centroid_mm.x() / regions[1].centroid_mm.z();
    centres[0] = regions[first_left ? 0 : 1].centroid_mm;
    centres[1] = regions[first_left ? 1 : 0].centroid_mm;
    split = true;
  } else {
    const Eigen::Vector2d uv = camera_.ProjectCam(seg.centroid_mm);
    split = SplitCentroids(seg, camera_, seg.box, uv.x(), centres);
  }
  if (!split) centres[0] = centres[1] = seg.centroid_mm;

  // Both assignments of the sides to the image halves (a person facing the camera shows the
  // right hand on the left; an egocentric camera the other way round); the nearer hand first,
  // so the farther one is searched with its occluder in place. A mirrored hand explains a depth
  // image almost as well as the right one, so the view's convention wins unless the other
  // assignment explains the frame clearly better.
  // While tracking, the assignment the hands already have is the prior (continuity).
  int prior = options_.view == CameraView::kFacing ? 0 : 1;
  if (tracked) {
    const double left_u = (*tracked)[0] / (*tracked)[2],
                 right_u = (*tracked)[kHandParams] / (*tracked)[kHandParams + 2];
    prior = right_u < left_u ? 0 : 1;
  }
  double best_score = std::numeric_limits<double>::infinity(), best_ranked = best_score;
  Params best{};
  for (int k = 0; k < (swap ? 2 : 1); ++k) {
    const int assignment = k == 0 ? prior : 1 - prior;
    Eigen::Vector3d centre[2];  // per hand (left, right)
    centre[1] = centres[assignment == 0 ? 0 : 1];
    centre[0] = centres[assignment == 0 ? 1 : 0];
    const int first = centre[0].z() <= centre[1].z() ? 0 : 1;
    Params p{};
    for (int h = 0; h < 2; ++h) {
      const auto parked = ParkedHandPose(models_[h].side());
      std::copy(parked.begin(), parked.end(), p.begin() + h * kHandParams);
    }
    const int base = kStartSearch * (1 + assignment);
    double s = 0;
    p = InitializeHand(first, p, PalmBehind(centre[first], models_[first]), base, &s);
    p = InitializeHand(1 - first, p, PalmBehind(centre[1 - first], models_[1 - first]), base + kSecondHand, &s);
    const bool both[2] = {true, true};
    p = Search(p, decoder_->ParamBounds(), 1.0, options_.search.init_generations, base + kJointRefine, both, &s);
    // Against the convention, an assignment must win by the margin; E itself is reported.
    const double ranked = k == 1 ? s * (1 + options_.side_prior_margin) : s;
    if (ranked < best_ranked) {
      best_ranked = ranked;
      best_score = s;
      best = p;
    }
  }
  result->objective = best_score;
  for (int h = 0; h < 2; ++h) {
    result->parts[h].status = TrackStatus::kInitialized;
    result->parts[h].params.assign(best.begin() + h * kHandParams, best.begin() + (h + 1) * kHandParams);
  }
}

void TwoHandMode::RecoverHand(int hand, const HandSegmentation& seg, TrackResult* result) {
  const int other = 1 - hand;
  Params p{};
  const auto parked = ParkedHandPose(models_[hand].side());
  std::copy(parked.begin(), parked.end(), p.begin() + hand * kHandParams);
  std::copy(poses_[other]->begin(), poses_[other]->end(), p.begin() + other * kHandParams);
  // Where the lost hand can be: the hand pixels the tracked hand does not explain (its
  // silhouette grown by more than the skin blob's dilation, so that margin is not taken for a
  // hand).
  std::vector<Primitive> prims(decoder_->num_primitives());
  decoder_->Decode(p, prims);
  const RenderedImages rendered =
      RenderImages(std::span(prims).subspan(decoder_->primitive_offset(other), kHandPrimitives), camera_);
  const Image<std::uint8_t> covered = DilateDisc(rendered.labels, kExplainedMarginPx);
  HandSegmentation rest;
  rest.mask = seg.mask;
  rest.depth_mm = seg.depth_mm;
  for (size_t i = 0; i < rest.mask.pixels().size(); ++i) {
    if (covered.pixels()[i]) {
      rest.mask.pixels()[i] = 0;
      rest.depth_mm.pixels()[i] = 0;
    }
  }
  const std::vector<MaskRegion> regions = LargestRegions(rest, camera_, 1);
  const bool tracked_hand[2] = {other == 0, other == 1};
  double box[4];
  if (!HandsBox(p, other, 1, box)) std::copy(seg.box, seg.box + 4, box);
  double s = 0;
  if (regions.empty() || regions[0].pixels < options_.search.segmentation.min_pixels || regions[0].with_depth == 0) {
    // Nothing left for the lost hand: it is out of view. Track the other one alone (the lost
    // hand stays parked) instead of searching for a hand that is not there every frame.
    SetObservation(seg, box);
    Bounds bounds = decoder_->ParamBounds();
    FreezeHand(&bounds, hand, parked);
    p = Search(p, bounds, 1.0, options_.search.generations, kRecoverSearch + kSecondHand, tracked_hand, &s);
    result->objective = s;
    result->parts[hand].status = TrackStatus::kNoHand;
    result->parts[other].status = TrackStatus::kTracked;
    result->parts[other].params.assign(p.begin() + other * kHandParams, p.begin() + (other + 1) * kHandParams);
    result->parts[hand].params.assign(parked.begin(), parked.end());
    return;
  }
  const Eigen::Vector3d centre = regions[0].centroid_mm;
  box[0] = std::min(box[0], regions[0].box[0]);
  box[1] = std::min(box[1], regions[0].box[1]);
  box[2] = std::max(box[2], regions[0].box[2]);
  box[3] = std::max(box[3], regions[0].box[3]);
  SetObservation(seg, box);
  p = InitializeHand(hand, p, PalmBehind(centre, models_[hand]), kRecoverSearch, &s);
  const bool both[2] = {true, true};
  p = Search(p, decoder_->ParamBounds(), 1.0, options_.search.generations, kRecoverSearch + kJointRefine, both, &s);
  result->objective = s;
  for (int h = 0; h < 2; ++h) {
    result->parts[h].status = h == hand ? TrackStatus::kInitialized : TrackStatus::kTracked;
    result->parts[h].params.assign(p.begin() + h * kHandParams, p.begin() + (h + 1) * kHandParams);
  }
}

void TwoHandMode::Verify(std::span<const double> p, TrackResult* result) {
  std::vector<Primitive> prims(decoder_->num_primitives());
  decoder_->Decode(p, prims);
  result->quality = MeasureFit(RenderImages(prims, tile_camera_), tile_depth_mm_, tile_skin_, label_hand_, 2,
                               options_.search.objective.depth.clamp_mm);
  for (int h = 0; h < 2; ++h) {
    TrackedPart& out = result->parts[h];
    if (out.status == TrackStatus::kNoHand) continue;  // parked out of view: nothing to judge
    out.visible_pixels = result->quality.parts[h].visible_pixels;
    out.match = result->quality.parts[h].precision();
    if (!PartVerified(result->quality, h, options_.search.verdict)) out.status = TrackStatus::kLost;
  }
}

void TwoHandMode::Observe(std::span<const double> pose) {
  Params previous;
  std::copy(pose.begin(), pose.end(), previous.begin());
  double box[4];
  if (!HandsBox(previous, 0, 2, box)) std::copy(seg_.box, seg_.box + 4, box);
  SetObservation(seg_, box);
}

TrackResult TwoHandMode::Search(std::span<const double> pose) {
  Params p;
  std::copy(pose.begin(), pose.end(), p.begin());
  const bool both[2] = {true, true};
  TrackResult fit = NewFit();
  p = Search(p, decoder_->ParamBounds(), 1.0, options_.search.generations, kTrackSearch, both, &fit.objective, true);
  fit.params.assign(p.begin(), p.end());
  for (int h = 0; h < 2; ++h) {
    fit.parts[h].status = TrackStatus::kTracked;
    fit.parts[h].params.assign(p.begin() + h * kHandParams, p.begin() + (h + 1) * kHandParams);
  }
  return fit;
}

std::optional<TrackResult> TwoHandMode::Start(std::span<const double> tracked) {
  TrackResult fit = NewFit();
  if (!tracked.empty()) {
    // The fresh start keeps the tracked sides: a mirrored pair can explain a frame better than a
    // fresh start of the right sides (synthetic seed 4, frame 78: E 10.6 against 18.0, the pair
    // 130 mm off). The sides are decided again when both hands are lost.
    Params pair;
    std::copy(tracked.begin(), tracked.end(), pair.begin());
    InitializeBoth(seg_, &fit, &pair, false);  // on the whole region's tile
  } else if (!poses_[0] && !poses_[1]) {
    InitializeBoth(seg_, &fit);
  } else {
    RecoverHand(poses_[0] ? 1 : 0, seg_, &fit);
  }
  for (const TrackedPart& part : fit.parts) fit.params.insert(fit.params.end(), part.params.begin(), part.params.end());
  return fit;
}

void TwoHandMode::Rescore(TrackResult* tracked) {
  objective_->Evaluate(tracked->params, std::span<double>(&tracked->objective, 1));
}

LoopVerdict TwoHandMode::Judge(TrackResult* fit) {
  Verify(fit->params, fit);
  if (JudgeFit(fit->quality, options_.search.verdict) == FitVerdict::kGood && !trend_.Jumped(fit->objective)) {
    return LoopVerdict::kGood;
  }
  for (const TrackedPart& h : fit->parts) {
    if (h.status == TrackStatus::kLost) return LoopVerdict::kPartLost;  // started again next frame
  }
  return LoopVerdict::kDoubtful;
}

std::optional<TrackStatus> TwoHandMode::Begin(const MultiFrame& frame, std::int64_t index,
                                              const std::optional<std::vector<double>>& pose) {
  if (frame.views.size() != 1) {
    throw std::invalid_argument("Track: two hands are tracked in one view, got " + std::to_string(frame.views.size()));
  }
  if (pose) {  // the loop tracks from the pair: both hands have that pose
    for (int h = 0; h < 2; ++h) {
      poses_[h].emplace();
      std::copy_n(pose->begin() + h * kHandParams, kHandParams, poses_[h]->begin());
    }
  }
  std::vector<Eigen::Vector3d> previous;
  std::vector<WristPlane> wrists;
  for (int h = 0; h < 2; ++h) {
    if (!poses_[h]) continue;
    previous.emplace_back((*poses_[h])[0], (*poses_[h])[1], (*poses_[h])[2]);
    wrists.push_back(WristPlaneOf(models_[h], *poses_[h]));
  }
  const FrameView& view = frame.views[0];
  SegmentHand(view.depth_mm, view.skin.empty() ? nullptr : &view.skin, camera_, previous, options_.search.segmentation,
              wrists, &seg_);
  frame_ = index + 1;
  if (seg_.valid_depth_pixels == 0) return TrackStatus::kNoDepth;
  if (!seg_.found(options_.search.segmentation)) return TrackStatus::kNoHand;
  return std::nullopt;
}

void TwoHandMode::End(TrackingStep<TrackResult>& step, bool tracking, TrackingLoop<TrackResult>& loop) {
  TrackResult& result = step.fit;
  // Both hands tracked by the search (the pair compared with a fresh start, or judged alone
  // with both verified): a good frame's E joins the trend.
  const bool tracked_both =
      tracking &&
      (step.started || step.kept ||
       (result.parts[0].status == TrackStatus::kTracked && result.parts[1].status == TrackStatus::kTracked));
  if (step.good() && tracked_both) trend_.RecordGood(result.objective);
  const bool fit_failed = result.objective > options_.search.lost_objective;
  bool any_lost = false, any_initialized = false;
  for (int h = 0; h < 2; ++h) {
    TrackedPart& out = result.parts[h];
    if (out.status == TrackStatus::kNoHand) continue;  // out of view; searched for again next frame
    out.has_pose = true;
    const auto kp = models_[h].Keypoints(out.params);
    std::copy(kp.begin(), kp.end(), out.keypoints_mm.begin());
    if (fit_failed) out.status = TrackStatus::kLost;
    any_initialized |= out.status == TrackStatus::kInitialized;
    if (out.status == TrackStatus::kLost) {
      any_lost = true;
      poses_[h].reset();
    } else {
      poses_[h].emplace();
      std::copy(out.params.begin(), out.params.end(), poses_[h]->begin());
    }
  }
  SyncLoopPose(loop);
  result.status = any_lost ? TrackStatus::kLost : any_initialized ? TrackStatus::kInitialized : TrackStatus::kTracked;
}

TrackResult TwoHandMode::Empty(TrackStatus status) const {
  TrackResult result = NewFit();
  result.SetStatus(status);
  return result;
}

}  // namespace mbtrack
