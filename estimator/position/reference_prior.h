#pragma once

// What one reference code cannot tell (docs/design/best-estimator.md): its surveyed position,
// yaw, tilt and printed size fix the world frame and the metric scale, so their tolerances move
// every located code together. As a prior they widen each code's covariance by the first-order
// effect of those tolerances at its offset from the reference code. Pure.

#include <string_view>

#include <Eigen/Core>

namespace yardstick {

struct ReferencePrior {
  double position_sd_m = 0.0;   // the reference code's x and y, each, as surveyed
  double height_sd_m = 0.0;     // its z
  double yaw_sd_deg = 0.0;      // its yaw about world z
  double tilt_sd_deg = 0.0;     // its tilt about a random horizontal axis (each axis sd / sqrt 2)
  double print_scale_sd = 0.0;  // relative size of the printed code (scales every offset from it)
  bool enabled() const;
  void Check() const;  // throws OptionError naming the field
};

// Tolerances of a typical survey (docs/field-model.md §4): tape or total station 5 mm, level 2 mm,
// yaw 1 deg, tilt 0.3 deg, print scale 1%.
ReferencePrior TypicalReferencePrior();

// `--reference-sd POS_M,HEIGHT_M,YAW_DEG,TILT_DEG,PRINT_SCALE` (five numbers; InputError
// naming the flag and the item otherwise; the ranges are Check()'s).
ReferencePrior ParseReferencePrior(std::string_view text);

// Covariance (m^2, world frame) a located code at `offset_m` from the reference code's centre
// inherits from the reference's tolerances.
Eigen::Matrix3d ReferencePriorCovariance(const ReferencePrior& prior, const Eigen::Vector3d& offset_m);

}  // namespace yardstick
