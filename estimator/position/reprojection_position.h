#pragma once

// An inventory code's world position by minimising the reprojection error of its centre over
// all kept frames (Ceres, Huber loss), started from the O(n) ray estimate, with a 3x3
// covariance that carries each frame's ground-code pose uncertainty: each observation's
// residual is whitened by its own 2x2 covariance sigma_c^2 I + J_pose Sigma_pose J_pose^T.
// sigma_c (the centre's pixel noise) is calibrated on the data: chosen so that the whitened
// chi-square equals its degrees of freedom. Observations may also carry the distance to the
// code from its own PnP (--fuse-code-pose), a residual of its own. Ceres lives in the .cc only.

#include <vector>

#include <Eigen/Core>

#include "core/camera.h"
#include "core/pose.h"
#include "estimator/pose/pose_refinement.h"

namespace yardstick {

struct PositionObservation {
  Pose T_camera_world = Pose::Identity();           // the frame's camera pose
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();  // raw pixel of the code's centre
  // Covariance of the pose perturbation (pose_refinement.h convention) of T_camera_marker,
  // where T_camera_world = T_camera_marker T_marker_world; zero when unknown.
  Matrix6d pose_covariance = Matrix6d::Zero();
  Pose T_marker_world = Pose::Identity();
  double timestamp_s = 0.0;  // frame time, for the correlation of pose errors between frames
  // The code's own pose (its size known): camera-to-centre distance and its standard deviation,
  // metres; range_sigma_m 0 = no range. Its direction duplicates the centre pixel, so only the
  // distance is used.
  double range_m = 0.0;
  double range_sigma_m = 0.0;
};

struct ReprojectionPositionOptions {
  double huber = 2.5;  // Huber scale on the whitened residual (standard deviations)
  int max_iterations = 25;
  double min_sigma_px = 0.02;  // floor of the calibrated centre noise
  // Scale the covariance by the residuals' autocorrelation over the frame sequence
  // (1 + 2 sum_k rho_k): neighbouring frames share errors, so n frames are worth fewer.
  bool correlation_inflation = true;
  int max_lag = 30;
  // The pose covariances handed in are sigma^2 (J^T J)^-1 with the pattern points taken as
  // independent; they are not (points on one grid line share its fit), so that is too small.
  // Scaled by this factor. Calibrated on runs apart from those scored (docs/design/best-estimator.md).
  double pose_covariance_scale = 1.5;
  // Ground-code pose errors of frames t apart are correlated exp(-|t| / this): the same code seen
  // from nearly the same place errs the same way, so 300 frames of a slow flight are worth far
  // fewer than 300 independent ones. 0: independent per frame. Calibrated as the scale.
  double pose_correlation_time_s = 0.1;
  // The variance of an observation's range_sigma_m is scaled by this: the code's own PnP shares
  // the pattern points' correlated errors, and its distance errs slightly more (calibrated as
  // the scale above).
  double range_variance_scale = 3.0;
  // Consensus beyond DBSCAN and Huber (--consensus): after the solve, a frame whose whitened
  // centre residual exceeds this chi-square (2 dof) is dropped and the position solved again,
  // up to 3 times. The centre noise for the test is calibrated on the median residual, so
  // the outliers themselves do not widen it. 0 = off; 13.82 is the 99.9% point.
  double consensus_chi2 = 0.0;
  void Check() const;  // throws InputError naming the field
};

struct ReprojectionPositionResult {
  bool valid = false;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  double sigma_px = 0.0;   // calibrated centre noise
  double inflation = 1.0;  // the autocorrelation factor applied
  double rms_px = 0.0;     // raw-pixel RMS residual
  int observations = 0;
  int rejected = 0;  // observations dropped by the consensus
};

// Observations in frame order (the autocorrelation reads them as a sequence).
ReprojectionPositionResult EstimatePositionByReprojection(const std::vector<PositionObservation>& observations,
                                                          const CameraModel& camera, const Eigen::Vector3d& initial,
                                                          const ReprojectionPositionOptions& options);

}  // namespace yardstick
