#include "renderer/ground_truth.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/bent_sheet.h"
#include "core/geometry.h"
#include "core/marker_geometry.h"

namespace yardstick {
namespace {

constexpr double kNearM = 0.01;

std::array<Eigen::Vector3d, 4> ToWorld(const Pose& T_world_marker, const std::array<Eigen::Vector3d, 4>& points) {
  std::array<Eigen::Vector3d, 4> world;
  for (size_t i = 0; i < 4; ++i) world[i] = T_world_marker * points[i];
  return world;
}

// Flat marker-frame points onto the marker's (possibly bent) sheet; a flat sheet keeps them.
std::array<Eigen::Vector3d, 4> OnSheet(const MarkerSpec& marker, std::array<Eigen::Vector3d, 4> points) {
  for (Eigen::Vector3d& p : points) p = BendMarkerPoint(p, marker.side_m, marker.bend_deg, marker.qr.modules());
  return points;
}

}  // namespace

std::array<Eigen::Vector3d, 4> MarkerQuadInWorld(const MarkerSpec& marker) {
  return ToWorld(marker.T_world_marker, OnSheet(marker, QuadCornersInMarker(marker.side_m, marker.qr.modules())));
}

std::array<Eigen::Vector3d, 4> MarkerDataZoneInWorld(const MarkerSpec& marker) {
  return ToWorld(marker.T_world_marker, OnSheet(marker, DataZoneInMarker(marker.side_m, marker.qr.modules())));
}

Eigen::Vector2d ProjectAtOwnRow(const Eigen::Vector3d& point_world, const Pose& T_world_camera,
                                const PoseAtRow& pose_at_row, const CameraModel& camera, int iterations) {
  Eigen::Vector2d pixel = camera.Project(T_world_camera.inverse() * point_world);
  for (int i = 0; i < iterations && pixel.allFinite(); ++i) {
    const double row = std::clamp(pixel.y(), 0.0, std::max(0.0, camera.height - 1.0));
    const Eigen::Vector2d next = camera.Project(pose_at_row(row).inverse() * point_world);
    const bool converged = (next - pixel).norm() < 1e-9;
    pixel = next;
    if (converged) break;
  }
  return pixel;
}

MarkerView ProjectMarker(const MarkerSpec& marker, const Pose& T_world_camera, const CameraModel& camera,
                         const PoseAtRow* pose_at_row) {
  const Pose T_camera_marker = T_world_camera.inverse() * marker.T_world_marker;
  const std::array<Eigen::Vector3d, 4> quad = OnSheet(marker, QuadCornersInMarker(marker.side_m, marker.qr.modules()));
  const std::array<Eigen::Vector3d, 4> datazone = OnSheet(marker, DataZoneInMarker(marker.side_m, marker.qr.modules()));
  MarkerView view;
  const Eigen::Vector3d centre_camera = T_camera_marker.translation();
  view.distance_m = centre_camera.norm();
  const Eigen::Vector3d normal_camera = T_camera_marker.linear().col(2);
  const Eigen::Vector3d to_camera = -centre_camera;
  const double cosine =
      view.distance_m > 0 ? std::clamp(normal_camera.dot(to_camera) / view.distance_m, -1.0, 1.0) : 1.0;
  view.viewing_angle_deg = std::acos(cosine) * 180.0 / std::numbers::pi;
  view.facing = cosine > 0.0;
  view.in_front = true;
  for (const Eigen::Vector3d& p : quad) view.in_front = view.in_front && (T_camera_marker * p).z() > kNearM;
  if (!view.in_front) return view;
  const auto project = [&](const Eigen::Vector3d& point_marker) -> Eigen::Vector2d {
    if (pose_at_row == nullptr) return camera.Project(T_camera_marker * point_marker);
    return ProjectAtOwnRow(marker.T_world_marker * point_marker, T_world_camera, *pose_at_row, camera);
  };
  for (size_t i = 0; i < 4; ++i) {
    view.quad[i] = project(quad[i]);
    view.datazone[i] = project(datazone[i]);
  }
  view.centre = pose_at_row == nullptr ? camera.Project(centre_camera) : project(Eigen::Vector3d::Zero());
  double min_x = 1e300, max_x = -1e300, min_y = 1e300, max_y = -1e300;
  view.in_image = true;
  view.min_side_px = 1e300;
  for (size_t i = 0; i < 4; ++i) {
    const Eigen::Vector2d& q = view.quad[i];
    min_x = std::min(min_x, q.x());
    max_x = std::max(max_x, q.x());
    min_y = std::min(min_y, q.y());
    max_y = std::max(max_y, q.y());
    view.in_image =
        view.in_image && q.x() >= -0.5 && q.y() >= -0.5 && q.x() <= camera.width - 0.5 && q.y() <= camera.height - 0.5;
    view.min_side_px = std::min(view.min_side_px, (view.quad[(i + 1) % 4] - q).norm());
  }
  view.touches_image = max_x >= -0.5 && max_y >= -0.5 && min_x <= camera.width - 0.5 && min_y <= camera.height - 0.5;
  view.area_px = PolygonArea(view.quad);
  return view;
}

}  // namespace yardstick
