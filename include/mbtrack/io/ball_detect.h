// Ball detection in colour images (attachment D, Sec. 4.2): colour thresholding, filtering of
// the connected blobs by shape (blurred and partly hidden balls are rejected so only confident
// detections remain), the blob centroid, and multi-view triangulation of synchronous frames.
// Also the renderer of synthetic frames that the detector is tested on.
//
// Image folders: DIR/cam<k>/<frame>.png (frame = 0, 1, ... as a zero-padded number); frame f of
// camera k was taken at cameras[k].FrameTime(f).
#pragma once

#include <opencv2/core.hpp>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "mbtrack/physics/ball_observations.h"
#include "mbtrack/physics/ball_simulator.h"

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

/// Detections of a whole image folder.
struct BallFolderDetections {
  std::vector<BallObservations2d> per_camera;  // One per camera (possibly empty).
  /// Frames where >= 2 cameras saw the ball, triangulated, at camera 0's frame time; only for
  /// rigs whose cameras share frame rate and phase (synchronised, like the paper's).
  BallObservations3d triangulated;
  int images = 0;
  int detections = 0;
  int rejected_by_shape = 0;
};

/// Runs DetectBall on DIR/cam<k>/*.png for every camera. Throws std::runtime_error naming the
/// folder or file if a camera folder is missing or an image cannot be read.
BallFolderDetections DetectBallInFolder(const std::string& dir, std::span<const BallCamera> cameras,
                                        const BallDetectOptions& options);

/// What a synthetic frame shows besides the ball.
struct BallRenderOptions {
  double radius_m = 0.02;
  /// An occluder: a grey rectangle in pixel coordinates (x0, y0, x1, y1) in every camera.
  std::optional<cv::Rect2d> occluder_px;
};

/// Renders camera `cam`'s frame of the ball at `positions_m`: the average of one image per
/// instant of the exposure (so fast motion blurs), each a green table background and a red ball
/// (its projected disc, radius f r / z).
cv::Mat RenderBallFrame(const BallCamera& cam, std::span<const Eigen::Vector3d> positions_m,
                        const BallRenderOptions& options);

}  // namespace mbtrack
