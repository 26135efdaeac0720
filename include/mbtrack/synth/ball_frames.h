// Synthetic camera frames of a flying ball (green table, red ball, motion blur over the
// exposure, an optional occluder): what `mbtrack ball render` writes and the ball detector
// (observe/ball_detector.h) is tested on.
#pragma once

#include <opencv2/core.hpp>
#include <optional>
#include <span>

#include "mbtrack/physics/ball_observations.h"

namespace mbtrack {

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
