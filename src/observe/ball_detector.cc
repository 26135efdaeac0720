#include "mbtrack/observe/ball_detector.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace mbtrack {

std::string BallDetectOptions::Validate() const {
  auto in = [](int v, int lo, int hi) { return v >= lo && v <= hi; };
  if (!in(hue_lo, 0, 179) || !in(hue_hi, 0, 179)) return "hue window must lie in [0, 179]";
  if (!in(min_saturation, 0, 255) || !in(min_value, 0, 255)) {
    return "min_saturation and min_value must lie in [0, 255]";
  }
  if (min_area_px < 1 || max_area_px < min_area_px) return "area range must satisfy 1 <= min <= max";
  if (!(min_circularity >= 0 && min_circularity <= 1) || !(min_fill >= 0 && min_fill <= 1)) {
    return "min_circularity and min_fill must lie in [0, 1]";
  }
  return {};
}

BallDetection DetectBall(const cv::Mat& bgr, const BallDetectOptions& options) {
  cv::Mat hsv, mask, mask2;
  cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
  const int s = options.min_saturation, v = options.min_value;
  if (options.hue_lo <= options.hue_hi) {
    cv::inRange(hsv, cv::Scalar(options.hue_lo, s, v), cv::Scalar(options.hue_hi, 255, 255), mask);
  } else {  // Red wraps through hue 0.
    cv::inRange(hsv, cv::Scalar(options.hue_lo, s, v), cv::Scalar(179, 255, 255), mask);
    cv::inRange(hsv, cv::Scalar(0, s, v), cv::Scalar(options.hue_hi, 255, 255), mask2);
    mask |= mask2;
  }
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  BallDetection best;
  double best_area = 0;
  for (const std::vector<cv::Point>& contour : contours) {
    // Pixel count of the blob: contourArea runs through pixel centres and misses a half-pixel
    // rim, which matters for the small blobs of a distant ball.
    const cv::Rect box = cv::boundingRect(contour);
    const double area = cv::countNonZero(mask(box));
    if (area < options.min_area_px || area > options.max_area_px) continue;
    ++best.candidates;
    const double perimeter = cv::arcLength(contour, true) + M_PI;  // Same half-pixel rim.
    const double circularity = 4 * M_PI * area / (perimeter * perimeter);
    cv::Point2f centre;
    float radius = 0;
    cv::minEnclosingCircle(contour, centre, radius);
    const double fill = area / (M_PI * (radius + 0.5) * (radius + 0.5));
    if (circularity < options.min_circularity || fill < options.min_fill) {
      ++best.rejected;
      continue;
    }
    if (area <= best_area) continue;
    const cv::Moments m = cv::moments(mask(box), true);
    best_area = area;
    best.found = true;
    best.centre_px = {box.x + m.m10 / m.m00, box.y + m.m01 / m.m00};
    best.radius_px = std::sqrt(area / M_PI);
  }
  return best;
}

Eigen::Vector3d TriangulateBall(std::span<const BallCamera> cameras, std::span<const int> views,
                                std::span<const Eigen::Vector2d> pixels) {
  if (views.size() < 2 || views.size() != pixels.size()) {
    throw std::invalid_argument("triangulation needs the ball in at least 2 views");
  }
  Eigen::MatrixXd a(2 * views.size(), 4);
  for (size_t i = 0; i < views.size(); ++i) {
    const Camera& cam = cameras[views[i]].camera;
    const Intrinsics& k = cam.intrinsics;
    Eigen::Matrix3d intr;
    intr << k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1;
    const Eigen::Matrix<double, 3, 4> p = intr * cam.cam_from_world.matrix().topRows<3>();
    a.row(2 * i) = pixels[i].x() * p.row(2) - p.row(0);
    a.row(2 * i + 1) = pixels[i].y() * p.row(2) - p.row(1);
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeFullV);
  const Eigen::Vector4d x = svd.matrixV().col(3);
  return x.head<3>() / x[3];
}

}  // namespace mbtrack
