#include "mbtrack/io/plot.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

namespace mbtrack {
namespace {

TEST(BallPlot, NiceTicksUseRoundSteps) {
  const std::vector<double> t = NiceTicks(0.013, 0.97, 5);
  ASSERT_EQ(t.size(), 4u);
  EXPECT_NEAR(t[0], 0.2, 1e-12);
  EXPECT_NEAR(t[1] - t[0], 0.2, 1e-12);
  EXPECT_TRUE(NiceTicks(1, 1, 5).empty());
}

TEST(BallPlot, WritesAPngWithTheSeriesColours) {
  PlotPanel panel{"z over time", "t (s)", "z (m)", {}, false, false};
  panel.series.push_back({"fitted", {0, 1, 2}, {0, 1, 0}, {}, 200, 0, 0, true});
  panel.series.push_back({"observed", {0, 1, 2}, {0.1, 0.9, 0.1}, {0.1, 0.1, 0.1}, 0, 0, 200, false});
  PlotFigure figure{{panel, panel}, 2, 400, 300};
  const std::string path = (std::filesystem::temp_directory_path() / "mbtrack_plot_test.png").string();
  WritePlotPng(path, figure);
  const cv::Mat img = cv::imread(path);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, 800);
  EXPECT_EQ(img.rows, 300);
  int red = 0;
  for (int y = 0; y < img.rows; ++y) {
    for (int x = 0; x < img.cols; ++x) {
      const cv::Vec3b c = img.at<cv::Vec3b>(y, x);
      red += c[2] > 150 && c[0] < 80 && c[1] < 80;
    }
  }
  EXPECT_GT(red, 100);
  std::filesystem::remove(path);
  figure.panels[0].series[0].y.pop_back();
  EXPECT_THROW(WritePlotPng(path, figure), std::invalid_argument);
}

}  // namespace
}  // namespace mbtrack
