// Pinhole cameras, regions of interest and the zoomed "virtual camera" of a tile.
//
// Conventions: the camera looks down +z, x right, y down (OpenCV). Pixel (u, v) has its centre
// at integer coordinates; intrinsics fx, fy, cx, cy are in pixels. Geometry is in millimetres.
#pragma once

#include <Eigen/Geometry>
#include <string>

namespace mbtrack {

/// Image size and pinhole intrinsics (no distortion: undistort input images first).
struct Intrinsics {
  int width = 640;
  int height = 480;
  double fx = 575.8;  // Kinect v1 depth camera defaults.
  double fy = 575.8;
  double cx = 319.5;
  double cy = 239.5;

  /// Empty when valid, else a message naming the offending field.
  std::string Validate() const;
};

/// A calibrated camera: intrinsics and the rigid transform from world to camera coordinates.
struct Camera {
  Intrinsics intrinsics;
  Eigen::Isometry3d cam_from_world = Eigen::Isometry3d::Identity();

  /// Empty when valid, else a message.
  std::string Validate() const;
  /// Projects a point in camera coordinates (z > 0) to pixel coordinates.
  Eigen::Vector2d ProjectCam(const Eigen::Vector3d& p_in_cam) const;
  /// Projects a world point to pixel coordinates (z must be > 0 in the camera).
  Eigen::Vector2d Project(const Eigen::Vector3d& p_in_world) const { return ProjectCam(cam_from_world * p_in_world); }
  /// Back-projects pixel (u, v) at camera depth z (mm) to camera coordinates.
  Eigen::Vector3d Unproject(double u, double v, double z) const;
};

/// A rectangle of the full image in continuous pixel coordinates: pixel (u, v) covers
/// [u - 0.5, u + 0.5) x [v - 0.5, v + 0.5), so the full image is {-0.5, -0.5, width, height}.
struct Roi {
  double x0 = -0.5;
  double y0 = -0.5;
  double width = 640;
  double height = 480;
};

/// The virtual camera that renders `roi` of `camera`'s image into a tile of tile_width x
/// tile_height pixels (same pose, scaled and shifted intrinsics). With roi = full image and
/// tile size = image size it is `camera` itself.
Camera ZoomToRoi(const Camera& camera, const Roi& roi, int tile_width, int tile_height);

/// A square ROI centred on the pixel box [u0, u1] x [v0, v1], enlarged by `margin` (fraction of
/// its side on each side), the seed's zoomed virtual camera around the hand.
Roi SquareRoiAround(double u0, double v0, double u1, double v1, double margin);

}  // namespace mbtrack
