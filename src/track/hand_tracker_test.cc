#include "mbtrack/track/hand_tracker.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <numbers>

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

HandFrame RenderFrame(const HandModel& model, const Camera& camera,
                      const std::array<double, kHandParams>& params) {
  HandDecoder decoder(model);
  std::vector<Primitive> prims(kHandPrimitives);
  decoder.Decode(params, prims);
  const Intrinsics& k = camera.intrinsics;
  std::vector<std::uint32_t> keys(k.width * k.height);
  RenderTile(prims, camera, keys);
  HandFrame f{Image<float>(k.width, k.height), Image<std::uint8_t>(k.width, k.height)};
  for (size_t i = 0; i < keys.size(); ++i) {
    f.depth_mm.pixels()[i] = KeyDepth(keys[i]);
    f.skin.pixels()[i] = keys[i] != kBackgroundKey;
  }
  return f;
}

double MeanKeypointError(const HandTrackResult& r, const HandModel& model,
                         const std::array<double, kHandParams>& truth) {
  const auto kp = model.Keypoints(truth);
  double e = 0;
  for (int i = 0; i < kHandKeypoints; ++i) e += (r.keypoints_mm[i] - kp[i]).norm();
  return e / kHandKeypoints;
}

TEST(HandTracker, TracksASyntheticSequenceFromGroundTruth) {
  const HandModel model;
  Camera camera;
  HandTrackerOptions options;
  HandTracker tracker(camera, model, options, 2);
  tracker.SetPose(MotionPose(0));
  double sum = 0;
  int n = 0;
  const auto start = std::chrono::steady_clock::now();
  for (int f = 1; f <= 30; ++f) {
    const auto truth = MotionPose(f);
    const HandTrackResult r = tracker.Track(RenderFrame(model, camera, truth));
    ASSERT_TRUE(r.has_pose);
    EXPECT_EQ(r.status, TrackStatus::kTracked) << "frame " << f << " objective " << r.objective;
    sum += MeanKeypointError(r, model, truth);
    ++n;
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("mean keypoint error %.2f mm over %d frames, %.1f frames/s (incl. rendering)\n",
              sum / n, n, n / secs);
  EXPECT_LT(sum / n, 8.0);
}

}  // namespace
}  // namespace mbtrack
