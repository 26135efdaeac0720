#include "mbtrack/track/hand_object_mode.h"

#include <gtest/gtest.h>

#include <cmath>

#include "mbtrack/render/tile_renderer.h"

namespace mbtrack {
namespace {

// A camera on a ring around `target` (azimuth about the world's -y "up" axis, elevation above).
Camera RingCamera(const Eigen::Vector3d& target, double azimuth_deg, double elevation_deg, double radius_mm) {
  const double az = azimuth_deg * M_PI / 180, el = elevation_deg * M_PI / 180;
  const Eigen::Vector3d eye =
      target + radius_mm * Eigen::Vector3d(std::sin(az) * std::cos(el), -std::sin(el), -std::cos(az) * std::cos(el));
  const Eigen::Vector3d z = (target - eye).normalized();
  const Eigen::Vector3d x = Eigen::Vector3d(0, 1, 0).cross(z).normalized() * -1.0;
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d r;
  r.row(0) = x;
  r.row(1) = y;
  r.row(2) = z;
  Camera c;
  c.intrinsics = {320, 240, 262.5, 262.5, 159.5, 119.5};
  c.cam_from_world.linear() = r;
  c.cam_from_world.translation() = -r * eye;
  return c;
}

// Colour images of the model: skin-coloured hand, blue object, dark background.
Image<Rgb8> Paint(const CompositeDecoder& decoder, std::span<const double> params, const Camera& camera) {
  std::vector<Primitive> prims(decoder.num_primitives());
  decoder.Decode(params, prims);
  const RenderedImages r = RenderImages(prims, camera);
  Image<Rgb8> rgb(camera.intrinsics.width, camera.intrinsics.height, Rgb8{25, 25, 28});
  for (int y = 0; y < rgb.height(); ++y) {
    for (int x = 0; x < rgb.width(); ++x) {
      const std::uint8_t l = r.labels(x, y);
      if (l == 0) continue;
      rgb(x, y) = (l & kNonSkinLabelBit) ? Rgb8{70, 95, 190} : Rgb8{212, 158, 128};
    }
  }
  return rgb;
}

struct Scene {
  std::vector<Camera> cameras;
  std::vector<double> truth;  // hand + cuboid
};

Scene MakeScene(int views) {
  Scene s;
  auto hand = HandModel::OpenPalmPose({0, 0, 500});
  for (int d = 1; d < kNumDigits; ++d) {
    hand[DigitParam(d) + 1] = 0.5;  // a loose grasp
    hand[DigitParam(d) + 2] = 0.6;
  }
  s.truth.assign(hand.begin(), hand.end());
  // A box in front of the palm (the palm faces -z).
  const Eigen::Isometry3d pose = Eigen::Translation3d(0, -15, 455) * Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ());
  const double size[3] = {50, 70, 40};
  const auto object = ObjectParams(pose, size);
  s.truth.insert(s.truth.end(), object.begin(), object.end());
  const double azimuths[4] = {0, 180, 90, 270};
  for (int v = 0; v < views; ++v) s.cameras.push_back(RingCamera({0, 0, 480}, azimuths[v], 30, 600));
  return s;
}

double MeanKeypointError(const HandModel& model, std::span<const double> a, std::span<const double> b) {
  const auto ka = model.Keypoints(a.first(kHandParams)), kb = model.Keypoints(b.first(kHandParams));
  double sum = 0;
  for (int i = 0; i < kHandKeypoints; ++i) sum += (ka[i] - kb[i]).norm();
  return sum / kHandKeypoints;
}

// A Tracker over the hand-object mode, with the mode's accessors, taking the tests' image lists.
class TestTracker {
 public:
  TestTracker(std::vector<Camera> cameras, HandModel hand, std::optional<ObjectShape> object,
              const HandObjectTrackerOptions& options, SkinModel skin = DefaultSkinModel(), int threads = 0)
      : mode_(new HandObjectMode(std::move(cameras), std::move(hand), object, options, std::move(skin), threads)),
        tracker_(std::unique_ptr<TrackingMode>(mode_)) {}
  const CompositeDecoder& decoder() const { return mode_->decoder(); }
  const HandModel& hand_model() const { return mode_->hand_model(); }
  int num_params() const { return tracker_.num_params(); }
  const std::optional<std::vector<double>>& pose() const { return tracker_.pose(); }
  void SetPose(std::span<const double> params) { tracker_.SetPose(params); }
  TrackResult Track(const std::vector<Image<Rgb8>>& colour, const std::vector<Image<float>>& depth = {}) {
    MultiFrame frame;
    for (size_t v = 0; v < colour.size(); ++v) {
      frame.views.push_back({v < depth.size() ? depth[v] : Image<float>(), colour[v], {}});
    }
    return tracker_.Track(frame);
  }
  // The automatic start: the pose forgotten, the frame tracked.
  TrackResult Initialize(const std::vector<Image<Rgb8>>& colour) {
    tracker_.Reset();
    return Track(colour);
  }

