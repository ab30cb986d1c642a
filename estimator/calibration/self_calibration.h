#pragma once

// Self-calibration from the flight (docs/design/best-estimator.md): every QR code is a planar
// target of known geometry seen in many frames with dozens of pattern points each, i.e. a
// calibration board. Their views give the intrinsics fx, fy, cx, cy, k1, k2 jointly with one
// pose per view (bundle adjustment in Ceres, Huber loss), the rolling shutter's readout and each
// sheet's curl, started from the better of the supplied camera and Zhang's closed form, with the
// intrinsics' 6x6 covariance. Pure: no images, no files. Ceres lives in the .cc only.

#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "core/camera.h"
#include "core/pose.h"

namespace yardstick {

// One view of a planar code of known geometry (its pose in the view is unknown): marker-frame
// points (z = 0) and their raw pixels. Every decoded code with pattern points is one, ground
// and inventory codes alike: the floor code alone is seen from one elevation over an orbit,
// which is degenerate for planar calibration (all its planes parallel), the upright codes are not.
struct CalibrationView {
  int frame_index = 0;
  std::vector<Eigen::Vector3d> object;
  std::vector<Eigen::Vector2d> image;
  // The camera's motion at the frame's time, in its own frame (rad/s, m/s), for the rolling
  // shutter: row r of H is exposed at (r / (H - 1) - 0.5) * readout_s from the frame time, when
  // a static point seen at p moves to p - dt (w x p + v). Zero when unknown.
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d linear_velocity = Eigen::Vector3d::Zero();
  // The printed sheet this view shows (views of one code share it), 0, 1, ...; its curl is
  // estimated (estimate_sheet_bend) as z = c x^2 / 2 in the marker frame, the cylinder of
  // core/bent_sheet.h to second order. -1: a rigid, flat target.
  int sheet = -1;
};

struct SelfCalibrationOptions {
  // Keyframes: at most this many views, evenly spaced over the usable ones in frame order (an
  // orbit's views spread over all its azimuths); 0 = every view.
  int max_views = 500;
  int min_views = 8;             // fewer usable views: status kTooFewViews
  int min_points_per_view = 12;  // a data-zone-only view (4 points) is not usable
  double huber_px = 1.0;         // Huber loss scale, raw pixels
  double outlier_sigmas = 5.0;   // after the first solve, residuals beyond this many robust sigmas drop
  int max_iterations = 100;
  // Multiplies sigma^2 (J^T J)^-1: a frame's pattern points share their grid-line fits, so
  // their errors are not independent (as for the pose covariance, docs/design/best-estimator.md).
  double covariance_scale = 1.5;
  // Rolling shutter: the readout time (first row to last, seconds), estimated jointly from the
  // views' motion when estimate_readout (readout_s is then the start), else held at readout_s.
  double readout_s = 0.0;
  bool estimate_readout = true;
  // Each sheet's curvature c (1/m) estimated with the intrinsics: labels and cardboard faces curl
  // (docs/field-model.md §5), and a curl shared by every code biases a flat-target calibration.
  bool estimate_sheet_bend = true;
  // The estimator adds the calibration's uncertainty to each located code's covariance
  // (estimate_stages.h, AddCalibrationCovariance): six more pose-and-ray passes.
  bool propagate = true;
  // A calibration whose focal length is less certain than this (relative sd) is not used: a
  // hurried board calibration is good to 0.5-3 % (docs/field-model.md §1), and a short flight
  // that cannot beat it would only add its own error (status kTooUncertain).
  double max_focal_sd_rel = 0.005;
  void Check() const;  // throws OptionError naming the field
};

enum class SelfCalibrationStatus {
  kOk,
  kTooFewViews,     // fewer than min_views views with min_points_per_view points
  kSolverFailed,    // Ceres failed or returned a non-finite camera
  kIllConditioned,  // the views do not determine the intrinsics (singular information)
  kTooUncertain,    // solved, but fx's sd exceeds max_focal_sd_rel: the supplied camera is kept
};
std::string_view ToString(SelfCalibrationStatus status);

// Intrinsics in the order of the covariance: fx, fy, cx, cy, k1, k2.
using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;
Vector6d IntrinsicsVector(const CameraModel& camera);
// `base` with the six of IntrinsicsVector replaced (p1 p2 k3 and the size kept).
CameraModel WithIntrinsics(const CameraModel& base, const Vector6d& intrinsics);

struct SelfCalibration {
  SelfCalibrationStatus status = SelfCalibrationStatus::kTooFewViews;
  CameraModel supplied;
  CameraModel camera;                      // calibrated (kOk, kTooUncertain); else the supplied one
  Matrix6d covariance = Matrix6d::Zero();  // of IntrinsicsVector(camera), when kOk
  bool started_from_zhang = false;         // Zhang's closed form gave the lower cost start
  int views_usable = 0;
  int views_used = 0;
  int points_used = 0;  // after the outlier pass
  int points_dropped = 0;
  double rms_supplied_px = 0.0;  // reprojection RMS with the supplied camera (poses refined)
  double rms_px = 0.0;           // ... with the calibrated camera
  double sigma_px = 0.0;         // robust residual sigma at the solution
  double readout_s = 0.0;        // the rolling shutter's readout at the solution
  double readout_sd_s = 0.0;     // its standard deviation (0 when held fixed)
  bool readout_estimated = false;
  std::vector<double> sheet_curvature_per_m;  // per sheet index (0 where not estimated or unseen)
  bool ok() const { return status == SelfCalibrationStatus::kOk; }
};

SelfCalibration SelfCalibrate(const std::vector<CalibrationView>& views, const CameraModel& supplied,
                              const SelfCalibrationOptions& options);

// Zhang's closed form (Zhang 2000, §3.1) from the views' homographies in raw pixels (distortion
// ignored): fx, fy, cx, cy with zero skew. False when the views do not determine them.
bool ZhangIntrinsics(const std::vector<CalibrationView>& views, CameraModel* camera);

}  // namespace yardstick
