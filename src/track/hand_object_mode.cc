#include "mbtrack/track/hand_object_mode.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "mbtrack/core/random.h"
#include "mbtrack/optimize/particle_swarm.h"
#include "mbtrack/optimize/population.h"
#include "mbtrack/render/tile_renderer.h"
#include "mbtrack/track/hand_mode.h"
#include "mbtrack/track/hand_search.h"

namespace mbtrack {
namespace {

// Automatic start: a view shows the hand with at least this many skin pixels; the object is
// looked for within this distance of the palm centre and up to this size.
constexpr int kMinSkinPixels = 100;
constexpr double kObjectSearchRadiusMm = 200;
constexpr double kObjectSearchMaxSizeMm = 160;
// Every search of a frame draws its own reproducible streams (SearchSeed, two per search: the
// population's and the PSO's): these number them. The automatic start screens hand orientations
// relative to two views (kScreenSearch + 0, + 1), refines the best (kRefineSearch), then looks
// for the object (kObjectSearch) and refines both (kJointSearch).
constexpr int kTrackSearch = 0;
constexpr int kScreenSearch = 100;
constexpr int kRefineSearch = 102;
constexpr int kObjectSearch = 103;
constexpr int kJointSearch = 104;

Image<Rgb8> Crop(const Image<Rgb8>& image, int x0, int y0, int w, int h) {
  Image<Rgb8> out(w, h);
  for (int y = 0; y < h; ++y) std::copy_n(image.row(y0 + y) + x0, w, out.row(y));
  return out;
}

std::shared_ptr<const CompositeDecoder> MakeDecoder(const HandModel& hand, const std::optional<ObjectShape>& object,
                                                    const HandObjectTrackerOptions& o) {
  std::vector<std::shared_ptr<const Decoder>> parts = {std::make_shared<HandDecoder>(hand)};
  if (object) {
    parts.push_back(std::make_shared<ObjectDecoder>(*object, o.min_object_size_mm, o.max_object_size_mm));
  }
  return std::make_shared<CompositeDecoder>(std::move(parts));
}

}  // namespace

const char* HandObjectCuesName(HandObjectCues cues) {
  switch (cues) {
    case HandObjectCues::kColor:
      return "color";
    case HandObjectCues::kDepth:
      return "depth";
    case HandObjectCues::kBoth:
      return "both";
  }
  return "?";
}

HandObjectCues ParseHandObjectCues(const std::string& name) {
  for (HandObjectCues c : {HandObjectCues::kColor, HandObjectCues::kDepth, HandObjectCues::kBoth}) {
    if (name == HandObjectCuesName(c)) return c;
  }
  throw std::invalid_argument("unknown cues \"" + name + "\" (color, depth or both)");
}

HandObjectTrackerOptions::HandObjectTrackerOptions() {
  // The paper's skin map as it is: occlusion by the object splits the hand into several blobs.
  skin.blobs = 4;
  skin.dilation_radius_px = 0;
}

std::vector<int> SpreadViews(std::span<const Camera> cameras, int count) {
  std::vector<Eigen::Vector3d> axes;  // viewing directions in the world
  for (const Camera& c : cameras) axes.push_back(c.cam_from_world.linear().row(2).transpose().normalized());
  // Dissimilarity of two views: 1 - |cos| of the angle between their axes, so that opposite
  // cameras (mirrored silhouettes) count as alike and orthogonal ones as the most different.
  auto apart = [&](int a, int b) { return 1.0 - std::abs(axes[a].dot(axes[b])); };
  std::vector<int> chosen;
  // Dissimilarity to the nearest chosen view; -1 once chosen.
  std::vector<double> distance(cameras.size(), std::numeric_limits<double>::infinity());
  for (int k = 0; k < std::min<int>(count, static_cast<int>(cameras.size())); ++k) {
    int next = -1;  // the first camera, then the one least like those chosen (ties: the first)
    for (size_t v = 0; v < cameras.size(); ++v) {
      if (distance[v] >= 0 && (next < 0 || distance[v] > distance[next])) next = static_cast<int>(v);
    }
    chosen.push_back(next);
    distance[next] = -1;
    for (size_t v = 0; v < cameras.size(); ++v) {
      if (distance[v] >= 0) distance[v] = std::min(distance[v], apart(static_cast<int>(v), next));
    }
  }
  return chosen;
}

std::string HandObjectTrackerOptions::Validate() const {
  if (particles < 2 || particles > 100000) return "particles must be in [2, 100000]";
  if (generations < 1 || generations > 100000) return "generations must be in [1, 100000]";
  if (!(c1 + c2 > 4)) return "c1 + c2 must exceed 4";
  if (tile < 8 || tile > 1024) return "tile must be in [8, 1024] pixels";
  if (!(roi_margin >= 0 && roi_margin <= 2)) return "roi margin must be in [0, 2]";
  for (double s : {spread_position_mm, spread_quaternion, spread_angle_rad, spread_object_position_mm,
                   spread_object_quaternion, spread_object_size_mm}) {
    if (!(s >= 0 && std::isfinite(s))) return "perturbation spreads must be finite and >= 0";
  }
  if (!(lost_skin_term > 0 && lost_skin_term <= 1)) return "lost skin term must be in (0, 1]";
  if (!(doubtful_skin_term > 0 && doubtful_skin_term <= lost_skin_term)) {
    return "doubtful skin term must be in (0, lost skin term]";
  }
  if (reinit_after < 0) return "reinit_after must be >= 0";
  if (coarse_generations < 0 || coarse_generations >= generations)
    return "coarse generations must be in [0, generations)";
  if (coarse_views < 1) return "coarse views must be >= 1";
  if (!(min_object_size_mm > 0 && max_object_size_mm > min_object_size_mm)) {
    return "object sizes need 0 < min < max";
  }
  if (auto m = objective.Validate(); !m.empty()) return m;
  if (auto m = edges.Validate(); !m.empty()) return m;
  return skin.Validate();
}

std::vector<double> ObjectParams(const Eigen::Isometry3d& world_from_object, std::span<const double> size_mm) {
  const Eigen::Quaterniond q(world_from_object.linear());
  const Eigen::Vector3d t = world_from_object.translation();
  std::vector<double> p = {t.x(), t.y(), t.z(), q.w(), q.x(), q.y(), q.z()};
  if (p[3] < 0) {
    for (int i = 3; i < 7; ++i) p[i] = -p[i];
  }
  p.insert(p.end(), size_mm.begin(), size_mm.end());
  return p;
}

HandObjectMode::HandObjectMode(std::vector<Camera> cameras, HandModel hand, std::optional<ObjectShape> object,
                               const HandObjectTrackerOptions& options, SkinModel skin_model, int num_threads)
    : HandObjectMode(std::move(cameras), std::move(hand), object, options, std::move(skin_model),
                     std::make_shared<ThreadTeam>(num_threads)) {}

HandObjectMode::HandObjectMode(std::vector<Camera> cameras, HandModel hand, std::optional<ObjectShape> object,
                               const HandObjectTrackerOptions& options, SkinModel skin_model,
                               std::shared_ptr<ThreadTeam> team)
    : cameras_(std::move(cameras)),
      hand_(std::move(hand)),
      object_(object),
      options_(options),
      skin_model_(std::move(skin_model)),
      team_(std::move(team)),
      penetration_(hand_) {
  if (!team_) throw std::invalid_argument("HandObjectMode: no thread team");
  if (auto m = options_.Validate(); !m.empty()) throw std::invalid_argument(m);
  if (cameras_.empty()) throw std::invalid_argument("hand-object tracking needs at least one camera");
  for (size_t v = 0; v < cameras_.size(); ++v) {
    if (auto m = cameras_[v].Validate(); !m.empty()) {
      throw std::invalid_argument("camera " + std::to_string(v) + ": " + m);
    }
  }
  decoder_ = MakeDecoder(hand_, object_, options_);
  bounds_ = decoder_->ParamBounds();
  EdgeSkinObjectiveOptions objective = options_.objective;
  if (options_.cues == HandObjectCues::kDepth) objective.lambda = 0;
  const auto penalty = [this](std::span<const double> params, std::span<const Sphere> spheres) {
    return Penetration(params, spheres);
  };
  objective_ = std::make_unique<EdgeSkinObjective>(decoder_, team_.get(), objective, penalty);
  if (options_.coarse_generations > 0 && options_.coarse_views < static_cast<int>(cameras_.size())) {
    coarse_objective_ = std::make_unique<EdgeSkinObjective>(decoder_, team_.get(), objective, penalty);
    coarse_views_ = SpreadViews(cameras_, options_.coarse_views);
  }
  hand_decoder_ = MakeDecoder(hand_, std::nullopt, options_);
  hand_objective_ = std::make_unique<EdgeSkinObjective>(hand_decoder_, team_.get(), objective, penalty);
}

double HandObjectMode::Penetration(std::span<const double> params, std::span<const Sphere> spheres) const {
  const HandSpheres k = spheres.first<kHandCollisionSpheres>();  // the hand's (the object has none)
  double w = penetration_.SelfMm(k);
  if (object_ && static_cast<int>(params.size()) > kHandParams) {
    w = std::max(w, penetration_.ObjectMm(k, ObjectGeometry::FromParams(*object_, params.subspan(kHandParams))));
  }
  return w;
}

std::vector<double> HandObjectMode::CheckPose(std::span<const double> params) const {
  if (static_cast<int>(params.size()) != num_params()) {
    throw std::invalid_argument("SetPose: " + std::to_string(params.size()) + " parameters, the model has " +
                                std::to_string(num_params()));
  }
  std::vector<double> pose(params.begin(), params.end());
  for (int i = 0; i < num_params(); ++i) {
    if (!std::isfinite(pose[i]))
      throw std::invalid_argument("SetPose: parameter " + std::to_string(i) + " is not finite");
    pose[i] = std::clamp(pose[i], bounds_.lower[i], bounds_.upper[i]);
  }
  return pose;
}

std::vector<Primitive> HandObjectMode::Primitives(std::span<const double> params) const {
  std::vector<Primitive> prims(decoder_->num_primitives());
  decoder_->Decode(params, prims);
  return prims;
}

std::vector<double> HandObjectMode::Spreads() const {
  const auto& o = options_;
  std::vector<double> s(num_params(), 0.0);
  for (int i = 0; i < 3; ++i) s[kHandPosition + i] = o.spread_position_mm;
  for (int i = 0; i < 4; ++i) s[kHandQuaternion + i] = o.spread_quaternion;
  for (int i = DigitParam(0); i < kHandParams; ++i) s[i] = o.spread_angle_rad;
  if (object_) {
    for (int i = 0; i < 3; ++i) s[kHandParams + i] = o.spread_object_position_mm;
    for (int i = 3; i < 7; ++i) s[kHandParams + i] = o.spread_object_quaternion;
    for (int i = kHandParams + 7; i < num_params(); ++i) s[i] = o.spread_object_size_mm;
  }
  return s;
}

Roi HandObjectMode::RoiAround(int v, std::span<const double> params) const {
  const Camera& camera = cameras_[v];
  std::vector<Primitive> prims(decoder_->num_primitives());
  decoder_->Decode(params, prims);
  double box[4];
  if (!ProjectedBox(prims, camera, box)) {
    box[0] = box[1] = -0.5;  // the model is behind this camera: look at the whole image
    box[2] = camera.intrinsics.width - 0.5;
    box[3] = camera.intrinsics.height - 0.5;
  }
  return SquareRoiAround(box[0], box[1], box[2], box[3], options_.roi_margin);
}

ViewCues HandObjectMode::ComputeCues(int v, const Image<Rgb8>& colour, const Image<float>* depth_mm,
                                     const Roi& roi) const {
  const Camera& camera = cameras_[v];
  const int w = camera.intrinsics.width, h = camera.intrinsics.height;
  ViewCues cues;
  cues.x0 = std::clamp(static_cast<int>(std::floor(roi.x0 + 0.5)), 0, w - 1);
  cues.y0 = std::clamp(static_cast<int>(std::floor(roi.y0 + 0.5)), 0, h - 1);
  const int x1 = std::clamp(static_cast<int>(std::ceil(roi.x0 + roi.width + 0.5)), cues.x0 + 1, w);
  const int y1 = std::clamp(static_cast<int>(std::ceil(roi.y0 + roi.height + 0.5)), cues.y0 + 1, h);
  const Image<Rgb8> window = Crop(colour, cues.x0, cues.y0, x1 - cues.x0, y1 - cues.y0);
  cues.skin = DetectSkin(skin_model_, window, options_.skin);
  if (options_.cues == HandObjectCues::kDepth) {
    cues.edge_distance_px = Image<float>(window.width(), window.height(), 0.0f);  // edges unused
  } else {
    cues.edge_distance_px = EdgeDistance(DetectEdges(window, options_.edges));
  }
  if (depth_mm) {
    cues.depth_mm = Image<float>(window.width(), window.height());
    for (int y = 0; y < window.height(); ++y) {
      std::copy_n(depth_mm->row(cues.y0 + y) + cues.x0, window.width(), cues.depth_mm.row(y));
    }
  }
  return cues;
}

std::optional<TrackStatus> HandObjectMode::Begin(const MultiFrame& frame, std::int64_t index,
                                                 const std::optional<std::vector<double>>&) {
  if (frame.views.size() != cameras_.size()) {
    throw std::invalid_argument("Track: " + std::to_string(frame.views.size()) + " views for " +
                                std::to_string(cameras_.size()) + " cameras");
  }
  const bool use_depth = options_.cues != HandObjectCues::kColor;
  for (size_t v = 0; v < frame.views.size(); ++v) {
    const Intrinsics& k = cameras_[v].intrinsics;
    const FrameView& view = frame.views[v];
    if (use_depth && view.depth_mm.empty()) {
      throw std::invalid_argument("Track: " + std::string(HandObjectCuesName(options_.cues)) +
                                  " cues need a depth image in every view, view " + std::to_string(v) + " has none");
    }
    if (use_depth && (view.depth_mm.width() != k.width || view.depth_mm.height() != k.height)) {
      throw std::invalid_argument("Track: view " + std::to_string(v) + " depth image does not match its camera");
    }
    if (view.colour.width() != k.width || view.colour.height() != k.height) {
      throw std::invalid_argument("Track: view " + std::to_string(v) + " image is " +
                                  std::to_string(view.colour.width()) + "x" + std::to_string(view.colour.height()) +
                                  ", its camera " + std::to_string(k.width) + "x" + std::to_string(k.height));
    }
  }
  frame_images_ = &frame;
  frame_ = index;
  return std::nullopt;  // whether a hand is in view, the start decides
}

void HandObjectMode::ObserveWindows(const std::vector<Roi>& rois, EdgeSkinObjective* objective,
                                    EdgeSkinObjective* coarse) {
  const std::vector<FrameView>& frame = frame_images_->views;
  const int views = static_cast<int>(cameras_.size());
  const bool use_depth = options_.cues != HandObjectCues::kColor;
  std::vector<Camera> tile_cameras(views);
  std::vector<EdgeSkinObservationTile> tiles(views);
  team_->ParallelFor(views, 1, [&](int begin, int end, int) {
    for (int v = begin; v < end; ++v) {
      const ViewCues cues = ComputeCues(v, frame[v].colour, use_depth ? &frame[v].depth_mm : nullptr, rois[v]);
      Roi local = rois[v];
      local.x0 -= cues.x0;
      local.y0 -= cues.y0;
      tiles[v] = EdgeSkinObservationTile::Sample(cues.skin, cues.edge_distance_px, local, options_.tile, options_.tile);
      if (use_depth) tiles[v].SampleDepth(cues.depth_mm, local);
      tile_cameras[v] = ZoomToRoi(cameras_[v], rois[v], options_.tile, options_.tile);
    }
  });
  if (coarse != nullptr) {
    std::vector<Camera> coarse_cameras;
    std::vector<EdgeSkinObservationTile> coarse_tiles;
    for (int v : coarse_views_) {
      coarse_cameras.push_back(tile_cameras[v]);
      coarse_tiles.push_back(tiles[v]);
    }
    coarse->SetObservations(std::move(coarse_cameras), std::move(coarse_tiles));
  }
  objective->SetObservations(std::move(tile_cameras), std::move(tiles));
}

std::vector<double> HandObjectMode::RunSwarm(EdgeSkinObjective& objective, const Bounds& bounds,
                                             std::span<const double> center, std::span<const double> spread,
                                             int generations, int search, double* score, EdgeSkinObjective* coarse) {
  PsoOptions pso;
  pso.particles = options_.particles;
  pso.generations = generations;
  pso.c1 = options_.c1;
  pso.c2 = options_.c2;
  pso.bound_policy = PsoBoundPolicy::kZeroVelocity;
  pso.randomize_every = 0;
  pso.seed = SearchSeed(options_.seed, frame_, 2 * search + 1);
  if (!center.empty()) {
    Rng rng(SearchSeed(options_.seed, frame_, 2 * search));
    pso.initial_population = PerturbedPopulation(center, spread, options_.particles, bounds, &rng);
  }
  if (coarse != nullptr) pso.coarse = {coarse, std::min(options_.coarse_generations, generations - 1)};
  const OptimizeSummary best = MinimizeParticleSwarm(objective, bounds, pso);
  std::vector<double> params = best.best;
  NormalizeHandQuaternion(std::span<double>(params).first(kHandParams));
  if (static_cast<int>(params.size()) > kHandParams) {
    NormalizeHandQuaternion(std::span<double>(params).subspan(kHandParams));  // an object's: the same layout
  }
  *score = best.best_score;
  return params;
}

std::int64_t HandObjectMode::evaluations() const {
  return objective_->evaluations() + hand_objective_->evaluations() +
         (coarse_objective_ ? coarse_objective_->evaluations() : 0);
}

void HandObjectMode::Finish(TrackResult* result) {
  objective_->EvaluateTerms(result->params, std::span<EdgeSkinTerms>(&result->terms, 1));
  result->objective = result->terms.total;
  result->view_skin.clear();
  for (const EdgeSkinSums& s : objective_->last_sums())
    result->view_skin.push_back(SkinTerm(s, options_.objective.epsilon));
  const bool lost = result->terms.skin / static_cast<double>(cameras_.size()) > options_.lost_skin_term;
  const std::span<const double> params(result->params);
  result->parts.assign(object_ ? 2 : 1, TrackedPart{});
  TrackedPart& hand = result->parts[0];
  hand.side = hand_.side();
  hand.has_pose = true;
  hand.params.assign(params.begin(), params.begin() + kHandParams);
  hand.keypoints_mm = hand_.Keypoints(params.first(kHandParams));
  if (object_) {
    TrackedPart& object = result->parts[1];
    object.kind = PartKind::kObject;
    object.has_pose = true;
    object.params.assign(params.begin() + kHandParams, params.end());
    object.object = ObjectGeometry::FromParams(*object_, params.subspan(kHandParams));
  }
  result->SetStatus(lost ? TrackStatus::kLost : TrackStatus::kTracked);
}

void HandObjectMode::Observe(std::span<const double> pose) {
  std::vector<Roi> rois(cameras_.size());
  for (size_t v = 0; v < cameras_.size(); ++v) rois[v] = RoiAround(static_cast<int>(v), pose);
  ObserveWindows(rois, objective_.get(), coarse_objective_.get());
}

TrackResult HandObjectMode::Search(std::span<const double> pose) {
  TrackResult result;
  result.params = RunSwarm(*objective_, bounds_, pose, Spreads(), options_.generations, kTrackSearch, &result.objective,
                           coarse_objective_.get());
  Finish(&result);
  return result;
}

std::optional<TrackResult> HandObjectMode::Start(std::span<const double> tracked) {
  // Compared with a doubtful fit that is not lost, the start finds the hand again and keeps the
  // tracked object: the object's own search is the start's least reliable step (on real 19 with
  // 4 views a start that searched it anew won on E with the object 36 mm off).
  std::span<const double> held;
  if (object_ && !tracked.empty() && !judged_lost_) held = tracked.subspan(kHandParams);
  try {
    return StartOrThrow(held);
  } catch (const std::runtime_error&) {  // the hand's skin in fewer than two views: no start
    return std::nullopt;
  }
}

LoopVerdict HandObjectMode::Judge(TrackResult* fit) {
  judged_lost_ = fit->lost();
  const double mean_skin = fit->terms.skin / static_cast<double>(cameras_.size());
  return fit->lost() || mean_skin > options_.doubtful_skin_term ? LoopVerdict::kDoubtful : LoopVerdict::kGood;
}

void HandObjectMode::End(TrackingStep<TrackResult>& step, bool, TrackingLoop<TrackResult>&) {
  TrackResult& result = step.fit;
  if (step.started && !result.lost()) result.SetStatus(TrackStatus::kInitialized);
  frame_images_ = nullptr;
}

TrackResult HandObjectMode::Empty(TrackStatus status) const {
  TrackResult result;
  result.parts.assign(object_ ? 2 : 1, TrackedPart{});
  result.parts[0].side = hand_.side();
  if (object_) result.parts[1].kind = PartKind::kObject;
  result.SetStatus(status);
  return result;
}

TrackResult HandObjectMode::StartOrThrow(std::span<const double> object_held) {
  const std::vector<FrameView>& images = frame_images_->views;
  TrackResult result;
  const int views = static_cast<int>(cameras_.size());
  // 1. The hand's skin blob in every view; its centroid's rays meet near the hand.
  SkinDetectorOptions blob = options_.skin;
  blob.blobs = 1;
  std::vector<Roi> rois(views);
  std::vector<bool> seen(views, false);
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  int seen_views = 0;
  for (int v = 0; v < views; ++v) {
    const Image<std::uint8_t> skin = DetectSkin(skin_model_, images[v].colour, blob);
    double sx = 0, sy = 0, n = 0, x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
    for (int y = 0; y < skin.height(); ++y) {
      for (int x = 0; x < skin.width(); ++x) {
        if (!skin(x, y)) continue;
        sx += x, sy += y, n += 1;
        x0 = std::min<double>(x0, x), y0 = std::min<double>(y0, y), x1 = std::max<double>(x1, x),
        y1 = std::max<double>(y1, y);
      }
    }
    if (n < kMinSkinPixels) continue;
    seen[v] = true;
    ++seen_views;
    // The window leaves room for an object held in the hand.
    rois[v] = SquareRoiAround(x0 - 0.5, y0 - 0.5, x1 + 0.5, y1 + 0.5, 0.5);
    const Camera& c = cameras_[v];
    const Eigen::Isometry3d world_from_cam = c.cam_from_world.inverse();
    const Eigen::Vector3d centre = world_from_cam.translation();
    const Eigen::Vector3d ray = (world_from_cam.linear() * c.Unproject(sx / n, sy / n, 1.0)).normalized();
    const Eigen::Matrix3d m = Eigen::Matrix3d::Identity() - ray * ray.transpose();
    a += m;
    b += m * centre;
  }
  if (seen_views < 2) {
    throw std::runtime_error("automatic start: the hand's skin is visible in " + std::to_string(seen_views) +
                             " view(s); at least two are needed");
  }
  const Eigen::Vector3d palm = a.ldlt().solve(b);
  for (int v = 0; v < views; ++v) {
    if (!seen[v]) rois[v] = RoiAround(v, HandModel::OpenPalmPose(palm, hand_.side()));
  }
  ObserveWindows(rois, hand_objective_.get());

  // 2. The hand alone: open hands screened in orientations relative to the first view and to
  // the view most nearly orthogonal to it, the best refined.
  HandTrackerOptions init;
  init.particles = options_.particles;
  init.c1 = options_.c1;
  init.c2 = options_.c2;
  init.seed = options_.seed;
  init.spread_position_mm = options_.spread_position_mm;
  init.spread_quaternion = options_.spread_quaternion;
  init.spread_angle_rad = options_.spread_angle_rad;
  init.init_orientations = 12;
  init.init_refine = 3;
  init.init_generations = options_.generations;
  int side_view = 0;
  double least = 2;
  const Eigen::Vector3d axis0 = cameras_[0].cam_from_world.linear().row(2);
  for (int v = 1; v < views; ++v) {
    const double c = std::abs(axis0.dot(cameras_[v].cam_from_world.linear().row(2)));
    if (c < least) least = c, side_view = v;
  }
  const Bounds hand_bounds = hand_decoder_->ParamBounds();
  std::vector<HandStart> starts;
  const std::vector<double> none(kHandParams, 0.0);
  for (int s = 0; s < (side_view > 0 ? 2 : 1); ++s) {
    const int v = s == 0 ? 0 : side_view;
    const Eigen::Quaterniond frame(cameras_[v].cam_from_world.linear().transpose());
    ScreenHandStarts(*hand_objective_, hand_bounds, init, none, 0, hand_.side(), palm, options_.seed, kScreenSearch + s,
                     0, &starts, frame);
  }
  const bool free_hand[1] = {true};
  const HandStart hand = RefineHandStarts(
      std::move(starts), [this](int) -> BatchObjective& { return *hand_objective_; }, hand_bounds, init, options_.seed,
      kRefineSearch, free_hand);
  std::vector<double> params = hand.params;

  // 3. The object: searched from a uniform population around the palm with the hand held,
  // then everything together from there; or, when it is held, everything from the hand found
  // and the object as it was.
  if (object_ && !object_held.empty()) {
    std::vector<double> joint = params;
    joint.insert(joint.end(), object_held.begin(), object_held.end());
    for (int v = 0; v < views; ++v) rois[v] = RoiAround(v, joint);
    ObserveWindows(rois, objective_.get());
    double score = 0;
    params = RunSwarm(*objective_, bounds_, joint, Spreads(), options_.generations, kJointSearch, &score);
  } else if (object_) {
    Bounds bounds = bounds_;
    FreezeHand(&bounds, 0, params);
    const Eigen::Vector3d centre(params[0], params[1], params[2]);
    for (int i = 0; i < 3; ++i) {
      bounds.lower[kHandParams + i] = centre[i] - kObjectSearchRadiusMm;
      bounds.upper[kHandParams + i] = centre[i] + kObjectSearchRadiusMm;
    }
    for (int i = kHandParams + 7; i < num_params(); ++i)
      bounds.upper[i] = std::min(bounds.upper[i], kObjectSearchMaxSizeMm);
    std::vector<double> joint = params;
    joint.resize(num_params());
    for (int v = 0; v < views; ++v) {
      std::vector<double> probe = joint;
      for (int i = 0; i < 3; ++i) probe[kHandParams + i] = centre[i];
      probe[kHandParams + 3] = 1;
      for (int i = kHandParams + 7; i < num_params(); ++i) probe[i] = kObjectSearchRadiusMm;  // the searched space
      rois[v] = RoiAround(v, probe);
    }
    ObserveWindows(rois, objective_.get());
    double score = 0;
    joint = RunSwarm(*objective_, bounds, {}, {}, 3 * options_.generations, kObjectSearch, &score);
    params = RunSwarm(*objective_, bounds_, joint, Spreads(), options_.generations, kJointSearch, &score);
  }
  // 4. The final observation around the solution, as Track would have it.
  for (int v = 0; v < views; ++v) rois[v] = RoiAround(v, params);
  ObserveWindows(rois, objective_.get());
  result.params = params;
  Finish(&result);
  return result;
}

}  // namespace mbtrack
