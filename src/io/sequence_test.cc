#include "mbtrack/io/sequence.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "mbtrack_testing/errors.h"

namespace mbtrack {
namespace {

namespace fs = std::filesystem;
using testing::ExpectErrorMentions;

// A fresh, empty folder under the system temp folder.
std::string FreshDir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("mbtrack_seq_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

Intrinsics SmallCamera() { return {8, 6, 500.0, 501.0, 3.5, 2.5}; }

SequenceFrame MakeFrame(int index, int width, int height, bool color) {
  SequenceFrame f;
  f.index = index;
  f.depth_mm = Image<float>(width, height, 0.0f);
  for (int y = 0; y < height; ++y)
    for (int x = 1; x < width; ++x) f.depth_mm(x, y) = 500.0f + 10.0f * x + y + index;
  if (color) {
    f.rgb = Image<Rgb8>(width, height);
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x)
        f.rgb(x, y) = {static_cast<std::uint8_t>(10 * x), static_cast<std::uint8_t>(20 * y),
                       static_cast<std::uint8_t>(index)};
  }
  return f;
}

TEST(Sequence, MbtrackLayoutRoundTripsDepthColourAndCamera) {
  const std::string dir = FreshDir("roundtrip");
  WriteSequenceCamera(dir, SmallCamera(), 0.5);
  for (int i = 3; i < 6; ++i) WriteSequenceFrame(dir, MakeFrame(i, 8, 6, true), 0.5);
  const SequenceReader r = SequenceReader::Open(dir, SequenceFormat::kMbtrack);
  EXPECT_EQ(r.num_frames(), 3);
  EXPECT_EQ(r.first_index(), 3);
  EXPECT_TRUE(r.has_color());
  EXPECT_EQ(r.depth_scale_mm(), 0.5);
  EXPECT_EQ(r.camera().intrinsics.fy, 501.0);
  EXPECT_EQ(r.camera().intrinsics.cx, 3.5);
  for (int i = 0; i < 3; ++i) {
    const SequenceFrame want = MakeFrame(3 + i, 8, 6, true);
    const SequenceFrame got = r.Read(i);
    EXPECT_EQ(got.index, 3 + i);
    for (int y = 0; y < 6; ++y) {
      for (int x = 0; x < 8; ++x) {
        EXPECT_EQ(got.depth_mm(x, y), want.depth_mm(x, y));  // multiples of 0.5 mm survive
        EXPECT_EQ(got.rgb(x, y), want.rgb(x, y));
      }
    }
  }
  EXPECT_THROW(r.Read(3), std::out_of_range);
  EXPECT_TRUE(r.groundtruth_path().empty());
}

TEST(Sequence, DepthOnlySequenceHasNoColour) {
  const std::string dir = FreshDir("depth_only");
  WriteSequenceCamera(dir, SmallCamera());
  WriteSequenceFrame(dir, MakeFrame(0, 8, 6, false));
  const SequenceReader r = SequenceReader::Open(dir, SequenceFormat::kMbtrack);
  EXPECT_FALSE(r.has_color());
  EXPECT_TRUE(r.Read(0).rgb.empty());
  EXPECT_EQ(r.Read(0).depth_mm(1, 0), 510.0f);
  EXPECT_EQ(r.Read(0).depth_mm(0, 0), 0.0f);  // no measurement stays 0
}

TEST(Sequence, NyuDepthIsGreenTimes256PlusBlue) {
  const std::string dir = FreshDir("nyu");
  for (int n = 1; n <= 2; ++n) {
    cv::Mat d(480, 640, CV_8UC3, cv::Scalar(0, 0, 0));
    d.at<cv::Vec3b>(10, 20) = {static_cast<std::uint8_t>(100 + n), 2, 77};  // B, G, R
    char name[64];
    std::snprintf(name, sizeof name, "%s/depth_1_%07d.png", dir.c_str(), n);
    ASSERT_TRUE(cv::imwrite(name, d));
    std::snprintf(name, sizeof name, "%s/depth_2_%07d.png", dir.c_str(), n);  // another camera
    ASSERT_TRUE(cv::imwrite(name, d));
  }
  const SequenceReader r = SequenceReader::Open(dir, SequenceFormat::kNyu);
  EXPECT_EQ(r.num_frames(), 2);
  EXPECT_EQ(r.first_index(), 1);
  EXPECT_FALSE(r.has_color());
  EXPECT_EQ(r.camera().intrinsics.fx, 588.03);
  EXPECT_EQ(r.camera().intrinsics.cy, 240.0);
  const SequenceFrame f = r.Read(1);
  EXPECT_EQ(f.index, 2);
  EXPECT_EQ(f.depth_mm(20, 10), 2 * 256 + 102);
  EXPECT_EQ(f.depth_mm(0, 0), 0.0f);
  EXPECT_EQ(ParseSequenceFormat("nyu"), SequenceFormat::kNyu);
  EXPECT_THROW(ParseSequenceFormat("kinect"), std::invalid_argument);
}

TEST(Sequence, LayoutErrorsNameTheFile) {
  ExpectErrorMentions([] { SequenceReader::Open("/nonexistent/seq", SequenceFormat::kMbtrack); }, "/nonexistent/seq");
  const std::string dir = FreshDir("errors");
  ExpectErrorMentions([&] { SequenceReader::Open(dir, SequenceFormat::kMbtrack); }, "camera.json");
  ExpectErrorMentions([&] { SequenceReader::Open(dir, SequenceFormat::kNyu); }, "no frames");
  std::ofstream(dir + "/camera.json") << R"({"width": 8, "height": 6, "fx": 500})";
  ExpectErrorMentions([&] { SequenceReader::Open(dir, SequenceFormat::kMbtrack); }, "missing \"fy\"");
  std::ofstream(dir + "/camera.json")
      << R"({"width": 8, "height": 6, "fx": 5, "fy": 5, "cx": 1, "cy": 1, "depth_scale_mm": -1})";
  ExpectErrorMentions([&] { SequenceReader::Open(dir, SequenceFormat::kMbtrack); }, "depth_scale_mm");
  WriteSequenceCamera(dir, SmallCamera());
  ExpectErrorMentions([&] { SequenceReader::Open(dir, SequenceFormat::kMbtrack); }, "no frames");
  WriteSequenceFrame(dir, MakeFrame(0, 8, 6, false));
  WriteSequenceFrame(dir, MakeFrame(2, 8, 6, false));
  ExpectErrorMentions([&] { SequenceReader::Open(dir, SequenceFormat::kMbtrack); }, "000001.png");
  WriteSequenceFrame(dir, MakeFrame(1, 8, 6, false));
  std::ofstream(dir + "/depth/notes.txt") << "x";
  ExpectErrorMentions([&] { SequenceReader::Open(dir, SequenceFormat::kMbtrack); }, "notes.txt");
  fs::remove(dir + "/depth/notes.txt");
  fs::create_directories(dir + "/color");
  ExpectErrorMentions([&] { SequenceReader::Open(dir, SequenceFormat::kMbtrack); }, "color/000000.png");
}

TEST(Sequence, FrameErrorsNameTheFile) {
  const std::string dir = FreshDir("frame_errors");
  WriteSequenceCamera(dir, SmallCamera());
  for (int i = 0; i < 5; ++i) WriteSequenceFrame(dir, MakeFrame(i, 8, 6, true));
  // 0: corrupt depth; 1: wrong depth size; 2: 8-bit depth; 3: colour of another size; 4: grey colour.
  std::ofstream(SequenceFramePath(dir, "depth", 0)) << "not a png";
  cv::imwrite(SequenceFramePath(dir, "depth", 1), cv::Mat(5, 8, CV_16UC1, cv::Scalar(1)));
  cv::imwrite(SequenceFramePath(dir, "depth", 2), cv::Mat(6, 8, CV_8UC1, cv::Scalar(1)));
  cv::imwrite(SequenceFramePath(dir, "color", 3), cv::Mat(6, 9, CV_8UC3, cv::Scalar(1, 2, 3)));
  cv::imwrite(SequenceFramePath(dir, "color", 4), cv::Mat(6, 8, CV_8UC1, cv::Scalar(1)));
  const SequenceReader r = SequenceReader::Open(dir, SequenceFormat::kMbtrack);
  ExpectErrorMentions([&] { r.Read(0); }, "depth/000000.png: not a readable image (not a PNG file");
  ExpectErrorMentions([&] { r.Read(1); }, "depth/000001.png: image is 8x5, the camera is 8x6");
  ExpectErrorMentions([&] { r.Read(2); }, "depth/000002.png: depth must be a 16-bit");
  ExpectErrorMentions([&] { r.Read(3); }, "color/000003.png: image is 9x6");
  ExpectErrorMentions([&] { r.Read(4); }, "color/000004.png: a colour image must be 8-bit RGB");
  ExpectErrorMentions([&] { ReadMaskPng(dir + "/none.png"); }, "none.png: no such file");
}

TEST(Sequence, MasksRoundTripAsZeroOne) {
  const std::string dir = FreshDir("mask");
  Image<std::uint8_t> m(4, 3, 0);
  m(1, 2) = 1;
  m(3, 0) = 7;
  WriteMaskPng(dir + "/m.png", m);
  const Image<std::uint8_t> back = ReadMaskPng(dir + "/m.png");
  EXPECT_EQ(back(1, 2), 1);
  EXPECT_EQ(back(3, 0), 1);
  EXPECT_EQ(back(0, 0), 0);
}

}  // namespace
}  // namespace mbtrack
