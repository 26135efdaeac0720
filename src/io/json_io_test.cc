#include "mbtrack/io/json_io.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace mbtrack {
namespace {

using nlohmann::json;

std::string WriteTemp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / name;
  std::ofstream(path) << text;
  return path.string();
}

TEST(JsonIo, CameraWithPose) {
  const json j = json::parse(R"({"width": 320, "height": 240, "fx": 300, "fy": 301, "cx": 160,
      "cy": 120, "cam_from_world": [[1,0,0,10],[0,1,0,20],[0,0,1,30],[0,0,0,1]]})");
  const Camera c = ParseCamera(j, "cam.json");
  EXPECT_EQ(c.intrinsics.width, 320);
  EXPECT_DOUBLE_EQ(c.intrinsics.fy, 301);
  EXPECT_DOUBLE_EQ(c.cam_from_world.translation().z(), 30);
}

TEST(JsonIo, CameraErrorsNameTheFileAndField) {
  try {
    ParseCamera(json::parse(R"({"width": 320, "height": 240, "fx": 300, "fy": 300, "cx": 160})"), "cam.json");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("cam.json: missing \"cy\""), std::string::npos);
  }
  EXPECT_THROW(ParseCamera(json::parse(R"({"width": 0, "height": 240, "fx": 1, "fy": 1, "cx": 0,
      "cy": 0})"),
                           "c"),
               std::invalid_argument);
  EXPECT_THROW(ParseCamera(json::parse(R"({"width": 10, "height": 10, "fx": 1, "fy": 1, "cx": 0,
      "cy": 0, "cam_from_world": [[2,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]})"),
                           "c"),
               std::invalid_argument);  // not a rotation
  EXPECT_THROW(ParseCamera(json::parse("[1, 2]"), "c"), std::invalid_argument);
}

TEST(JsonIo, PoseAndSide) {
  json j;
  j["params"] = std::vector<double>(27, 0.0);
  j["side"] = "left";
  const HandPoseFile p = ParseHandPose(j, "pose.json");
  EXPECT_EQ(p.side, Side::kLeft);
  EXPECT_EQ(p.params.size(), 27u);
  j["params"] = std::vector<double>(26, 0.0);
  EXPECT_THROW(ParseHandPose(j, "pose.json"), std::invalid_argument);
}

TEST(JsonIo, HandSpecOverridesOnlyGivenFields) {
  const HandSpec s = ParseHandSpec(json::parse(R"({"scale": 1.1, "palm": {"half_width_mm": 42},
                      "index": {"lengths_mm": [41, 24, 16], "rest_abduction_deg": 10}})"),
                                   "spec.json");
  EXPECT_DOUBLE_EQ(s.scale, 1.1);
  EXPECT_DOUBLE_EQ(s.palm.half_width_mm, 42);
  EXPECT_DOUBLE_EQ(s.digits[1].lengths_mm[0], 41);
  EXPECT_NEAR(s.digits[1].rest_abduction_rad, 10 * M_PI / 180, 1e-12);
  EXPECT_DOUBLE_EQ(s.digits[2].lengths_mm[0], HandSpec::Default().digits[2].lengths_mm[0]);
  EXPECT_THROW(ParseHandSpec(json::parse(R"({"ring": {"radii_mm": [1, 2]}})"), "s"), std::invalid_argument);
}

TEST(JsonIo, ReadJsonFileErrors) {
  EXPECT_THROW(ReadJsonFile("/nonexistent/file.json"), std::runtime_error);
  EXPECT_THROW(ReadJsonFile(WriteTemp("mbtrack_bad.json", "{\"a\": ")), std::runtime_error);
  EXPECT_EQ(ReadJsonFile(WriteTemp("mbtrack_ok.json", "{\"a\": 1}"))["a"], 1);
}

}  // namespace
}  // namespace mbtrack
