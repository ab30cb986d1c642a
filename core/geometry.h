#pragma once

// Plane and pose geometry that the generator, renderer, detector and estimator share: one copy
// each of applying a homography, the shoelace area and the look-at camera pose.

#include <span>

#include <Eigen/Core>
#include <opencv2/core/matx.hpp>
#include <opencv2/core/types.hpp>

#include "core/pose.h"

namespace yardstick {

// h * (x, y, 1), dehomogenised. Two spellings for the two point types the callers hold; they
// are not one template because OpenCV's and Eigen's products sum in different orders, and
// each caller's bits stay as they were.
inline cv::Point2d ApplyHomography(const cv::Matx33d& h, const cv::Point2d& p) {
  const cv::Vec3d q = h * cv::Vec3d(p.x, p.y, 1.0);
  return {q[0] / q[2], q[1] / q[2]};
}
inline Eigen::Vector2d ApplyHomography(const Eigen::Matrix3d& h, const Eigen::Vector2d& p) {
  return (h * p.homogeneous()).hnormalized();
}

// Shoelace area of a simple polygon, vertices in order. Signed: positive when the vertices run
// counter-clockwise in a y-up frame, which is clockwise on screen (image rows down).
double SignedPolygonArea(std::span<const Eigen::Vector2d> polygon);
double SignedPolygonArea(std::span<const cv::Point2d> polygon);
// The absolute value.
double PolygonArea(std::span<const Eigen::Vector2d> polygon);
double PolygonArea(std::span<const cv::Point2d> polygon);

// T_world_camera of a camera at `position` looking at `target`: optical axis (z) towards the
// target, image x to the right and image y down, with the image's up as close to world +z as
// the view allows (along world +y when looking straight up or down). Throws
// std::invalid_argument when position and target coincide.
Pose LookAtPose(const Eigen::Vector3d& position, const Eigen::Vector3d& target);

}  // namespace yardstick
