#include "estimator/pose/rolling_shutter.h"

#include <Eigen/Geometry>

namespace yardstick {

double RollingShutterMotion::RowTime(double row) const {
  if (!active()) return 0.0;
  return readout_s * (row / (image_height - 1) - 0.5);
}

Eigen::Vector3d PointAtTime(const RollingShutterMotion& motion, const Eigen::Vector3d& p_camera, double dt) {
  return p_camera - dt * (motion.angular_velocity.cross(p_camera) + motion.linear_velocity);
}

Pose CameraPoseAtTime(const Pose& T_world_camera, const RollingShutterMotion& motion, double dt) {
  Pose out = T_world_camera;
  const double angle = dt * motion.angular_velocity.norm();
  if (angle != 0.0) {
    out.linear() =
        T_world_camera.linear() * Eigen::AngleAxisd(angle, motion.angular_velocity.normalized()).toRotationMatrix();
  }
  out.translation() += dt * (T_world_camera.linear() * motion.linear_velocity);
  return out;
}

}  // namespace yardstick
