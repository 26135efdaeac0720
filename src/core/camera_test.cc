#include "mbtrack/core/camera.h"

#include <gtest/gtest.h>

namespace mbtrack {
namespace {

Camera TestCamera() {
  Camera c;
  c.intrinsics = {640, 480, 500, 510, 320.5, 239.5};
  c.cam_from_world = Eigen::Translation3d(10, -20, 30) * Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY());
  return c;
}

TEST(Camera, ProjectAndUnprojectAreInverse) {
  const Camera c = TestCamera();
  const Eigen::Vector3d p(12, -34, 800);
  const Eigen::Vector2d uv = c.ProjectCam(p);
  EXPECT_NEAR(uv.x(), 500 * 12 / 800.0 + 320.5, 1e-12);
  EXPECT_TRUE(c.Unproject(uv.x(), uv.y(), 800).isApprox(p, 1e-12));
  // A world point projects through cam_from_world.
  const Eigen::Vector3d w(5, 6, 700);
  EXPECT_TRUE(c.Project(w).isApprox(c.ProjectCam(c.cam_from_world * w), 1e-12));
}

TEST(Camera, ZoomToRoiMapsTilePixelsOntoTheRoi) {
  const Camera c = TestCamera();
  const Roi roi{100.5, 50.5, 128, 96};
  const Camera tile = ZoomToRoi(c, roi, 64, 48);
  const Eigen::Vector3d p(-40, 25, 650);
  const Eigen::Vector2d full = c.ProjectCam(p), zoomed = tile.ProjectCam(p);
  // Tile pixel i's centre is at image coordinate x0 + (i + 0.5) * 2.
  EXPECT_NEAR(full.x(), roi.x0 + (zoomed.x() + 0.5) * 2.0, 1e-9);
  EXPECT_NEAR(full.y(), roi.y0 + (zoomed.y() + 0.5) * 2.0, 1e-9);
  // The full-image ROI at full size is the camera itself.
  const Camera same = ZoomToRoi(c, Roi{-0.5, -0.5, 640, 480}, 640, 480);
  EXPECT_NEAR(same.intrinsics.cx, c.intrinsics.cx, 1e-12);
  EXPECT_NEAR(same.intrinsics.fy, c.intrinsics.fy, 1e-12);
}

TEST(Camera, SquareRoiContainsTheBoxWithMargin) {
  const Roi r = SquareRoiAround(10, 20, 50, 40, 0.1);
  EXPECT_DOUBLE_EQ(r.width, r.height);
  EXPECT_NEAR(r.width, 40 * 1.2, 1e-12);
  EXPECT_LE(r.x0, 10);
  EXPECT_GE(r.x0 + r.width, 50);
  EXPECT_LE(r.y0, 20);
  EXPECT_GE(r.y0 + r.height, 40);
}

TEST(Camera, ValidationNamesTheProblem) {
  Camera c = TestCamera();
  EXPECT_TRUE(c.Validate().empty());
  c.intrinsics.fx = 0;
  EXPECT_NE(c.Validate().find("fx"), std::string::npos);
  c = TestCamera();
  c.intrinsics.width = 0;
  EXPECT_NE(c.Validate().find("width"), std::string::npos);
  c = TestCamera();
  c.cam_from_world.linear() *= 2.0;
  EXPECT_NE(c.Validate().find("orthonormal"), std::string::npos);
  c = TestCamera();
  c.intrinsics.cx = std::nan("");
  EXPECT_FALSE(c.Validate().empty());
}

}  // namespace
}  // namespace mbtrack
