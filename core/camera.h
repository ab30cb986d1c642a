#pragma once

#include <array>
#include <filesystem>

#include <Eigen/Core>

namespace yardstick {

// Pinhole camera with OpenCV's distortion model (k1 k2 p1 p2 k3). Pixels follow OpenCV's
// convention: the centre of the top-left pixel is (0, 0). Camera axes: x right, y down, z forward.
struct CameraModel {
  int width = 1440;
  int height = 1440;
  double fx = 1000.0;
  double fy = 1000.0;
  double cx = 719.5;
  double cy = 719.5;
  std::array<double, 5> distortion = {0, 0, 0, 0, 0};  // k1 k2 p1 p2 k3

  bool HasDistortion() const;
  // Normalised image coordinates (x/z, y/z) to distorted normalised coordinates.
  Eigen::Vector2d Distort(const Eigen::Vector2d& normalised) const;
  // Inverse of Distort by fixed-point iteration (as cv::undistortPoints does).
  Eigen::Vector2d Undistort(const Eigen::Vector2d& distorted_normalised) const;
  // Point in the camera frame to (distorted) pixel coordinates. Requires z > 0.
  Eigen::Vector2d Project(const Eigen::Vector3d& point_camera) const;
  // Pixel (distorted) to the unit-depth ray (x, y, 1) in the camera frame.
  Eigen::Vector3d PixelToRay(const Eigen::Vector2d& pixel) const;

  // Horizontal field of view in degrees to fx (square pixels, centred principal point).
  static CameraModel FromFieldOfView(int width, int height, double horizontal_fov_deg);

  // Throws InputError naming the bad field.
  void Check() const;
};

// camera.yaml in OpenCV FileStorage: image_width, image_height, camera_matrix (3x3),
// distortion_coefficients (1x5). Throws InputError naming the file and field.
CameraModel ReadCameraYaml(const std::filesystem::path& path);
void WriteCameraYaml(const std::filesystem::path& path, const CameraModel& camera);

}  // namespace yardstick
