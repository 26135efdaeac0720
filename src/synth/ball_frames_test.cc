#include "mbtrack/synth/ball_frames.h"

#include <gtest/gtest.h>

#include "mbtrack/observe/ball_detector.h"
#include "mbtrack/physics/ball_synth.h"

namespace mbtrack {
namespace {

using Eigen::Vector3d;

// The detector on rendered frames: sub-pixel centres and radii over the whole default rig.
TEST(BallFrames, DetectorFindsTheRenderedBallCentre) {
  const std::vector<BallCamera> cams = DefaultBallCameras(100);
  const BallRenderOptions render;
  for (const Vector3d& p : {Vector3d(0, 0, 0.3), Vector3d(-0.7, 0.2, 0.1), Vector3d(0.8, -0.3, 0.5)}) {
    for (const BallCamera& cam : cams) {
      const Vector3d positions[] = {p};
      const BallDetection d = DetectBall(RenderBallFrame(cam, positions, render), {});
      ASSERT_TRUE(d.found);
      EXPECT_LT((d.centre_px - cam.camera.Project(p)).norm(), 0.3);
      EXPECT_NEAR(d.radius_px, cam.camera.intrinsics.fx * 0.02 / (cam.camera.cam_from_world * p).z(), 1.0);
    }
  }
}

TEST(BallFrames, DetectorRejectsBlurredAndPartlyHiddenBalls) {
  const BallCamera cam = DefaultBallCameras(100)[0];
  // A fast ball over a long exposure smears into a streak.
  std::vector<Vector3d> streak;
  for (int i = 0; i < 9; ++i) streak.push_back(Vector3d(-0.2 + 0.01 * i, 0, 0.3));
  const BallDetection blurred = DetectBall(RenderBallFrame(cam, streak, {}), {});
  EXPECT_FALSE(blurred.found);
  EXPECT_GE(blurred.rejected, 1);
  // Half of the ball behind an occluder.
  const Vector3d p(0, 0, 0.3);
  const Eigen::Vector2d uv = cam.camera.Project(p);
  BallRenderOptions hidden;
  hidden.occluder_px = cv::Rect2d(uv.x(), 0, 400, 960);
  const Vector3d positions[] = {p};
  const BallDetection half = DetectBall(RenderBallFrame(cam, positions, hidden), {});
  EXPECT_FALSE(half.found);
  EXPECT_EQ(half.rejected, 1);
  // Nothing red at all.
  BallRenderOptions none;
  none.occluder_px = cv::Rect2d(0, 0, 1280, 960);
  EXPECT_EQ(DetectBall(RenderBallFrame(cam, positions, none), {}).candidates, 0);
}

}  // namespace
}  // namespace mbtrack
