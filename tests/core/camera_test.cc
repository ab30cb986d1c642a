#include "core/camera.h"

#include <gtest/gtest.h>

#include <fstream>

#include "core/error.h"

namespace fs = std::filesystem;

namespace yardstick {
namespace {

CameraModel DistortedCamera() {
  CameraModel camera = CameraModel::FromFieldOfView(1440, 1080, 70.0);
  camera.distortion = {-0.12, 0.03, 0.001, -0.0005, -0.004};
  return camera;
}

TEST(CameraTest, UndistortInvertsDistort) {
  const CameraModel camera = DistortedCamera();
  for (double x = -0.6; x <= 0.6; x += 0.15) {
    for (double y = -0.45; y <= 0.45; y += 0.15) {
      const Eigen::Vector2d n(x, y);
      EXPECT_LT((camera.Undistort(camera.Distort(n)) - n).norm(), 1e-12);
    }
  }
}

TEST(CameraTest, PixelToRayInvertsProject) {
  const CameraModel camera = DistortedCamera();
  const Eigen::Vector3d p(0.4, -0.3, 2.0);
  const Eigen::Vector3d ray = camera.PixelToRay(camera.Project(p));
  EXPECT_LT((ray - p / p.z()).norm(), 1e-10);
  EXPECT_NEAR(CameraModel::FromFieldOfView(1440, 1440, 90.0).fx, 720.0, 1e-9);
}

TEST(CameraTest, YamlRoundTrip) {
  const fs::path path = fs::temp_directory_path() / "yardstick_camera_test.yaml";
  const CameraModel camera = DistortedCamera();
  WriteCameraYaml(path, camera);
  const CameraModel read = ReadCameraYaml(path);
  EXPECT_EQ(read.width, camera.width);
  EXPECT_EQ(read.height, camera.height);
  EXPECT_DOUBLE_EQ(read.fx, camera.fx);
  EXPECT_DOUBLE_EQ(read.cy, camera.cy);
  for (int i = 0; i < 5; ++i) EXPECT_DOUBLE_EQ(read.distortion[i], camera.distortion[i]);
  fs::remove(path);
}

TEST(CameraTest, MalformedFilesNameTheField) {
  const fs::path path = fs::temp_directory_path() / "yardstick_camera_bad.yaml";
  {
    std::ofstream out(path);
    out << "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\ncamera_matrix: !!opencv-matrix\n  rows: 2\n  cols: "
           "2\n  dt: d\n  data: [1, 0, 0, 1]\n";
  }
  try {
    ReadCameraYaml(path);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("camera_matrix must be 3x3"), std::string::npos) << e.what();
  }
  {
    std::ofstream out(path);
    out << "%YAML:1.0\n---\nimage_width: 640\n";
  }
  try {
    ReadCameraYaml(path);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("image_height"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ReadCameraYaml("/nonexistent/camera.yaml"), InputError);
  fs::remove(path);
}

}  // namespace
}  // namespace yardstick
