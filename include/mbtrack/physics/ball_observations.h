// What a vision system reports about a ball: 3D positions (triangulated from several views) or
// 2D image positions in calibrated cameras, at the times the frames were taken. Missing samples
// (occlusion, rejected detections) are simply absent.
//
// Units: seconds, metres in the table frame (z up, table plane z = 0), pixels. The pinhole model
// is core/camera.h's; its projection does not depend on the length unit, so the ball cameras
// simply hold cam_from_world with its translation in metres (the hand trackers use millimetres).
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "mbtrack/core/camera.h"

namespace mbtrack {

/// A calibrated camera filming the ball: pinhole model (world in metres), frame rate and the
/// time of its frame 0 (the exposure phase that makes cameras sample the bounces differently).
struct BallCamera {
  Camera camera;  // camera.cam_from_world: table frame (m) to camera frame (m).
  double fps = 100.0;
  double phase_s = 0.0;

  /// Empty when valid, else a message naming the field.
  std::string Validate() const;
  /// Time of frame `frame` in seconds.
  double FrameTime(int frame) const { return phase_s + frame / fps; }
};

/// Ball centres in the table frame, one per time (strictly increasing).
struct BallObservations3d {
  std::vector<double> times_s;               // (n)
  std::vector<Eigen::Vector3d> positions_m;  // (n)

  /// Empty when valid (>= 2 samples, finite values, strictly increasing times), else a message
  /// naming the first bad row (1-based data rows).
  std::string Validate() const;
};

/// Ball centres in the image of one camera, one per time (strictly increasing).
struct BallObservations2d {
  int camera = 0;                       // Index into the camera list.
  std::vector<double> times_s;          // (n)
  std::vector<Eigen::Vector2d> pixels;  // (n) (u, v)

  /// Empty when valid (>= 2 samples, finite values, strictly increasing times), else a message.
  std::string Validate() const;
};

}  // namespace mbtrack