 private:
  HandObjectMode* mode_;  // owned by tracker_
  Tracker tracker_;
};

HandObjectTrackerOptions FastOptions() {
  HandObjectTrackerOptions o;
  o.particles = 32;
  o.generations = 20;
  o.tile = 48;
  return o;
}

TEST(HandObjectMode, TruthScoresBetterThanAnOffsetAndTrackingConverges) {
  const Scene s = MakeScene(4);
  TestTracker tracker(s.cameras, HandModel(), ObjectShape::kCuboid, FastOptions(), DefaultSkinModel(), 2);
  std::vector<Image<Rgb8>> images;
  for (const Camera& c : s.cameras) images.push_back(Paint(tracker.decoder(), s.truth, c));

  std::vector<double> start = s.truth;
  start[0] += 12;  // hand 12 mm off, object 10 mm off and 6 mm too large
  start[2] -= 8;
  start[kHandParams + 1] += 10;
  start[kHandParams + 8] += 6;
  for (int d = 1; d < kNumDigits; ++d) start[DigitParam(d) + 1] -= 0.2;
  tracker.SetPose(start);
  const double start_error = MeanKeypointError(tracker.hand_model(), start, s.truth);
  TrackResult r;
  for (int f = 0; f < 6; ++f) r = tracker.Track(images);
  const double error = MeanKeypointError(tracker.hand_model(), r.params, s.truth);
  EXPECT_LT(error, 0.5 * start_error) << "start " << start_error;
  ASSERT_TRUE(r.parts[1].object.has_value());
  EXPECT_LT((r.parts[1].object->world_from_object.translation() -
             Eigen::Vector3d(s.truth[kHandParams], s.truth[kHandParams + 1], s.truth[kHandParams + 2]))
                .norm(),
            6.0);
  EXPECT_EQ(r.evaluations, 32 * 20 + 1);  // the budget, and the solution scored for its terms
  EXPECT_LT(r.terms.skin, 4 * 0.3);
  ASSERT_EQ(r.view_skin.size(), 4u);  // one per view, summing to the skin term
  double sum = 0;
  for (double v : r.view_skin) {
    EXPECT_GE(v, 0);
    EXPECT_LE(v, 1);
    sum += v;
  }
  EXPECT_DOUBLE_EQ(sum, r.terms.skin);
  EXPECT_NEAR(std::hypot(std::hypot(r.params[3], r.params[4]), std::hypot(r.params[5], r.params[6])), 1.0, 1e-12);
}

// Coarse to fine over the views: the first generations scored on 2 of the 4 cameras still
// converge, and a search spends its budget plus the rescoring batch.
TEST(HandObjectMode, CoarseViewsTrackToo) {
  const Scene s = MakeScene(4);
  HandObjectTrackerOptions o = FastOptions();
  o.coarse_generations = 10;
  o.coarse_views = 2;
  TestTracker tracker(s.cameras, HandModel(), ObjectShape::kCuboid, o, DefaultSkinModel(), 2);
  std::vector<Image<Rgb8>> images;
  for (const Camera& c : s.cameras) images.push_back(Paint(tracker.decoder(), s.truth, c));
  std::vector<double> start = s.truth;
  start[0] += 12;
  start[2] -= 8;
  start[kHandParams + 1] += 10;
  tracker.SetPose(start);
  const double start_error = MeanKeypointError(tracker.hand_model(), start, s.truth);
  TrackResult r;
  for (int f = 0; f < 6; ++f) r = tracker.Track(images);
  EXPECT_LT(MeanKeypointError(tracker.hand_model(), r.params, s.truth), 0.5 * start_error);
  EXPECT_EQ(r.evaluations, 32 * 21 + 1);
  ASSERT_EQ(r.view_skin.size(), 4u);  // the result is scored on every view
  o.coarse_generations = o.generations;
  EXPECT_EQ(o.Validate(), "coarse generations must be in [0, generations)");
}

TEST(HandObjectMode, AutomaticStartFindsHandAndObjectFromOneMultiframe) {
  const Scene s = MakeScene(4);
  TestTracker tracker(s.cameras, HandModel(), ObjectShape::kCuboid, FastOptions(), DefaultSkinModel(), 2);
  std::vector<Image<Rgb8>> images;
  for (const Camera& c : s.cameras) images.push_back(Paint(tracker.decoder(), s.truth, c));
  const TrackResult r = tracker.Initialize(images);
  EXPECT_LT(MeanKeypointError(tracker.hand_model(), r.params, s.truth), 10.0);
  ASSERT_TRUE(r.parts[1].object.has_value());
  const Eigen::Vector3d truth_centre(s.truth[kHandParams], s.truth[kHandParams + 1], s.truth[kHandParams + 2]);
  EXPECT_LT((r.parts[1].object->world_from_object.translation() - truth_centre).norm(), 10.0);
  EXPECT_EQ(tracker.pose(), r.params);
  EXPECT_FALSE(r.lost());
  // Nothing skin-coloured in view: tracking reports the hand lost; a start finds no hand, gives
  // no pose, and the next frame starts again.
  std::vector<Image<Rgb8>> empty(4, Image<Rgb8>(320, 240, Rgb8{25, 25, 28}));
  EXPECT_TRUE(tracker.Track(empty).lost());
  const TrackResult none = tracker.Initialize(empty);
  EXPECT_EQ(none.status, TrackStatus::kNoHand);
  EXPECT_FALSE(none.has_pose());
  ASSERT_EQ(none.parts.size(), 2u);  // the hand and the object, without poses
  EXPECT_EQ(none.parts[1].kind, PartKind::kObject);
  EXPECT_FALSE(tracker.pose().has_value());
  EXPECT_TRUE(tracker.Track(images).started);
}

// A start 200 mm off: the windows miss the hand, the verdict says lost. With reinit_after = 1 the
// automatic start on the same multiframe replaces it; with 0 the fit stays lost; without skin
// in view the failed start leaves the lost fit (no exception).
TEST(HandObjectMode, ALostFitIsReinitialized) {
  const Scene s = MakeScene(4);
  std::vector<double> far = s.truth;
  far[0] += 200;
  far[kHandParams] += 200;
  for (int after : {1, 0}) {
    HandObjectTrackerOptions o = FastOptions();
    o.reinit_after = after;
    TestTracker tracker(s.cameras, HandModel(), ObjectShape::kCuboid, o, DefaultSkinModel(), 2);
    std::vector<Image<Rgb8>> images;
    for (const Camera& c : s.cameras) images.push_back(Paint(tracker.decoder(), s.truth, c));
    tracker.SetPose(far);
    const TrackResult r = tracker.Track(images);
    if (after == 0) {
      EXPECT_TRUE(r.lost());
      EXPECT_FALSE(r.started);
      continue;
    }
    EXPECT_TRUE(r.started);
    EXPECT_FALSE(r.lost());
    EXPECT_LT(MeanKeypointError(tracker.hand_model(), r.params, s.truth), 10.0);
    EXPECT_EQ(tracker.pose(), r.params);
    EXPECT_GT(r.evaluations, 0);
    // The next frame tracks from the new pose.
    const TrackResult next = tracker.Track(images);
    EXPECT_FALSE(next.started);
    EXPECT_FALSE(next.lost());
    std::vector<Image<Rgb8>> empty(4, Image<Rgb8>(320, 240, Rgb8{25, 25, 28}));
    for (int f = 0; f < 3; ++f) {
      const TrackResult gone = tracker.Track(empty);
      EXPECT_TRUE(gone.lost());
      EXPECT_FALSE(gone.started);
    }
  }
}

// A fit above the doubtful level but below the lost one is reported as it is, and compared with
// the automatic start (a start's budget is spent on the frame); at the doubtful level equal to
// the lost one (off) it is not. (A hand turned in place, palm for back, lies there on the shared
// data: scripts/hand_object_verdict.py --flipped.)
TEST(HandObjectMode, ADoubtfulFitIsComparedWithAFreshStart) {
  const Scene s = MakeScene(4);
  for (bool doubt : {true, false}) {
    HandObjectTrackerOptions o = FastOptions();
    o.reinit_after = 1;
    o.doubtful_skin_term = doubt ? 0.01 : o.lost_skin_term;  // 0.01: every fit here is doubtful
    TestTracker tracker(s.cameras, HandModel(), ObjectShape::kCuboid, o, DefaultSkinModel(), 2);
    std::vector<Image<Rgb8>> images;
    for (const Camera& c : s.cameras) images.push_back(Paint(tracker.decoder(), s.truth, c));
    tracker.SetPose(s.truth);
    const TrackResult r = tracker.Track(images);
    EXPECT_FALSE(r.lost()) << "doubt " << doubt;
    EXPECT_LT(MeanKeypointError(tracker.hand_model(), r.params, s.truth), 10.0);
    if (doubt) {
      EXPECT_GT(r.evaluations, 10 * (32 * 20 + 1));  // the search, then a whole start
    } else {
      EXPECT_EQ(r.evaluations, 32 * 20 + 1);
    }
  }
  HandObjectTrackerOptions bad = FastOptions();
  bad.doubtful_skin_term = bad.lost_skin_term + 0.1;
  EXPECT_EQ(bad.Validate(), "doubtful skin term must be in (0, lost skin term]");
}

TEST(HandObjectMode, DepthCuesNeedDepthAndTrack) {
  const Scene s = MakeScene(2);
  HandObjectTrackerOptions o = FastOptions();
  o.cues = HandObjectCues::kBoth;
  TestTracker tracker(s.cameras, HandModel(), ObjectShape::kCuboid, o, DefaultSkinModel(), 2);
  std::vector<Image<Rgb8>> images;
  std::vector<Image<float>> depth;
  for (const Camera& c : s.cameras) {
    images.push_back(Paint(tracker.decoder(), s.truth, c));
    std::vector<Primitive> prims(tracker.decoder().num_primitives());
    tracker.decoder().Decode(s.truth, prims);
    depth.push_back(RenderImages(prims, c).depth_mm);
  }
  std::vector<double> start = s.truth;
  start[0] += 10;
  tracker.SetPose(start);
  EXPECT_THROW(tracker.Track(images), std::invalid_argument);  // no depth images
  TrackResult r;
  for (int f = 0; f < 4; ++f) r = tracker.Track(images, depth);
  EXPECT_LT(MeanKeypointError(tracker.hand_model(), r.params, s.truth), 5.0);
  EXPECT_GT(r.terms.depth, 0.0);
  EXPECT_LT(r.terms.depth, 2 * 10.0);  // two views; resampled silhouettes cost d_M each
  EXPECT_EQ(ParseHandObjectCues("depth"), HandObjectCues::kDepth);
  EXPECT_THROW(ParseHandObjectCues("rgb"), std::invalid_argument);
}

TEST(HandObjectMode, ResultsAreIdenticalForOneAndTwoThreads) {
  const Scene s = MakeScene(2);
  std::vector<double> start = s.truth;
  start[1] += 9;
  std::vector<std::vector<double>> results;
  for (int threads : {1, 2}) {
    TestTracker tracker(s.cameras, HandModel(), ObjectShape::kCuboid, FastOptions(), DefaultSkinModel(), threads);
    std::vector<Image<Rgb8>> images;
    for (const Camera& c : s.cameras) images.push_back(Paint(tracker.decoder(), s.truth, c));
    tracker.SetPose(start);
    tracker.Track(images);
    results.push_back(tracker.Track(images).params);
  }
  EXPECT_EQ(results[0], results[1]);
}

TEST(HandObjectMode, BadInputIsRejectedWithClearErrors) {
  const Scene s = MakeScene(2);
  TestTracker tracker(s.cameras, HandModel(), std::nullopt, FastOptions(), DefaultSkinModel(), 1);
  EXPECT_EQ(tracker.num_params(), kHandParams);
  EXPECT_THROW(tracker.Track({}), std::invalid_argument);         // no views for two cameras
  EXPECT_THROW(tracker.SetPose(s.truth), std::invalid_argument);  // 37 values for a hand-only model
  tracker.SetPose(std::span<const double>(s.truth).first(kHandParams));
  try {
    tracker.Track({Image<Rgb8>(320, 240), Image<Rgb8>(64, 48)});
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("view 1"), std::string::npos) << e.what();
  }
  HandObjectTrackerOptions bad = FastOptions();
  bad.tile = 2;
  EXPECT_THROW(HandObjectMode(s.cameras, HandModel(), std::nullopt, bad), std::invalid_argument);
}

}  // namespace
}  // namespace mbtrack

