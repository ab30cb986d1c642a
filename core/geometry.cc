#include "core/geometry.h"

#include <cmath>
#include <stdexcept>

#include <Eigen/Geometry>

namespace yardstick {
namespace {

double X(const Eigen::Vector2d& p) { return p.x(); }
double Y(const Eigen::Vector2d& p) { return p.y(); }
double X(const cv::Point2d& p) { return p.x; }
double Y(const cv::Point2d& p) { return p.y; }

template <typename Point>
double TwiceSignedArea(std::span<const Point> polygon) {
  const size_t n = polygon.size();
  double twice = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const Point& a = polygon[i];
    const Point& b = polygon[(i + 1) % n];
    twice += X(a) * Y(b) - X(b) * Y(a);
  }
  return twice;
}

}  // namespace

double SignedPolygonArea(std::span<const Eigen::Vector2d> polygon) { return 0.5 * TwiceSignedArea(polygon); }
double SignedPolygonArea(std::span<const cv::Point2d> polygon) { return 0.5 * TwiceSignedArea(polygon); }
double PolygonArea(std::span<const Eigen::Vector2d> polygon) { return std::abs(TwiceSignedArea(polygon)) / 2.0; }
double PolygonArea(std::span<const cv::Point2d> polygon) { return std::abs(TwiceSignedArea(polygon)) / 2.0; }

Pose LookAtPose(const Eigen::Vector3d& position, const Eigen::Vector3d& target) {
  const Eigen::Vector3d forward = target - position;
  if (forward.norm() < 1e-9) throw std::invalid_argument("LookAtPose: position and target coincide");
  const Eigen::Vector3d z = forward.normalized();
  Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ());
  if (x.norm() < 1e-6) {
    // Straight up or down: keep the image's up along world +y.
    x = z.cross(Eigen::Vector3d::UnitY());
  }
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  Pose pose = Pose::Identity();
  pose.linear().col(0) = x;
  pose.linear().col(1) = y;
  pose.linear().col(2) = z;
  pose.translation() = position;
  return pose;
}

}  // namespace yardstick
