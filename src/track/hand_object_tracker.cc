#include "mbtrack/track/hand_object_tracker.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "mbtrack/core/random.h"
#include "mbtrack/optimize/particle_swarm.h"
#include "mbtrack/optimize/population.h"
#include "mbtrack/render/tile_renderer.h"
#include "mbtrack/track/hand_search.h"

namespace mbtrack {
namespace {

using Clock = std::chrono::steady_clock;
double MsSince(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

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
    case HandObjectCues::kColor: return "color";
    case HandObjectCues::kDepth: return "depth";
    case HandObjectCues::kBoth: return "both";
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

HandObjectTracker::HandObjectTracker(std::vector<Camera> cameras, HandModel hand, std::optional<ObjectShape> object,
                                     const HandObjectTrackerOptions& options, SkinModel skin_model, int num_threads)
    : cameras_(std::move(cameras)),
      hand_(std::move(hand)),
      object_(object),
      options_(options),
      skin_model_(std::move(skin_model)),
      team_(num_threads),
      penetration_(hand_) {
  if (auto m = options_.Validate(); !m.empty()) throw std::invalid_argument(m);
  if (cameras_.empty()) throw std::invalid_argument("hand-object tracking needs at least one camera");
  for (size_t v = 0; v < cameras_.size(); ++v) {
    if (auto m = cameras_[v].Validate(); !m.empty()) {
      throw std::invalid_argument("camera " + std::to_string(v) + ": " + m);
    }
  }
  decoder_ = MakeDecoder(hand_, object_, options_);
  bounds_ = decoder_->ParamBounds();
  EdgeSkinObjective::Penalty penalty = [this](std::span<const double> params) {
    HandKinematics k;
    hand_.Compute(params.first(kHandParams), &k);
    double w = penetration_.SelfMm(k);
    if (object_) {
      w = std::max(w, penetration_.ObjectMm(k, ObjectGeometry::FromParams(*object_, params.subspan(kHandParams))));
    }
    return w;
  };
  EdgeSkinObjectiveOptions objective = options_.objective;
  if (options_.cues == HandObjectCues::kDepth) objective.lambda = 0;
  objective_ = std::make_unique<EdgeSkinObjective>(decoder_, &team_, objective, std::move(penalty));
}

void HandObjectTracker::SetPose(std::span<const double> params) {
  if (static_cast<int>(params.size()) != num_params()) {
    throw std::invalid_argument("SetPose: " + std::to_string(params.size()) + " parameters, the model has " +
                                std::to_string(num_params()));
  }
  pose_.assign(params.begin(), params.end());
  for (int i = 0; i < num_params(); ++i) {
    if (!std::isfinite(pose_[i])) throw std::invalid_argument("SetPose: parameter " + std::to_string(i) + " is not finite");
    pose_[i] = std::clamp(pose_[i], bounds_.lower[i], bounds_.upper[i]);
  }
}

std::vector<double> HandObjectTracker::Spreads() const {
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

ViewCues HandObjectTracker::ComputeCues(int v, const Image<Rgb8>& colour, const Image<float>* depth_mm,
                                        std::span<const double> params, Roi* roi) const {
  const Camera& camera = cameras_[v];
  const int w = camera.intrinsics.width, h = camera.intrinsics.height;
  std::vector<Primitive> prims(decoder_->num_primitives());
  decoder_->Decode(params, prims);
  double box[4];
  if (!ProjectedBox(prims, camera, box)) {
    box[0] = box[1] = -0.5;  // the model is behind this camera: look at the whole image
    box[2] = w - 0.5;
    box[3] = h - 0.5;
  }
  *roi = SquareRoiAround(box[0], box[1], box[2], box[3], options_.roi_margin);
  ViewCues cues;
  cues.x0 = std::clamp(static_cast<int>(std::floor(roi->x0 + 0.5)), 0, w - 1);
  cues.y0 = std::clamp(static_cast<int>(std::floor(roi->y0 + 0.5)), 0, h - 1);
  const int x1 = std::clamp(static_cast<int>(std::ceil(roi->x0 + roi->width + 0.5)), cues.x0 + 1, w);
  const int y1 = std::clamp(static_cast<int>(std::ceil(roi->y0 + roi->height + 0.5)), cues.y0 + 1, h);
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

HandObjectTrackResult HandObjectTracker::Track(const std::vector<Image<Rgb8>>& colour,
                                               const std::vector<Image<float>>& depth_mm) {
  if (pose_.empty()) throw std::logic_error("HandObjectTracker: SetPose before Track");
  if (colour.size() != cameras_.size()) {
    throw std::invalid_argument("Track: " + std::to_string(colour.size()) + " images for " +
                                std::to_string(cameras_.size()) + " cameras");
  }
  const bool use_depth = options_.cues != HandObjectCues::kColor;
  if (use_depth && depth_mm.size() != cameras_.size()) {
    throw std::invalid_argument("Track: " + std::string(HandObjectCuesName(options_.cues)) + " cues need one depth image per camera, got " +
                                std::to_string(depth_mm.size()));
  }
  for (size_t v = 0; v < colour.size(); ++v) {
    const Intrinsics& k = cameras_[v].intrinsics;
    if (use_depth && (depth_mm[v].width() != k.width || depth_mm[v].height() != k.height)) {
      throw std::invalid_argument("Track: view " + std::to_string(v) + " depth image does not match its camera");
    }
    if (colour[v].width() != k.width || colour[v].height() != k.height) {
      throw std::invalid_argument("Track: view " + std::to_string(v) + " image is " + std::to_string(colour[v].width()) +
                                  "x" + std::to_string(colour[v].height()) + ", its camera " +
                                  std::to_string(k.width) + "x" + std::to_string(k.height));
    }
  }
  HandObjectTrackResult result;
  auto t0 = Clock::now();
  const int views = static_cast<int>(cameras_.size());
  std::vector<Camera> tile_cameras(views);
  std::vector<EdgeSkinObservationTile> tiles(views);
  team_.ParallelFor(views, 1, [&](int begin, int end, int) {
    for (int v = begin; v < end; ++v) {
      Roi roi;
      const ViewCues cues = ComputeCues(v, colour[v], use_depth ? &depth_mm[v] : nullptr, pose_, &roi);
      Roi local = roi;
      local.x0 -= cues.x0;
      local.y0 -= cues.y0;
      tiles[v] = EdgeSkinObservationTile::Sample(cues.skin, cues.edge_distance_px, local, options_.tile, options_.tile);
      if (use_depth) tiles[v].SampleDepth(cues.depth_mm, local);
      tile_cameras[v] = ZoomToRoi(cameras_[v], roi, options_.tile, options_.tile);
    }
  });
  objective_->SetObservations(std::move(tile_cameras), std::move(tiles));
  result.cues_ms = MsSince(t0);

  t0 = Clock::now();
  Rng rng(SearchSeed(options_.seed, frame_, 0));
  PsoOptions pso;
  pso.particles = options_.particles;
  pso.generations = options_.generations;
  pso.c1 = options_.c1;
  pso.c2 = options_.c2;
  pso.bound_policy = PsoBoundPolicy::kZeroVelocity;
  pso.randomize_every = 0;
  pso.seed = SearchSeed(options_.seed, frame_, 1);
  pso.initial_population = PerturbedPopulation(pose_, Spreads(), options_.particles, bounds_, &rng);
  const std::int64_t before = objective_->evaluations();
  const OptimizeSummary best = MinimizeParticleSwarm(*objective_, bounds_, pso);
  result.evaluations = objective_->evaluations() - before;
  result.params = best.best;
  NormalizeHandQuaternion(std::span<double>(result.params).first(kHandParams));
  if (object_) NormalizeHandQuaternion(std::span<double>(result.params).subspan(kHandParams));  // same layout
  objective_->EvaluateTerms(result.params, std::span<EdgeSkinTerms>(&result.terms, 1));
  result.search_ms = MsSince(t0);

  result.keypoints_mm = hand_.Keypoints(std::span<const double>(result.params).first(kHandParams));
  if (object_) result.object = ObjectGeometry::FromParams(*object_, std::span<const double>(result.params).subspan(kHandParams));
  pose_ = result.params;
  ++frame_;
  return result;
}

}  // namespace mbtrack
