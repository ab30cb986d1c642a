#pragma once

// Nonlinear refinement of a marker pose by reprojection error in raw (distorted) pixels, with
// the camera's own distortion model and a robust (Huber) loss, started from IPPE; and its 6x6
// covariance. Ceres lives in the .cc only.
//
// Perturbation convention (also of the covariance): R = exp([w]x) R0, t = t0 + dt, w and dt
// in the camera frame, order (w, dt).

#include <vector>

#include <Eigen/Core>

#include "core/camera.h"
#include "core/pose.h"
#include "estimator/pose/rolling_shutter.h"

namespace yardstick {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

struct PoseRefinementOptions {
  double huber_px = 1.0;    // Huber loss scale, raw pixels
  int max_iterations = 20;  // 0: no refinement, only the covariance at the initial pose
  void Check() const;       // throws InputError naming the field
};

struct PoseRefinement {
  bool ok = false;  // false: the solver failed or the result is not finite (the initial pose stays)
  Pose T_camera_marker = Pose::Identity();
  // (J^T J)^-1 at the result, unscaled: multiply by the pixel variance (e.g. chi2 / dof, pooled
  // over frames, which is better determined than one frame's 2n - 6 degrees of freedom).
  Matrix6d information_inverse = Matrix6d::Zero();
  double chi2_px2 = 0.0;  // sum of squared raw-pixel residuals at the result
  int dof = 0;            // 2n - 6
  double rms_px = 0.0;
};

// With an active `rolling_shutter`, each point is projected from where the camera was when its
// detected row was exposed (rolling_shutter.h), and the pose is the camera's at the frame time.
PoseRefinement RefineMarkerPose(const std::vector<Eigen::Vector3d>& object_points,
                                const std::vector<Eigen::Vector2d>& raw_pixels, const CameraModel& camera,
                                const Pose& initial_T_camera_marker, const PoseRefinementOptions& options,
                                const RollingShutterMotion& rolling_shutter = {});

// Raw pixel of a camera-frame point and its 2x3 Jacobian (the camera's distortion included).
Eigen::Vector2d ProjectWithJacobian(const CameraModel& camera, const Eigen::Vector3d& point_camera,
                                    Eigen::Matrix<double, 2, 3>* jacobian);

}  // namespace yardstick
