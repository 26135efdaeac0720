#include "mbtrack/observe/ball_detector.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <tuple>

#include "mbtrack/physics/ball_synth.h"

namespace mbtrack {
namespace {

using Eigen::Vector3d;

// A drawn disc (1/8 px centre, hard edge) on a grey image: the centroid comes back within 0.15
// px and the equal-area radius to half a pixel; a hue outside the window is not a candidate.
TEST(BallDetect, FindsADrawnDiscAndIgnoresOtherColours) {
  for (const auto& [u, v, r] : {std::tuple{100.25, 80.5, 9.0}, std::tuple{300.0, 200.75, 4.0}}) {
    cv::Mat img(240, 400, CV_8UC3, cv::Scalar(90, 90, 90));
    cv::circle(img, cv::Point(static_cast<int>(u * 8), static_cast<int>(v * 8)), static_cast<int>(r * 8),
               cv::Scalar(30, 30, 210), cv::FILLED, cv::LINE_8, 3);
    const BallDetection d = DetectBall(img, {});
    ASSERT_TRUE(d.found) << u << "," << v;
    EXPECT_LT((d.centre_px - Eigen::Vector2d(u, v)).norm(), 0.15);  // 0.12 measured
    EXPECT_NEAR(d.radius_px, r, 0.5);
    EXPECT_EQ(d.candidates, 1);
  }
  cv::Mat blue(240, 400, CV_8UC3, cv::Scalar(90, 90, 90));
  cv::circle(blue, cv::Point(200, 120), 10, cv::Scalar(210, 30, 30), cv::FILLED);
  EXPECT_EQ(DetectBall(blue, {}).candidates, 0);
}

TEST(BallDetect, TriangulatesExactProjections) {
  const std::vector<BallCamera> cams = DefaultBallCameras(100);
  const Vector3d p(0.3, -0.2, 0.4);
  std::vector<int> views = {0, 1, 2, 3};
  std::vector<Eigen::Vector2d> pixels;
  for (int k : views) pixels.push_back(cams[k].camera.Project(p));
  EXPECT_LT((TriangulateBall(cams, views, pixels) - p).norm(), 1e-9);
  views.resize(1);
  pixels.resize(1);
  EXPECT_THROW(TriangulateBall(cams, views, pixels), std::invalid_argument);
}

TEST(BallDetect, OptionsAreValidated) {
  BallDetectOptions o;
  EXPECT_EQ(o.Validate(), "");
  o.min_fill = 2;
  EXPECT_NE(o.Validate().find("min_fill"), std::string::npos);
}

}  // namespace
}  // namespace mbtrack
