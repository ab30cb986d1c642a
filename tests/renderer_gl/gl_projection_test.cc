#include "renderer/gl/gl_projection.h"

#include <gtest/gtest.h>

namespace yardstick {
namespace {

// The window position of a point must be its OpenCV pixel plus half a pixel (GL pixel centres),
// rows not mirrored, and window depth near / z.
TEST(GlProjectionTest, WindowIsOpenCvPixelPlusHalf) {
  CameraModel camera;
  camera.width = 640;
  camera.height = 480;
  camera.fx = 500;
  camera.fy = 480;
  camera.cx = 317.25;
  camera.cy = 243.5;
  const Eigen::Matrix4d p = GlProjectionFromCamera(camera, 0.1);
  for (const Eigen::Vector3d& point : {Eigen::Vector3d(0.3, -0.2, 2.0), Eigen::Vector3d(-1.0, 0.7, 5.5)}) {
    const Eigen::Vector2d pixel = camera.Project(point);
    const Eigen::Vector3d window = GlWindowFromCamera(p, camera, point);
    EXPECT_NEAR(window.x(), pixel.x() + 0.5, 1e-9);
    EXPECT_NEAR(window.y(), pixel.y() + 0.5, 1e-9);
    EXPECT_NEAR(window.z(), 0.1 / point.z(), 1e-12);
  }
}

}  // namespace
}  // namespace yardstick
