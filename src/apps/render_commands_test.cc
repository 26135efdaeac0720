#include "mbtrack/apps/render_commands.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "mbtrack/io/image_io.h"

namespace mbtrack {
namespace {

const std::string kExamples = std::string(MBTRACK_SOURCE_DIR) + "/data/examples/";

TEST(RunRender, WritesDepthAndLabels) {
  const auto dir = std::filesystem::temp_directory_path() / "mbtrack_render_test";
  std::filesystem::create_directories(dir);
  RenderOptions o;
  o.pose_path = kExamples + "open_hand_pose.json";
  o.camera_path = kExamples + "kinect_camera.json";
  o.depth_path = (dir / "d.png").string();
  o.labels_path = (dir / "l.png").string();
  const std::string summary = RunRender(o);
  EXPECT_NE(summary.find("hand pixels"), std::string::npos);
  const Image<float> depth = ReadDepthPng(o.depth_path);
  ASSERT_EQ(depth.width(), 640);
  // The open hand at 500 mm: the palm centre pixel is about 486 mm away (palm half-thickness).
  EXPECT_NEAR(depth(320, 240), 486.0, 2.0);
  EXPECT_TRUE(std::filesystem::exists(o.labels_path));
}

TEST(RunRender, MissingPoseFileThrows) {
  RenderOptions o;
  o.pose_path = "/nonexistent.json";
  o.camera_path = kExamples + "kinect_camera.json";
  o.depth_path = "/tmp/x.png";
  EXPECT_THROW(RunRender(o), std::runtime_error);
}

TEST(RunBenchRender, MeasuresAndValidates) {
  BenchRenderOptions o;
  o.tile = 32;
  o.batch = 8;
  o.threads = 1;
  o.batches = 3;
  const BenchRenderResult r = RunBenchRender(o);
  EXPECT_EQ(r.hypotheses, 24);
  EXPECT_GT(r.hypotheses_per_second, 0);
  EXPECT_GT(r.hand_pixels_per_tile, 32 * 32 / 10);  // the hand fills the tile
  o.tile = 8;
  EXPECT_FALSE(o.Validate().empty());
  EXPECT_THROW(RunBenchRender(o), std::invalid_argument);
}

TEST(RunModelGallery, WritesEightImages) {
  EXPECT_EQ(RunModelGallery((std::filesystem::temp_directory_path() / "mbtrack_gallery").string()).size(), 8u);
}

}  // namespace
}  // namespace mbtrack
