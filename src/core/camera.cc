#include "mbtrack/core/camera.h"

#include <algorithm>
#include <cmath>

namespace mbtrack {

std::string Intrinsics::Validate() const {
  if (width <= 0 || height <= 0 || width > 16384 || height > 16384) {
    return "camera width and height must be in [1, 16384], got " + std::to_string(width) + "x" + std::to_string(height);
  }
  for (double v : {fx, fy, cx, cy}) {
    if (!std::isfinite(v)) return "camera intrinsics must be finite numbers";
  }
  if (fx <= 0 || fy <= 0) return "camera fx and fy must be positive";
  return {};
}

std::string Camera::Validate() const {
  if (auto msg = intrinsics.Validate(); !msg.empty()) return msg;
  if (!cam_from_world.matrix().allFinite()) return "cam_from_world must be finite";
  const Eigen::Matrix3d r = cam_from_world.linear();
  if ((r * r.transpose() - Eigen::Matrix3d::Identity()).norm() > 1e-6 || r.determinant() < 0) {
    return "cam_from_world rotation must be orthonormal with determinant +1";
  }
  return {};
}

Eigen::Vector2d Camera::ProjectCam(const Eigen::Vector3d& p) const {
  return {intrinsics.fx * p.x() / p.z() + intrinsics.cx, intrinsics.fy * p.y() / p.z() + intrinsics.cy};
}

Eigen::Vector3d Camera::Unproject(double u, double v, double z) const {
  return {(u - intrinsics.cx) / intrinsics.fx * z, (v - intrinsics.cy) / intrinsics.fy * z, z};
}

Camera ZoomToRoi(const Camera& camera, const Roi& roi, int tile_width, int tile_height) {
  // Tile pixel i has its centre at image coordinate u = x0 + (i + 0.5) * sx (pixel u covers
  // [u - 0.5, u + 0.5)), with sx = roi.width / tile_width; so i = (u - x0) / sx - 0.5.
  const double sx = roi.width / tile_width;
  const double sy = roi.height / tile_height;
  Camera zoomed = camera;
  Intrinsics& k = zoomed.intrinsics;
  k.width = tile_width;
  k.height = tile_height;
  k.fx = camera.intrinsics.fx / sx;
  k.fy = camera.intrinsics.fy / sy;
  k.cx = (camera.intrinsics.cx - roi.x0) / sx - 0.5;
  k.cy = (camera.intrinsics.cy - roi.y0) / sy - 0.5;
  return zoomed;
}

Roi SquareRoiAround(double u0, double v0, double u1, double v1, double margin) {
  const double side = std::max({u1 - u0, v1 - v0, 1.0}) * (1.0 + 2.0 * margin);
  const double cu = 0.5 * (u0 + u1);
  const double cv = 0.5 * (v0 + v1);
  return {cu - 0.5 * side, cv - 0.5 * side, side, side};
}

}  // namespace mbtrack
