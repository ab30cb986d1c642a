#include "renderer/gl/gl_projection.h"

#include <Eigen/Geometry>

namespace yardstick {

Eigen::Matrix4d GlProjectionFromCamera(const CameraModel& camera, double near_m) {
  const double w = camera.width, h = camera.height;
  // x_ndc = 2 (u + 0.5) / W - 1 with u = fx X / Z + cx; likewise y with v (no sign flip: rows
  // of the window are rows of the image).
  Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
  p(0, 0) = 2.0 * camera.fx / w;
  p(0, 2) = 2.0 * (camera.cx + 0.5) / w - 1.0;
  p(1, 1) = 2.0 * camera.fy / h;
  p(1, 2) = 2.0 * (camera.cy + 0.5) / h - 1.0;
  p(2, 3) = near_m;  // z_ndc = near / Z: 1 at the near plane, 0 at infinity
  p(3, 2) = 1.0;     // w_clip = Z
  return p;
}

Eigen::Vector3d GlWindowFromCamera(const Eigen::Matrix4d& projection, const CameraModel& camera,
                                   const Eigen::Vector3d& point_camera) {
  const Eigen::Vector4d clip = projection * point_camera.homogeneous();
  const Eigen::Vector3d ndc = clip.head<3>() / clip.w();
  return {(ndc.x() + 1.0) * 0.5 * camera.width, (ndc.y() + 1.0) * 0.5 * camera.height, ndc.z()};
}

}  // namespace yardstick
