// Ball detection in colour images (attachment D, Sec. 4.2): colour thresholding, filtering of
// the connected blobs by shape (blurred and partly hidden balls are rejected so only confident
// detections remain), the blob centroid, and multi-view triangulation of synchronous frames.
// Image folders of a rig: io/ball_image_folder.h; synthetic frames: synth/ball_frames.h.
#pragma once

#include <opencv2/core.hpp>
#include <span>
#include <string>
#include <vector>

#include "mbtrack/physics/ball_observations.h"

namespace mbtrack {

/// Colour and shape thresholds. The defaults find a red or orange table-tennis ball.
struct BallDetectOptions {
  /// Hue window in OpenCV's 0-179 scale; hue_lo > hue_hi wraps through 0 (red).
  int hue_lo = 170;
  int hue_hi = 15;
  int min_saturation = 120;
  int min_value = 60;
  int min_area_px = 12;
  int max_area_px = 40000;
  /// 4π area / perimeter²: 1 for a disc; motion blur stretches the blob and lowers it.
  double min_circularity = 0.7;
  /// Area / area of the minimum enclosing circle: a partly hidden ball fills less of it.
  double min_fill = 0.65;

  /// Empty when valid, else a message naming the option.
  std::string Validate() const;
};

/// What the detector found in one image.
struct BallDetection {
  bool found = false;
  Eigen::Vector2d centre_px = Eigen::Vector2d::Zero();
  double radius_px = 0.0;  // Of the equal-area disc.
  int candidates = 0;      // Blobs of plausible size.
  int rejected = 0;        // Of those, rejected by shape.
};

/// Detects the ball in a BGR image: the largest blob that passes the shape filter.
BallDetection DetectBall(const cv::Mat& bgr, const BallDetectOptions& options);

/// Linear (DLT) triangulation of one point seen in several cameras (>= 2), table frame in
/// metres. Throws std::invalid_argument for fewer than 2 views.
Eigen::Vector3d TriangulateBall(std::span<const BallCamera> cameras, std::span<const int> views,
                                std::span<const Eigen::Vector2d> pixels);

}  // namespace mbtrack
