#include "mbtrack/io/ball_image_folder.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>
#include <utility>

namespace mbtrack {

namespace {
namespace fs = std::filesystem;
}  // namespace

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

}  // namespace mbtrack
