#include "mbtrack/io/ball_detect.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace mbtrack {
namespace {

namespace fs = std::filesystem;

// Sub-pixel precision of drawn discs (bits), so rendered centres are not rounded to pixels.
constexpr int kShift = 4;

}  // namespace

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

BallFolderDetections DetectBallInFolder(const std::string& dir, std::span<const BallCamera> cameras,
                                        const BallDetectOptions& options) {
  if (auto msg = options.Validate(); !msg.empty()) throw std::invalid_argument(msg);
  BallFolderDetections out;
  // frame -> (camera, pixel) of every detection, for triangulation.
  std::map<int, std::vector<std::pair<int, Eigen::Vector2d>>> by_frame;
  for (int k = 0; k < static_cast<int>(cameras.size()); ++k) {
    const fs::path folder = fs::path(dir) / ("cam" + std::to_string(k));
    if (!fs::is_directory(folder)) throw std::runtime_error(folder.string() + ": no such folder");
    std::vector<std::pair<int, fs::path>> frames;
    for (const fs::directory_entry& e : fs::directory_iterator(folder)) {
      const std::string stem = e.path().stem().string();
      if (e.path().extension() != ".png" || stem.empty() ||
          !std::all_of(stem.begin(), stem.end(), [](char c) { return c >= '0' && c <= '9'; })) {
        continue;
      }
      frames.emplace_back(std::stoi(stem), e.path());
    }
    std::sort(frames.begin(), frames.end());
    BallObservations2d obs;
    obs.camera = k;
    for (const auto& [frame, path] : frames) {
      const cv::Mat img = cv::imread(path.string(), cv::IMREAD_COLOR);
      if (img.empty()) throw std::runtime_error(path.string() + ": cannot read image");
      ++out.images;
      const BallDetection d = DetectBall(img, options);
      out.rejected_by_shape += d.rejected;
      if (!d.found) continue;
      ++out.detections;
      obs.times_s.push_back(cameras[k].FrameTime(frame));
      obs.pixels.push_back(d.centre_px);
      by_frame[frame].emplace_back(k, d.centre_px);
    }
    out.per_camera.push_back(obs);
  }
  bool synchronised = !cameras.empty();
  for (const BallCamera& cam : cameras) {
    synchronised =
        synchronised && std::abs(cam.fps - cameras[0].fps) < 1e-9 && std::abs(cam.phase_s - cameras[0].phase_s) < 1e-9;
  }
  if (synchronised) {
    for (const auto& [frame, seen] : by_frame) {
      if (seen.size() < 2) continue;
      std::vector<int> views;
      std::vector<Eigen::Vector2d> pixels;
      for (const auto& [k, uv] : seen) {
        views.push_back(k);
        pixels.push_back(uv);
      }
      out.triangulated.times_s.push_back(cameras[0].FrameTime(frame));
      out.triangulated.positions_m.push_back(TriangulateBall(cameras, views, pixels));
    }
  }
  return out;
}

cv::Mat RenderBallFrame(const BallCamera& cam, std::span<const Eigen::Vector3d> positions_m,
                        const BallRenderOptions& options) {
  const Intrinsics& k = cam.camera.intrinsics;
  const cv::Scalar table(70, 120, 60), ball(30, 30, 210);
  cv::Mat sum(k.height, k.width, CV_32FC3, cv::Scalar(0, 0, 0));
  for (const Eigen::Vector3d& p : positions_m) {
    cv::Mat frame(k.height, k.width, CV_8UC3, table);
    const Eigen::Vector3d p_in_cam = cam.camera.cam_from_world * p;
    if (p_in_cam.z() > options.radius_m) {
      const Eigen::Vector2d uv = cam.camera.ProjectCam(p_in_cam);
      const double r = k.fx * options.radius_m / p_in_cam.z();
      const double scale = 1 << kShift;
      if (uv.allFinite() && std::abs(uv.x()) < 1e5 && std::abs(uv.y()) < 1e5) {
        cv::circle(
            frame,
            cv::Point(static_cast<int>(std::lround(uv.x() * scale)), static_cast<int>(std::lround(uv.y() * scale))),
            static_cast<int>(std::lround(r * scale)), ball, cv::FILLED, cv::LINE_AA, kShift);
      }
    }
    cv::Mat f;
    frame.convertTo(f, CV_32FC3);
    sum += f;
  }
  cv::Mat img;
  sum.convertTo(img, CV_8UC3, 1.0 / std::max<size_t>(1, positions_m.size()));
  if (options.occluder_px) {
    const cv::Rect2d& o = *options.occluder_px;
    cv::rectangle(img, cv::Point(static_cast<int>(o.x), static_cast<int>(o.y)),
                  cv::Point(static_cast<int>(o.x + o.width), static_cast<int>(o.y + o.height)),
                  cv::Scalar(128, 128, 128), cv::FILLED);
  }
  return img;
}

}  // namespace mbtrack
