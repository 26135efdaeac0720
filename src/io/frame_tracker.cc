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

class FrameTracker::Hands {
 public:
  virtual ~Hands() = default;
  virtual void SetPose(std::span<const double> params) = 0;
  virtual FrameOutcome Track(int frame_index, const HandFrame& frame) = 0;
  virtual std::vector<LabelInfo> Labels() const = 0;
  virtual std::optional<HandSize> HandSizeEstimate() const { return std::nullopt; }
};

namespace {

// The fields every tracker's result has.
template <typename Result>
FrameOutcome Outcome(const Result& r) {
  FrameOutcome out;
  out.status = r.status;
  out.objective = r.objective;
  out.segmentation_ms = r.segmentation_ms;
  out.search_ms = r.search_ms;
  return out;
}

class OneHand final : public FrameTracker::Hands {
 public:
  OneHand(const Camera& camera, const HandModel& model, const HandTrackerOptions& o, std::shared_ptr<ThreadTeam> team)
      : tracker_(camera, model, o, std::move(team)) {}
  void SetPose(std::span<const double> p) override {
    if (p.size() != kHandParams) throw std::invalid_argument("a one-hand pose has 27 parameters");
    tracker_.SetPose(p);
  }
  std::vector<LabelInfo> Labels() const override { return HandDecoder(tracker_.model()).Labels(); }
  std::optional<HandSize> HandSizeEstimate() const override {
    if (!tracker_.size_estimate()) return std::nullopt;
    return tracker_.size_estimate()->size;
  }
  FrameOutcome Track(int frame_index, const HandFrame& frame) override {
    const HandTrackResult r = tracker_.Track(frame);
    FrameOutcome out = Outcome(r);
    out.has_pose = r.has_pose;
    if (r.has_pose) {  // the model's side may have been chosen by the start (--side auto)
      out.record = MakePoseRecord(frame_index, tracker_.model(), r.params);
      out.record.objective = r.objective;
      HandPoseRecord& hand = out.record.hands[0];
      hand.fit_explained = r.quality.explained();
      hand.fit_confirmed = r.quality.parts[0].precision();
      hand.fit_unexplained_core = r.quality.unexplained_core_fraction();
      out.primitives.resize(kHandPrimitives);
      HandDecoder(tracker_.model()).Decode(r.params, out.primitives);
      out.keypoints.assign(r.keypoints_mm.begin(), r.keypoints_mm.end());
    } else {
      out.record.frame = frame_index;
    }
    out.record.status = TrackStatusName(r.status);
    return out;
  }

 private:
  HandTracker tracker_;
};

class TwoHands final : public FrameTracker::Hands {
 public:
  TwoHands(const Camera& camera, const FrameTrackerOptions& o, std::shared_ptr<ThreadTeam> team)
      : tracker_(camera, HandModel(o.spec, Side::kLeft), HandModel(o.spec, Side::kRight), Options(o), std::move(team)) {
  }
  static TwoHandTrackerOptions Options(const FrameTrackerOptions& o) {
    TwoHandTrackerOptions t;
    t.search = o.tracker;
    t.search.segmentation.max_regions = 2;
    t.collision_weight = o.collision_weight;
    t.view = o.view == "egocentric" ? CameraView::kEgocentric : CameraView::kFacing;
    return t;
  }
  void SetPose(std::span<const double> p) override {
    if (p.size() != kTwoHandParams) throw std::invalid_argument("a two-hand pose has 54 parameters");
    tracker_.SetPose(p);
  }
  std::vector<LabelInfo> Labels() const override { return tracker_.decoder().Labels(); }
  FrameOutcome Track(int frame_index, const HandFrame& frame) override {
    const TwoHandTrackResult r = tracker_.Track(frame);
    FrameOutcome out = Outcome(r);
    std::vector<HandModel> kept;
    std::vector<double> params, both;
    for (int h = 0; h < 2; ++h) {
      const TrackedHand& hand = r.hands[h];
      if (!hand.has_pose) {  // out of view: drawn nowhere
        const auto parked = ParkedHandPose(tracker_.model(h).side());
        both.insert(both.end(), parked.begin(), parked.end());
        continue;
      }
      out.has_pose = true;
      both.insert(both.end(), hand.params.begin(), hand.params.end());
      out.keypoints.insert(out.keypoints.end(), hand.keypoints_mm.begin(), hand.keypoints_mm.end());
      kept.push_back(tracker_.model(h));
      params.insert(params.end(), hand.params.begin(), hand.params.end());
    }
    if (out.has_pose) {  // the overlay colours each hand with the joint model's labels
      out.primitives.resize(2 * kHandPrimitives);
      tracker_.decoder().Decode(both, out.primitives);
      out.record = MakePoseRecord(frame_index, kept, params);
      out.record.objective = r.objective;
      // Every hand with a pose is written with its own status (a lost one for inspection: the
      // evaluation does not count it).
      for (HandPoseRecord& rec : out.record.hands) {
        const int h = rec.side == Side::kLeft ? 0 : 1;
        rec.status = TrackStatusName(r.hands[h].status);
        rec.fit_explained = r.quality.explained();
        rec.fit_confirmed = r.quality.parts[h].precision();
        rec.fit_unexplained_core = r.quality.unexplained_core_fraction();
      }
    }
    out.record.frame = frame_index;
    out.record.status = TrackStatusName(r.status);
    return out;
  }

 private:
  TwoHandTracker tracker_;
};

std::unique_ptr<FrameTracker::Hands> MakeHands(const Camera& camera, const FrameTrackerOptions& o,
                                               std::shared_ptr<ThreadTeam> team) {
  if (auto msg = o.Validate(); !msg.empty()) throw std::invalid_argument(msg);
  if (!team) team = std::make_shared<ThreadTeam>(o.threads);
  if (o.hands == 2) return std::make_unique<TwoHands>(camera, o, std::move(team));
  // --side auto: start from a right hand, and let the start decide.
  HandTrackerOptions one_hand = o.tracker;
  one_hand.side_auto = o.side == "auto";
  const Side side = one_hand.side_auto ? Side::kRight : ParseSideName(o.side, "--side");
  return std::make_unique<OneHand>(camera, HandModel(o.spec, side), one_hand, std::move(team));
}

}  // namespace

FrameTracker::FrameTracker(const Camera& camera, const FrameTrackerOptions& options, std::shared_ptr<ThreadTeam> team)
    : options_(options), hands_(MakeHands(camera, options, std::move(team))) {}

FrameTracker::~FrameTracker() = default;
FrameTracker::FrameTracker(FrameTracker&&) noexcept = default;
FrameTracker& FrameTracker::operator=(FrameTracker&&) noexcept = default;

void FrameTracker::SetPose(std::span<const double> params) { hands_->SetPose(params); }

std::vector<LabelInfo> FrameTracker::Labels() const { return hands_->Labels(); }

std::optional<HandSize> FrameTracker::HandSizeEstimate() const { return hands_->HandSizeEstimate(); }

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
  FrameOutcome out = hands_->Track(frame_index, HandFrame{std::move(depth_mm), std::move(skin)});
  out.skin_ms = skin_ms;
  return out;
}

}  // namespace mbtrack
