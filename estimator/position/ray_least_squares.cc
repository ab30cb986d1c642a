#include "estimator/position/ray_least_squares.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Eigenvalues>

#include "core/error.h"

namespace yardstick {

void RayLeastSquaresOptions::Check() const {
  if (iterations < 0 || iterations > 100) {
    throw InputError("ray least squares: iterations = " + std::to_string(iterations) + " must lie in [0, 100]");
  }
  if (!std::isfinite(huber_k)) throw InputError("ray least squares: huber_k must be finite");
  if (!(min_eigen_ratio > 0.0 && min_eigen_ratio < 1.0)) {
    throw InputError("ray least squares: min_eigen_ratio = " + std::to_string(min_eigen_ratio) + " must lie in (0, 1)");
  }
}

namespace {

struct Normal {
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
};

Normal Accumulate(const std::vector<Ray>& rays, const std::vector<double>& w) {
  Normal n;
  for (size_t i = 0; i < rays.size(); ++i) {
    if (!(w[i] > 0.0)) continue;
    const Eigen::Vector3d& d = rays[i].direction;
    const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - d * d.transpose();
    n.A += w[i] * P;
    n.b += w[i] * (P * rays[i].origin);
  }
  return n;
}

bool Solve(const Normal& n, double min_ratio, Eigen::Vector3d& x, Eigen::Matrix3d& A_inv) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(n.A);
  if (eig.info() != Eigen::Success) return false;
  const Eigen::Vector3d ev = eig.eigenvalues();  // ascending
  if (!(ev(2) > 0.0) || !(ev(0) > min_ratio * ev(2))) return false;
  A_inv = eig.eigenvectors() * ev.cwiseInverse().asDiagonal() * eig.eigenvectors().transpose();
  x = A_inv * n.b;
  return x.allFinite() && A_inv.allFinite();
}

}  // namespace

RayLeastSquaresResult NearestPointToRays(const std::vector<Ray>& rays, const RayLeastSquaresOptions& options) {
  options.Check();
  RayLeastSquaresResult result;
  const size_t n = rays.size();
  result.rays = static_cast<int>(n);
  if (n < 2) return result;
  std::vector<double> w(n, 1.0);
  Eigen::Vector3d x;
  Eigen::Matrix3d A_inv;
  if (!Solve(Accumulate(rays, w), options.min_eigen_ratio, x, A_inv)) return result;

  std::vector<double> angle(n), range(n), sorted;
  auto residuals = [&] {
    for (size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d v = x - rays[i].origin;
      const double along = rays[i].direction.dot(v);
      const double across = (v - along * rays[i].direction).norm();
      // A point behind a ray's origin is as far off as its distance: treat it as range |v|.
      range[i] = std::max(along > 0.0 ? along : v.norm(), 1e-9);
      angle[i] = std::atan2(across, along);  // in [0, pi]
    }
  };
  for (int pass = 0; pass < options.iterations; ++pass) {
    residuals();
    double scale = 0.0;
    if (options.huber_k > 0.0) {
      sorted = angle;
      std::nth_element(sorted.begin(), sorted.begin() + n / 2, sorted.end());
      // Median of |e| of a 2-D Gaussian residual (Rayleigh) is sigma * sqrt(2 ln 2).
      scale = sorted[n / 2] / std::sqrt(2.0 * std::log(2.0));
    }
    for (size_t i = 0; i < n; ++i) {
      double huber = 1.0;
      if (scale > 0.0 && angle[i] > options.huber_k * scale) huber = options.huber_k * scale / angle[i];
      w[i] = huber / (range[i] * range[i]);
    }
    Eigen::Vector3d next;
    if (!Solve(Accumulate(rays, w), options.min_eigen_ratio, next, A_inv)) return result;
    x = next;
  }
  residuals();
  // Weighted residual variance per component: each ray leaves 2 residual components.
  double chi2 = 0.0, used = 0.0, sum_sq = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d v = x - rays[i].origin;
    const Eigen::Vector3d perp = v - rays[i].direction.dot(v) * rays[i].direction;
    chi2 += w[i] * perp.squaredNorm();
    used += w[i] > 0.0;
    sum_sq += angle[i] * angle[i];
  }
  const double dof = 2.0 * used - 3.0;
  const double sigma2 = dof > 0.0 ? chi2 / dof : 0.0;
  result.position = x;
  result.covariance = sigma2 * A_inv;
  result.rms_angle_rad = std::sqrt(sum_sq / static_cast<double>(n));
  result.valid = result.position.allFinite() && result.covariance.allFinite();
  if (!result.valid) {
    result.position.setZero();
    result.covariance.setZero();
  }
  return result;
}

}  // namespace yardstick
