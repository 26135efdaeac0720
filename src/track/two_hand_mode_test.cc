#include "mbtrack/track/two_hand_mode.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <numbers>

#include "mbtrack/render/tile_renderer.h"

namespace mbtrack {
namespace {

using Params = std::array<double, kTwoHandParams>;
constexpr double kDeg = std::numbers::pi / 180;

// Two hands, palms towards the camera, the right one on the image's left: they approach and
// the right hand slides in front of the left, occluding part of it, fingers flexing.
Params CrossingPose(int frame) {
  const double t = frame / 30.0;
  const double approach = 0.5 - 0.5 * std::cos(std::numbers::pi * std::min(t / 0.8, 1.0));  // 0 -> 1
  Params p{};
  const Eigen::Vector3d left(90 - 50 * approach, 10 * std::sin(2 * t), 600);
  const Eigen::Vector3d right(-90 + 80 * approach, -10 * std::sin(2 * t), 540);
  const auto l = HandModel::OpenPalmPose(left, Side::kLeft);
  const auto r = HandModel::OpenPalmPose(right, Side::kRight);
  std::copy(l.begin(), l.end(), p.begin());
  std::copy(r.begin(), r.end(), p.begin() + kHandParams);
  const double flex = 0.5 + 0.5 * std::sin(3.0 * t);
  for (int h = 0; h < 2; ++h) {
    for (int d = 1; d < kNumDigits; ++d) {
      p[h * kHandParams + DigitParam(d) + 1] = (10 + 30 * flex * (h == 0 ? 1 : 0.5)) * kDeg;
      p[h * kHandParams + DigitParam(d) + 2] = (10 + 35 * flex) * kDeg;
    }
  }
  return p;
}

struct Scene {
  HandModel left{HandSpec::Default(), Side::kLeft};
  HandModel right{HandSpec::Default(), Side::kRight};
  Camera camera;

