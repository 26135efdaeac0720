#include "mbtrack/track/hand_mode.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <numbers>

#include "mbtrack/observe/hand_segmentation.h"
#include "mbtrack/render/tile_renderer.h"

namespace mbtrack {
namespace {

constexpr double kDeg = std::numbers::pi / 180;

// A smooth synthetic motion: the palm turns and translates while the fingers flex and extend.
std::array<double, kHandParams> MotionPose(int frame) {
  const double t = frame / 30.0;
  auto p = HandModel::OpenPalmPose({40 * std::sin(t), 20 * std::cos(1.3 * t), 500 + 30 * std::sin(0.7 * t)});
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.4 * std::sin(0.9 * t), Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(0.25 * std::sin(1.1 * t), Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitX()));
  p[3] = q.w();
  p[4] = q.x();
  p[5] = q.y();
  p[6] = q.z();
  const double flex = 0.5 + 0.5 * std::sin(2.0 * t);
  for (int d = 1; d < kNumDigits; ++d) {
    p[DigitParam(d) + 1] = (10 + 50 * flex) * kDeg;
    p[DigitParam(d) + 2] = (10 + 60 * flex) * kDeg;
    p[DigitParam(d) + 3] = (5 + 40 * flex) * kDeg;
  }
  p[DigitParam(0) + 1] = (5 + 20 * flex) * kDeg;
  p[DigitParam(0) + 2] = (10 + 30 * flex) * kDeg;
  return p;
}

MultiFrame RenderFrame(const HandModel& model, const Camera& camera, const std::array<double, kHandParams>& params) {
  std::vector<Primitive> prims(kHandPrimitives);
  HandDecoder(model).Decode(params, prims);
  RenderedImages img = RenderImages(prims, camera);
  return DepthFrame(std::move(img.depth_mm), std::move(img.labels));  // skin = the hand's silhouette
}

// The one-hand tracker.
Tracker MakeHandTracker(const Camera& camera, HandModel model, const HandTrackerOptions& options, int threads = 0) {
  return Tracker(std::make_unique<HandMode>(camera, std::move(model), options, threads));
}

double MeanKeypointError(const TrackResult& r, const HandModel& model, const std::array<double, kHandParams>& truth) {
  const auto kp = model.Keypoints(truth);
  double e = 0;
  for (int i = 0; i < kHandKeypoints; ++i) e += (r.parts[0].keypoints_mm[i] - kp[i]).norm();
  return e / kHandKeypoints;
}

TEST(HandMode, TracksASyntheticSequenceFromGroundTruth) {
  const HandModel model;
  Camera camera;
  HandTrackerOptions options;
  Tracker tracker = MakeHandTracker(camera, model, options, 2);
  tracker.SetPose(MotionPose(0));
  double sum = 0;
  int n = 0;
  const auto start = std::chrono::steady_clock::now();
  for (int f = 1; f <= 30; ++f) {
    const auto truth = MotionPose(f);
    const TrackResult r = tracker.Track(RenderFrame(model, camera, truth));
    ASSERT_TRUE(r.has_pose());
    EXPECT_EQ(r.status, TrackStatus::kTracked) << "frame " << f << " objective " << r.objective;
    sum += MeanKeypointError(r, model, truth);
    ++n;
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("mean keypoint error %.2f mm over %d frames, %.1f frames/s (incl. rendering)\n", sum / n, n, n / secs);
  EXPECT_LT(sum / n, 8.0);
}

// Coarse to fine: the first generations on a 32-pixel tile still track the motion, and every
// search spends the coarse generations plus one rescoring batch on it.
TEST(HandMode, CoarseToFineTracksASyntheticSequence) {
  const HandModel model;
  Camera camera;
  HandTrackerOptions options;
  options.coarse_generations = 10;
  Tracker tracker = MakeHandTracker(camera, model, options, 2);
  tracker.SetPose(MotionPose(0));
  double sum = 0;
  const int frames = 20;
  for (int f = 1; f <= frames; ++f) {
    const auto truth = MotionPose(f);
    const TrackResult r = tracker.Track(RenderFrame(model, camera, truth));
    ASSERT_TRUE(r.has_pose());
    EXPECT_EQ(r.status, TrackStatus::kTracked) << "frame " << f;
    EXPECT_EQ(r.evaluations, options.particles * (options.generations + 1)) << "frame " << f;
    sum += MeanKeypointError(r, model, truth);
  }
  EXPECT_LT(sum / frames, 8.0);
}

// A wrong start (the hand turned 180 degrees about the viewing axis, at the right place: the
// fingers where the wrist is) is doubted by the verdict, compared with a fresh start within
// `reinit_after` frames and replaced; the frames before are reported lost, not tracked.
TEST(HandMode, RecoversFromAWrongFit) {
  const HandModel model;
  Camera camera;
  HandTrackerOptions options;
  Tracker tracker = MakeHandTracker(camera, model, options, 2);
  auto wrong = MotionPose(0);
  const Eigen::Quaterniond q0(wrong[3], wrong[4], wrong[5], wrong[6]);
  const Eigen::Quaterniond turned = Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitZ()) * q0;
  wrong[3] = turned.w();
  wrong[4] = turned.x();
  wrong[5] = turned.y();
  wrong[6] = turned.z();
  tracker.SetPose(wrong);
  int recovered_at = -1;
  double error = 0;
  for (int f = 1; f <= 12; ++f) {
    const auto truth = MotionPose(f);
    const TrackResult r = tracker.Track(RenderFrame(model, camera, truth));
    ASSERT_TRUE(r.has_pose());
    error = MeanKeypointError(r, model, truth);
    if (recovered_at < 0 && r.status == TrackStatus::kInitialized) recovered_at = f;
    if (recovered_at < 0) {
      EXPECT_EQ(r.status, TrackStatus::kLost)
          << "frame " << f << ": a wrong fit reported as tracked, " << error << " mm";
    }
  }
  std::printf("re-initialized at frame %d, final error %.1f mm\n", recovered_at, error);
  ASSERT_GT(recovered_at, 0);
  EXPECT_LE(recovered_at, options.reinit_after);
  EXPECT_LT(error, 10.0);
}

// --side auto: a left hand tracked with a tracker built for a right one.
TEST(HandMode, UnknownSideIsDecidedByTheStart) {
  const HandModel left(HandSpec::Default(), Side::kLeft);
  Camera camera;
  HandTrackerOptions options;
  options.side_auto = true;
  Tracker tracker = MakeHandTracker(camera, HandModel(), options, 2);
  double error = 0;
  for (int f = 0; f < 6; ++f) {
    const auto truth = MotionPose(f);
    const TrackResult r = tracker.Track(RenderFrame(left, camera, truth));
    ASSERT_TRUE(r.has_pose());
    EXPECT_EQ(r.parts[0].side, Side::kLeft) << "frame " << f;
    error = MeanKeypointError(r, left, truth);
  }
  EXPECT_EQ(tracker.mode_as<HandMode>().model().side(), Side::kLeft);
  EXPECT_LT(error, 10.0);
}

}  // namespace
}  // namespace mbtrack

