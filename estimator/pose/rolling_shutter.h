#pragma once

// A rolling-shutter frame's time per row and the camera's motion over its readout, for poses
// and rays that see each point from where the camera was when its row was exposed
// (docs/design/best-estimator.md, "Rolling-shutter-aware poses and rays"). Pure.
//
// Row r (0 = top) of an H-row frame is exposed at (r / (H - 1) - 0.5) * readout_s from the frame
// time (the centre row's), the renderer's convention (docs/field-model.md §2). The motion is
// constant over one frame: angular velocity w and linear velocity v, both in the camera's own
// frame at the frame time, so the camera at frame time + dt is
//   R(dt) = R0 exp(dt [w]x),   C(dt) = C0 + dt R0 v,
// and a static point seen at p (camera frame, frame time) is at p - dt (w x p + v) to first order.

#include <Eigen/Core>

#include "core/pose.h"

namespace yardstick {

struct RollingShutterMotion {
  double readout_s = 0.0;                                      // first row to last; 0: a global shutter (or unknown)
  int image_height = 0;                                        // rows
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  // rad/s, camera frame
  Eigen::Vector3d linear_velocity = Eigen::Vector3d::Zero();   // m/s, camera frame

  bool active() const { return readout_s > 0.0 && image_height > 1; }
  // Exposure time of raw pixel row `row` from the frame time (0 when not active).
  double RowTime(double row) const;
};

// p - dt (w x p + v): a camera-frame point at the frame time, as the camera sees it at dt.
Eigen::Vector3d PointAtTime(const RollingShutterMotion& motion, const Eigen::Vector3d& p_camera, double dt);

// The camera's pose at frame time + dt (exact for the constant-velocity model above).
Pose CameraPoseAtTime(const Pose& T_world_camera, const RollingShutterMotion& motion, double dt);

}  // namespace yardstick