namespace mbtrack {
namespace {

// Eight cameras on a ring (the shared data's layout, opposite pairs first): two spread views are
// a quarter turn apart (an opposite pair sees mirrored silhouettes), four an eighth.
TEST(HandObjectMode, SpreadViewsAreNearOrthogonal) {
  std::vector<Camera> ring;
  const double azimuths[8] = {0, 180, 90, 270, 45, 225, 135, 315};
  for (double a : azimuths) ring.push_back(RingCamera({0, 0, 480}, a, 0, 600));
  EXPECT_EQ(SpreadViews(ring, 2), (std::vector<int>{0, 2}));
  std::vector<double> chosen;
  for (int v : SpreadViews(ring, 4)) chosen.push_back(std::fmod(azimuths[v], 180.0));
  std::sort(chosen.begin(), chosen.end());
  EXPECT_EQ(chosen, (std::vector<double>{0, 45, 90, 135}));
  std::vector<int> all = SpreadViews(ring, 20);  // at most every camera, each once
  std::sort(all.begin(), all.end());
  EXPECT_EQ(all, (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7}));
  const std::vector<Camera> twins = {ring[0], ring[0], ring[2]};  // two cameras alike
  EXPECT_EQ(SpreadViews(twins, 3), (std::vector<int>{0, 2, 1}));
}

}  // namespace
}  // namespace mbtrack