namespace mbtrack {
namespace {

// A hand 6% larger than the model with a 20% wider palm: calibrate_size finds its size from the
// first verified frames, and the keypoints after it are closer to the truth than without it.
TEST(HandMode, CalibratesTheHandsSize) {
  const HandSize truth_size{1.04, 1.2, 1.0};
  const HandModel truth_model(ResizeHandSpec(HandSpec::Default(), truth_size));
  Camera camera;
  double errors[2] = {0, 0};
  for (int calibrate = 0; calibrate < 2; ++calibrate) {
    HandTrackerOptions options;
    options.calibrate_size = calibrate == 1;
    options.size_calibration.frames = 4;
    options.size_calibration.spacing = 2;
    Tracker tracker = MakeHandTracker(camera, HandModel(), options, 2);
    tracker.SetPose(MotionPose(0));
    int calibrated_at = -1;
    for (int f = 1; f <= 20; ++f) {
      const auto truth = MotionPose(f);
      const TrackResult r = tracker.Track(RenderFrame(truth_model, camera, truth));
      ASSERT_TRUE(r.has_pose());
      if (r.size_calibrated) calibrated_at = f;
      if (f > 12) errors[calibrate] += MeanKeypointError(r, truth_model, truth) / 8;
    }
    if (!options.calibrate_size) {
      EXPECT_FALSE(tracker.mode_as<HandMode>().size_estimate());
      continue;
    }
    ASSERT_TRUE(tracker.mode_as<HandMode>().size_estimate());
    const HandSizeEstimate& e = *tracker.mode_as<HandMode>().size_estimate();
    std::printf("estimated size %.2f %.2f %.2f at frame %d (E %.2f -> %.2f)\n", e.size.scale, e.size.palm_width,
                e.size.finger_length, calibrated_at, e.start_objective, e.objective);
    EXPECT_LE(calibrated_at, 12);  // verified frames, every other one
    EXPECT_NEAR(e.size.scale, truth_size.scale, 0.041);
    EXPECT_NEAR(e.size.palm_width, truth_size.palm_width, 0.11);
    EXPECT_NEAR(e.size.finger_length, truth_size.finger_length, 0.041);
    EXPECT_LT(e.objective, e.start_objective);
    EXPECT_NEAR(tracker.mode_as<HandMode>().model().scaled_spec().palm.half_width_mm,
                HandSpec::Default().palm.half_width_mm * e.size.scale * e.size.palm_width, 1e-9);
  }
  std::printf("keypoint error, frames 13-20: %.2f mm without calibration, %.2f mm with\n", errors[0], errors[1]);
  EXPECT_LT(errors[1], errors[0]);
}

TEST(HandMode, InitializesAutomaticallyThenTracks) {
  const HandModel model;
  Camera camera;
  Tracker tracker = MakeHandTracker(camera, model, HandTrackerOptions{}, 2);
  double last_error = 0;
  for (int f = 0; f < 10; ++f) {
    const auto truth = MotionPose(f);
    const TrackResult r = tracker.Track(RenderFrame(model, camera, truth));
    ASSERT_TRUE(r.has_pose());
    last_error = MeanKeypointError(r, model, truth);
    if (f == 0) {
      EXPECT_EQ(r.status, TrackStatus::kInitialized);
      std::printf("after initialization: %.1f mm, objective %.2f\n", last_error, r.objective);
    }
  }
  std::printf("after 10 frames: %.1f mm\n", last_error);
  EXPECT_LT(last_error, 15.0);
}

TEST(HandMode, ReportsEmptyFramesAndResumes) {
  const HandModel model;
  Camera camera;
  Tracker tracker = MakeHandTracker(camera, model, HandTrackerOptions{}, 1);
  tracker.SetPose(MotionPose(0));
  const MultiFrame empty = DepthFrame(Image<float>(640, 480, 0.0f));
  EXPECT_EQ(tracker.Track(empty).status, TrackStatus::kNoDepth);
  MultiFrame wall = DepthFrame(Image<float>(640, 480, 0.0f), Image<std::uint8_t>(640, 480, 0));
  wall.views[0].depth_mm(10, 10) = 1500;  // depth, but no skin anywhere
  EXPECT_EQ(tracker.Track(wall).status, TrackStatus::kNoHand);
  // The hand comes back: the tracker initializes again.
  const TrackResult r = tracker.Track(RenderFrame(model, camera, MotionPose(1)));
  EXPECT_EQ(r.status, TrackStatus::kInitialized);
  const MultiFrame wrong = DepthFrame(Image<float>(320, 240, 0.0f));
  EXPECT_THROW(tracker.Track(wrong), std::invalid_argument);
}

TEST(HandMode, SameSeedSameResultForAnyThreadCount) {
  const HandModel model;
  Camera camera;
  std::vector<std::vector<double>> results;
  for (int threads : {1, 2}) {
    Tracker tracker = MakeHandTracker(camera, model, HandTrackerOptions{}, threads);
    tracker.SetPose(MotionPose(0));
    results.push_back(tracker.Track(RenderFrame(model, camera, MotionPose(1))).params);
  }
  EXPECT_EQ(results[0], results[1]);
}

TEST(HandMode, RejectsInvalidOptions) {
  HandTrackerOptions o;
  o.particles = 0;
  EXPECT_THROW(HandMode(Camera{}, HandModel{}, o), std::invalid_argument);
  o = {};
  o.tile = 1000;
  EXPECT_FALSE(o.Validate().empty());
  o = {};
  o.objective.lambda = -1;
  EXPECT_FALSE(o.Validate().empty());
  o = {};
  o.coarse_generations = o.generations;
  EXPECT_EQ(o.Validate(), "coarse_generations must be in [0, generations)");
  o = {};
  o.coarse_tile = 96;
  EXPECT_EQ(o.Validate(), "coarse_tile must be in [16, tile]");
}

}  // namespace
}  // namespace mbtrack