  CompositeDecoder Decoder() const {
    return CompositeDecoder({std::make_shared<HandDecoder>(left), std::make_shared<HandDecoder>(right)});
  }
  MultiFrame Render(const Params& p) const {
    std::vector<Primitive> prims(2 * kHandPrimitives);
    Decoder().Decode(p, prims);
    RenderedImages img = RenderImages(prims, camera);
    for (std::uint8_t& l : img.labels.pixels()) l = l != 0;  // skin = both silhouettes
    return DepthFrame(std::move(img.depth_mm), std::move(img.labels));
  }
  // Mean keypoint error of one hand, mm.
  double Error(const TrackResult& r, int hand, const Params& truth) const {
    const HandModel& m = hand == 0 ? left : right;
    const auto kp = m.Keypoints(std::span<const double>(truth).subspan(hand * kHandParams, kHandParams));
    double e = 0;
    for (int i = 0; i < kHandKeypoints; ++i) e += (r.parts[hand].keypoints_mm[i] - kp[i]).norm();
    return e / kHandKeypoints;
  }
};

// The two-hand tracker.
Tracker MakeTwoHandTracker(const Camera& camera, HandModel left, HandModel right, const TwoHandTrackerOptions& options,
                           int threads = 0) {
  return Tracker(std::make_unique<TwoHandMode>(camera, std::move(left), std::move(right), options, threads));
}

// A smaller initialization budget keeps the tests that initialize fast (under ASan too).
TwoHandTrackerOptions SmallInitializationOptions() {
  TwoHandTrackerOptions o;
  o.search.init_orientations = 6;
  o.search.init_generations = 30;
  return o;
}

TEST(TwoHandMode, RendersOcclusionBetweenTheHands) {
  // The crossing pose at its end: the nearer right hand hides part of the left one, so the
  // joint rendering shows fewer left-hand pixels than the left hand alone.
  const Scene s;
  const Params p = CrossingPose(40);
  std::vector<Primitive> prims(2 * kHandPrimitives);
  s.Decoder().Decode(p, prims);
  const RenderedImages both = RenderImages(prims, s.camera);
  const RenderedImages left_alone = RenderImages(std::span(prims).first(kHandPrimitives), s.camera);
  int left_visible = 0, left_alone_pixels = 0;
  for (size_t i = 0; i < both.labels.pixels().size(); ++i) {
    left_visible += both.labels.pixels()[i] >= 1 && both.labels.pixels()[i] <= kHandPrimitives;
    left_alone_pixels += left_alone.labels.pixels()[i] != 0;
  }
  EXPECT_GT(left_visible, 200);
  EXPECT_LT(left_visible, 0.8 * left_alone_pixels);
}

TEST(TwoHandMode, TracksCrossingHandsFromGroundTruth) {
  const Scene s;
  Tracker tracker = MakeTwoHandTracker(s.camera, s.left, s.right, TwoHandTrackerOptions{}, 2);
  tracker.SetPose(CrossingPose(0));
  double sum = 0;
  int n = 0;
  const auto start = std::chrono::steady_clock::now();
  for (int f = 1; f <= 24; ++f) {
    const Params truth = CrossingPose(f);
    const TrackResult r = tracker.Track(s.Render(truth));
    ASSERT_EQ(r.status, TrackStatus::kTracked) << "frame " << f << " objective " << r.objective;
    for (int h = 0; h < 2; ++h) {
      ASSERT_TRUE(r.parts[h].has_pose);
      EXPECT_EQ(r.parts[h].side, h == 0 ? Side::kLeft : Side::kRight);
      sum += s.Error(r, h, truth);
      ++n;
    }
    EXPECT_EQ(r.evaluations, 64 * 45);
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("two hands: mean keypoint error %.2f mm, %.1f frames/s (incl. rendering)\n", sum / n, 24 / secs);
  EXPECT_LT(sum / n, 10.0);
}

TEST(TwoHandMode, ReinitializesALostHandWhileTrackingTheOther) {
  const Scene s;
  Tracker tracker = MakeTwoHandTracker(s.camera, s.left, s.right, SmallInitializationOptions(), 2);
  // The right hand's pose is 25 cm off: it explains nothing and must be found again.
  Params start = CrossingPose(0);
  start[kHandParams + 0] += 250;
  tracker.SetPose(start);
  const TrackResult lost = tracker.Track(s.Render(CrossingPose(1)));
  EXPECT_EQ(lost.parts[0].status, TrackStatus::kTracked);
  EXPECT_EQ(lost.parts[1].status, TrackStatus::kLost) << "match " << lost.parts[1].match;
  EXPECT_LT(s.Error(lost, 0, CrossingPose(1)), 12.0);
  const TrackResult found = tracker.Track(s.Render(CrossingPose(2)));
  EXPECT_EQ(found.parts[0].status, TrackStatus::kTracked);
  EXPECT_EQ(found.parts[1].status, TrackStatus::kInitialized);
  double right_error = 0;
  for (int f = 3; f <= 8; ++f) {
    const TrackResult r = tracker.Track(s.Render(CrossingPose(f)));
    right_error = s.Error(r, 1, CrossingPose(f));
  }
  std::printf("right hand after recovery: %.1f mm\n", right_error);
  EXPECT_LT(right_error, 15.0);
}

TEST(TwoHandMode, TracksTheRemainingHandWhileTheOtherIsOutOfView) {
  const Scene s;
  Tracker tracker = MakeTwoHandTracker(s.camera, s.left, s.right, SmallInitializationOptions(), 2);
  tracker.SetPose(CrossingPose(0));
  // The right hand leaves the view: only the left one is rendered.
  const auto only_left = [&](int f) {
    Params p = CrossingPose(f);
    const auto away = ParkedHandPose(Side::kRight);
    std::copy(away.begin(), away.end(), p.begin() + kHandParams);
    return p;
  };
  const TrackResult gone = tracker.Track(s.Render(only_left(1)));
  EXPECT_EQ(gone.parts[1].status, TrackStatus::kLost);
  for (int f = 2; f <= 4; ++f) {
    const TrackResult r = tracker.Track(s.Render(only_left(f)));
    EXPECT_EQ(r.parts[0].status, TrackStatus::kTracked) << "frame " << f;
    EXPECT_EQ(r.parts[1].status, TrackStatus::kNoHand) << "frame " << f;
    EXPECT_FALSE(r.parts[1].has_pose);
    EXPECT_EQ(r.evaluations, 64 * 45);  // no initialization search for a hand that is not there
    EXPECT_LT(s.Error(r, 0, only_left(f)), 10.0);
  }
  // It comes back and is found again.
  const TrackResult back = tracker.Track(s.Render(CrossingPose(5)));
  EXPECT_EQ(back.parts[1].status, TrackStatus::kInitialized);
  double error = 0;
  for (int f = 6; f <= 9; ++f) error = s.Error(tracker.Track(s.Render(CrossingPose(f))), 1, CrossingPose(f));
  EXPECT_LT(error, 15.0);
}

TEST(TwoHandMode, InitializesBothHandsAutomatically) {
  const Scene s;
  Tracker tracker = MakeTwoHandTracker(s.camera, s.left, s.right, SmallInitializationOptions(), 2);
  const TrackResult first = tracker.Track(s.Render(CrossingPose(0)));
  EXPECT_EQ(first.status, TrackStatus::kInitialized);
  double error = 0;
  for (int f = 1; f <= 6; ++f) {
    const TrackResult r = tracker.Track(s.Render(CrossingPose(f)));
    error = 0.5 * (s.Error(r, 0, CrossingPose(f)) + s.Error(r, 1, CrossingPose(f)));
  }
  std::printf("after initialization and 6 frames: %.1f mm\n", error);
  EXPECT_LT(error, 15.0);
}

TEST(TwoHandMode, SameSeedSameResultForAnyThreadCount) {
  const Scene s;
  TwoHandTrackerOptions o;
  o.collision_weight = 0.01;  // the penalty runs on the team too
  std::vector<std::vector<double>> results;
  for (int threads : {1, 2}) {
    Tracker tracker = MakeTwoHandTracker(s.camera, s.left, s.right, o, threads);
    tracker.SetPose(CrossingPose(30));
    const TrackResult r = tracker.Track(s.Render(CrossingPose(31)));
    results.push_back(r.parts[0].params);
    results.push_back(r.parts[1].params);
  }
  EXPECT_EQ(results[0], results[2]);
  EXPECT_EQ(results[1], results[3]);
}

TEST(TwoHandMode, RejectsBadInput) {
  const Scene s;
  EXPECT_THROW(TwoHandMode(s.camera, s.right, s.left, TwoHandTrackerOptions{}), std::invalid_argument);
  TwoHandTrackerOptions bad;
  bad.collision_weight = -1;
  EXPECT_THROW(TwoHandMode(s.camera, s.left, s.right, bad), std::invalid_argument);
  Tracker tracker = MakeTwoHandTracker(s.camera, s.left, s.right, TwoHandTrackerOptions{}, 1);
  EXPECT_THROW(tracker.SetPose(std::vector<double>(27, 0.0)), std::invalid_argument);
  Params nan = CrossingPose(0);
  nan[30] = std::nan("");
  EXPECT_THROW(tracker.SetPose(nan), std::invalid_argument);
  EXPECT_THROW(tracker.Track(DepthFrame(Image<float>(320, 240, 0.0f))), std::invalid_argument);
  const TrackResult empty = tracker.Track(DepthFrame(Image<float>(640, 480, 0.0f)));
  EXPECT_EQ(empty.status, TrackStatus::kNoDepth);
  EXPECT_FALSE(empty.parts[0].has_pose);
}

}  // namespace
}  // namespace mbtrack
