#include "mbtrack/io/ball_image_folder.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "mbtrack/physics/ball_synth.h"
#include "mbtrack_testing/errors.h"
#include "mbtrack_testing/temp_dir.h"

namespace mbtrack {
namespace {

namespace fs = std::filesystem;
using Eigen::Vector3d;

// Writes DIR/cam<k>/<frame>.png: a grey image with the ball's projected disc drawn in red.
void WriteFrame(const std::string& dir, int k, int frame, const BallCamera& cam, const Vector3d& p) {
  const Intrinsics& in = cam.camera.intrinsics;
  cv::Mat img(in.height, in.width, CV_8UC3, cv::Scalar(90, 90, 90));
  const Eigen::Vector2d uv = cam.camera.Project(p);
  const double r = in.fx * 0.02 / (cam.camera.cam_from_world * p).z();
  cv::circle(img, cv::Point(static_cast<int>(uv.x() * 16), static_cast<int>(uv.y() * 16)), static_cast<int>(r * 16),
             cv::Scalar(30, 30, 210), cv::FILLED, cv::LINE_8, 4);
  char name[32];
  std::snprintf(name, sizeof name, "%04d.png", frame);
  const fs::path folder = fs::path(dir) / ("cam" + std::to_string(k));
  fs::create_directories(folder);
  ASSERT_TRUE(cv::imwrite((folder / name).string(), img));
}

TEST(BallImageFolder, DetectsEveryFrameAndTriangulatesSynchronisedViews) {
  std::vector<BallCamera> cams = DefaultBallCameras(100);
  for (BallCamera& cam : cams) cam.phase_s = 0;  // Synchronised, as the paper's rig.
  const std::string dir = testing::FreshDir("ball_folder");
  const std::vector<Vector3d> path = {{-0.5, 0.1, 0.3}, {-0.45, 0.1, 0.32}, {-0.4, 0.1, 0.33}};
  for (int k = 0; k < static_cast<int>(cams.size()); ++k) {
    for (int f = 0; f < static_cast<int>(path.size()); ++f) {
      // Camera 0 misses frame 1: that frame is triangulated from the others.
      if (k == 0 && f == 1) continue;
      WriteFrame(dir, k, f, cams[k], path[f]);
    }
  }
  std::ofstream(fs::path(dir) / "cam0" / "notes.txt") << "not a frame\n";  // Ignored.
  const BallFolderDetections found = DetectBallInFolder(dir, cams, {});
  ASSERT_EQ(found.per_camera.size(), cams.size());
  EXPECT_EQ(found.images, static_cast<int>(cams.size() * path.size()) - 1);
  EXPECT_EQ(found.detections, found.images);
  EXPECT_EQ(found.per_camera[0].times_s, (std::vector<double>{cams[0].FrameTime(0), cams[0].FrameTime(2)}));
  ASSERT_EQ(found.triangulated.positions_m.size(), path.size());
  for (size_t f = 0; f < path.size(); ++f) {
    EXPECT_DOUBLE_EQ(found.triangulated.times_s[f], cams[0].FrameTime(static_cast<int>(f)));
    EXPECT_LT((found.triangulated.positions_m[f] - path[f]).norm(), 0.002) << "frame " << f;
  }
  // Cameras with different exposure phases see different instants: nothing is triangulated.
  cams[1].phase_s = 0.003;
  EXPECT_TRUE(DetectBallInFolder(dir, cams, {}).triangulated.positions_m.empty());
}

TEST(BallImageFolder, ErrorsNameTheFolderOrFile) {
  const std::vector<BallCamera> cams = DefaultBallCameras(100);
  const std::string dir = testing::FreshDir("ball_folder_bad");
  testing::ExpectErrorMentions([&] { DetectBallInFolder(dir, cams, {}); }, "cam0: no such folder");
  for (int k = 0; k < static_cast<int>(cams.size()); ++k) WriteFrame(dir, k, 0, cams[k], {0, 0, 0.3});
  std::ofstream(fs::path(dir) / "cam1" / "0001.png") << "truncated";
  testing::ExpectErrorMentions([&] { DetectBallInFolder(dir, cams, {}); }, "0001.png: cannot read image");
  BallDetectOptions bad;
  bad.min_fill = 2;
  EXPECT_THROW(DetectBallInFolder(dir, cams, bad), std::invalid_argument);
}

}  // namespace
}  // namespace mbtrack
