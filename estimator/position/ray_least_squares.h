#pragma once

// The O(n) alternative to the paper's pair step: the weighted least-squares point nearest to
// all rays, sum_i w_i (I - d_i d_i^T) x = sum_i w_i (I - d_i d_i^T) o_i, with its 3x3
// covariance. Iterated a few times so each ray is weighted by 1 / range^2 (its angular error
// becomes the residual, as a pixel error would) times a Huber weight against outliers.

#include <vector>

#include <Eigen/Core>

#include "estimator/position/triangulation.h"

namespace yardstick {

struct RayLeastSquaresOptions {
  // Reweighting passes after the unweighted first solve (1 / range^2 and Huber).
  int iterations = 4;
  // Huber threshold in robust standard deviations of the angular residual; <= 0: no Huber.
  double huber_k = 2.5;
  // A x = b is degenerate when A's smallest eigenvalue is below this share of its largest
  // (all rays parallel, or a single ray).
  double min_eigen_ratio = 1e-12;
  // Throws InputError naming the bad field.
  void Check() const;
};

struct RayLeastSquaresResult {
  bool valid = false;  // false: fewer than 2 rays or degenerate geometry
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  // sigma^2 A^-1, sigma^2 the weighted residual variance (2n - 3 degrees of freedom): the
  // scatter of the rays themselves sets the scale, pose and pixel errors alike.
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  double rms_angle_rad = 0.0;  // RMS angular residual of the rays at the solution
  int rays = 0;
};

// O(n) per pass, no allocation beyond one weight per ray. Deterministic.
RayLeastSquaresResult NearestPointToRays(const std::vector<Ray>& rays, const RayLeastSquaresOptions& options = {});

}  // namespace yardstick
