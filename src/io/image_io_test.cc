#include "mbtrack/io/image_io.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace mbtrack {
namespace {

std::string TempPath(const std::string& name) { return (std::filesystem::temp_directory_path() / name).string(); }

TEST(ImageIo, DepthPngRoundTripsMillimetres) {
  Image<float> depth(5, 3, 0.0f);
  depth(1, 1) = 523.4f;
  depth(4, 2) = 70000.0f;  // clamped to 65535
  const std::string path = TempPath("mbtrack_depth.png");
  WriteDepthPng(path, depth);
  const Image<float> back = ReadDepthPng(path);
  ASSERT_EQ(back.width(), 5);
  EXPECT_EQ(back(1, 1), 523.0f);
  EXPECT_EQ(back(4, 2), 65535.0f);
  EXPECT_EQ(back(0, 0), 0.0f);
  EXPECT_EQ(ReadDepthPng(path, 0.5)(1, 1), 261.5f);
}

TEST(ImageIo, CorruptOrMissingFilesGiveClearErrors) {
  EXPECT_THROW(ReadDepthPng(TempPath("mbtrack_missing.png")), std::runtime_error);
  const std::string bad = TempPath("mbtrack_corrupt.png");
  std::ofstream(bad) << "not a png";
  try {
    ReadDepthPng(bad);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("mbtrack_corrupt.png"), std::string::npos);
  }
  EXPECT_THROW(WriteDepthPng("/nonexistent/dir/x.png", Image<float>(2, 2)), std::runtime_error);
}

TEST(ImageIo, PaletteGivesEachDigitItsOwnColour) {
  std::vector<LabelInfo> labels = {{1, "right_hand", "index_proximal"},
                                   {2, "right_hand", "thumb_tip"},
                                   {3, "left_hand", "index_proximal"},
                                   {0x81, "object", "cuboid"}};
  const auto palette = LabelPalette(labels);
  auto same = [](Rgb a, Rgb b) { return a.r == b.r && a.g == b.g && a.b == b.b; };
  EXPECT_FALSE(same(palette[1], palette[2]));
  EXPECT_FALSE(same(palette[1], palette[3]));  // the second hand differs
  EXPECT_TRUE(same(palette[0], Rgb{0, 0, 0}));
  EXPECT_FALSE(same(palette[0x81], Rgb{0, 0, 0}));
}

}  // namespace
}  // namespace mbtrack
