#include "mbtrack/io/frame_tracker.h"

#include <chrono>
#include <stdexcept>
#include <utility>

namespace mbtrack {

HandTrackerOptions DefaultTrackerOptions(int hands) {
  return hands == 2 ? TwoHandTrackerOptions{}.search : HandTrackerOptions{};
}

std::string FrameTrackerOptions::Validate() const {
  if (hands != 1 && hands != 2) return "--hands must be 1 or 2";
  if (auto msg = tracker.Validate(); !msg.empty()) return msg;
  if (!(collision_weight >= 0)) return "--collision-weight must be >= 0";
  if (side != "right" && side != "left" && side != "auto") {
    return "--side must be right, left or auto, got \"" + side + "\"";
  }
  if (view != "facing" && view != "egocentric") {
    return "--view must be facing or egocentric, got \"" + view + "\"";
  }
  if (auto msg = skin.Validate(); !msg.empty()) return msg;
  return {};
}

namespace {

std::unique_ptr<Tracker> MakeTracker(const Camera& camera, const FrameTrackerOptions& o,
                                     std::shared_ptr<ThreadTeam> team) {
  if (auto msg = o.Validate(); !msg.empty()) throw std::invalid_argument(msg);
  if (!team) team = std::make_shared<ThreadTeam>(o.threads);
  if (o.hands == 2) {
    TwoHandTrackerOptions t;
    t.search = o.tracker;
    t.search.segmentation.max_regions = 2;
    t.collision_weight = o.collision_weight;
    t.view = o.view == "egocentric" ? CameraView::kEgocentric : CameraView::kFacing;
    return std::make_unique<Tracker>(std::make_unique<TwoHandMode>(
        camera, HandModel(o.spec, Side::kLeft), HandModel(o.spec, Side::kRight), t, std::move(team)));
  }
  // --side auto: start from a right hand, and let the start decide.
  HandTrackerOptions one_hand = o.tracker;
  one_hand.side_auto = o.side == "auto";
  const Side side = one_hand.side_auto ? Side::kRight : ParseSideName(o.side, "--side");
  return std::make_unique<Tracker>(
      std::make_unique<HandMode>(camera, HandModel(o.spec, side), one_hand, std::move(team)));
}

}  // namespace

FrameTracker::FrameTracker(const Camera& camera, const FrameTrackerOptions& options, std::shared_ptr<ThreadTeam> team)
    : options_(options), tracker_(MakeTracker(camera, options, std::move(team))) {}

FrameTracker::~FrameTracker() = default;
FrameTracker::FrameTracker(FrameTracker&&) noexcept = default;
FrameTracker& FrameTracker::operator=(FrameTracker&&) noexcept = default;

void FrameTracker::SetPose(std::span<const double> params) { tracker_->SetPose(params); }

std::vector<LabelInfo> FrameTracker::Labels() const { return tracker_->Labels(); }

std::optional<HandSize> FrameTracker::HandSizeEstimate() const {
  const auto* one = dynamic_cast<const HandMode*>(&tracker_->mode());
  if (one == nullptr || !one->size_estimate()) return std::nullopt;
  return one->size_estimate()->size;
}

TimedSkinMap FrameSkinMap(const FrameTrackerOptions& options, const Image<Rgb8>& rgb, int width, int height) {
  // Colour gives the skin map o_s; without it (or with depth_only) depth alone segments.
  if (rgb.empty() || options.depth_only) return {};
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  if (rgb.width() != width || rgb.height() != height) {
    throw std::invalid_argument("the colour image is " + std::to_string(rgb.width()) + "x" +
                                std::to_string(rgb.height()) + ", the depth image " + std::to_string(width) + "x" +
                                std::to_string(height));
  }
  // The raw mask: the segmentation chooses the hands among the blobs and dilates.
  SkinDetectorOptions raw = options.skin;
  raw.keep_largest_blob = false;
  raw.dilation_radius_px = 0;
  TimedSkinMap skin{DetectSkin(options.skin_model, rgb, raw)};
  skin.ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  return skin;
}

FrameOutcome FrameTracker::Track(int frame_index, Image<float> depth_mm, const Image<Rgb8>& rgb) {
  TimedSkinMap skin = FrameSkinMap(options_, rgb, depth_mm.width(), depth_mm.height());
  return Track(frame_index, std::move(depth_mm), std::move(skin.mask), skin.ms);
}

FrameOutcome FrameTracker::Track(int frame_index, Image<float> depth_mm, Image<std::uint8_t> skin, double skin_ms) {
  if (!skin.empty() && (skin.width() != depth_mm.width() || skin.height() != depth_mm.height())) {
    throw std::invalid_argument("the skin map is " + std::to_string(skin.width()) + "x" +
                                std::to_string(skin.height()) + ", the depth image " +
                                std::to_string(depth_mm.width()) + "x" + std::to_string(depth_mm.height()));
  }
  const TrackResult r = tracker_->Track(DepthFrame(std::move(depth_mm), std::move(skin)));
  FrameOutcome out;
  out.record = TrackRecord(r, frame_index);
  out.status = r.status;
  out.has_pose = r.has_pose();
  out.objective = r.objective;
  out.segmentation_ms = r.observe_ms;
  out.search_ms = r.search_ms;
  if (out.has_pose) {  // the overlay draws every hand with a pose, in the model's colours
    out.primitives = tracker_->Primitives(r.params);
    for (const TrackedPart& part : r.parts) {
      if (part.has_pose) out.keypoints.insert(out.keypoints.end(), part.keypoints_mm.begin(), part.keypoints_mm.end());
    }
  }
  out.skin_ms = skin_ms;
  return out;
}

}  // namespace mbtrack
