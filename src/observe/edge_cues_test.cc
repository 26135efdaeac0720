#include "mbtrack/observe/edge_cues.h"

#include <gtest/gtest.h>

#include <cmath>

namespace mbtrack {
namespace {

TEST(EdgeCues, SquareGivesItsOutlineAndExactDistances) {
  Image<Rgb8> rgb(80, 60, Rgb8{20, 20, 20});
  for (int y = 20; y < 40; ++y) {
    for (int x = 30; x < 50; ++x) rgb(x, y) = Rgb8{200, 150, 120};
  }
  const Image<std::uint8_t> edges = DetectEdges(rgb, {});
  int on = 0;
  for (int y = 0; y < 60; ++y) {
    for (int x = 0; x < 80; ++x) {
      if (!edges(x, y)) continue;
      ++on;
      // Every edge pixel lies on the square's boundary (within a pixel).
      const bool near_x = std::abs(x - 29.5) <= 1.5 || std::abs(x - 49.5) <= 1.5;
      const bool near_y = std::abs(y - 19.5) <= 1.5 || std::abs(y - 39.5) <= 1.5;
      EXPECT_TRUE((near_x && y >= 18 && y <= 41) || (near_y && x >= 28 && x <= 51)) << x << "," << y;
    }
  }
  EXPECT_GT(on, 60);  // the outline is closed: about 4 x 20 pixels
  const Image<float> d = EdgeDistance(edges);
  EXPECT_LE(d(40, 5), 15.5f);  // 14-15 px above the top edge
  EXPECT_GE(d(40, 5), 13.5f);
  EXPECT_LE(d(39, 30), 11.0f);  // centre: ~10 px from every side
  EXPECT_GE(d(39, 30), 8.5f);
  for (int y = 0; y < 60; ++y) {
    for (int x = 0; x < 80; ++x) {
      if (edges(x, y)) {
        EXPECT_EQ(d(x, y), 0.0f);
      }
    }
  }
}

TEST(EdgeCues, FlatImageHasNoEdgesAndTheNoEdgeDistance) {
  const Image<Rgb8> rgb(32, 24, Rgb8{90, 90, 90});
  const Image<std::uint8_t> edges = DetectEdges(rgb, {});
  for (std::uint8_t v : edges.pixels()) EXPECT_EQ(v, 0);
  const Image<float> d = EdgeDistance(edges, 77.0f);
  for (float v : d.pixels()) EXPECT_EQ(v, 77.0f);
  EdgeCueOptions bad;
  bad.canny_low = 200;
  EXPECT_NE(bad.Validate(), "");
}

}  // namespace
}  // namespace mbtrack
