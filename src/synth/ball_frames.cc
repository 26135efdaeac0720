#include "mbtrack/synth/ball_frames.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace mbtrack {
namespace {

// Sub-pixel precision of drawn discs (bits), so rendered centres are not rounded to pixels.
constexpr int kShift = 4;

}  // namespace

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