namespace mbtrack {
namespace {

// The observation resampled into a tile must line up with what the tile camera renders: the
// tracker compares the two pixel by pixel.
TEST(HandMode, ResampledObservationLinesUpWithTheTileCamera) {
  const HandModel model;
  Camera camera;
  const auto pose = MotionPose(3);
  const MultiFrame full = RenderFrame(model, camera, pose);
  // A 1:1 ROI whose tile pixel centres fall on image pixel centres (x0 = k - 0.5: tile pixel i is
  // image pixel k + i): resampling must reproduce the tile rendering exactly.
  std::vector<Primitive> prims(kHandPrimitives);
  HandDecoder(model).Decode(pose, prims);
  double box[4];
  ASSERT_TRUE(ProjectedBox(prims, camera, box));
  const Roi roi{std::round(0.5 * (box[0] + box[2])) - 30.5, std::round(0.5 * (box[1] + box[3])) - 30.5, 60, 60};
  const Camera tile_camera = ZoomToRoi(camera, roi, 60, 60);
  const MultiFrame tile = RenderFrame(model, tile_camera, pose);
  const Image<float> resampled = ResampleNearest(full.views[0].depth_mm, roi, 60, 60);
  int differ = 0, hand = 0;
  for (int i = 0; i < 60 * 60; ++i) {
    const float a = resampled.pixels()[i], b = tile.views[0].depth_mm.pixels()[i];
    hand += b > 0;
    differ += std::abs(a - b) > 0.01f;
  }
  ASSERT_GT(hand, 500);
  EXPECT_LE(differ, 2);
}

}  // namespace
}  // namespace mbtrack
