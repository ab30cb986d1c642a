#include "estimator/position/reprojection_position.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <ceres/ceres.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "core/error.h"
#include "estimator/pose/camera_projection.h"

namespace yardstick {

void ReprojectionPositionOptions::Check() const {
  if (!(huber > 0.0) || !std::isfinite(huber)) throw InputError("reprojection position: huber must be positive");
  if (max_iterations < 1) throw InputError("reprojection position: max_iterations must be >= 1");
  if (!(min_sigma_px > 0.0)) throw InputError("reprojection position: min_sigma_px must be positive");
  if (max_lag < 0) throw InputError("reprojection position: max_lag must be >= 0");
  if (!(consensus_chi2 >= 0.0) || !std::isfinite(consensus_chi2)) {
    throw InputError("reprojection position: consensus_chi2 must be >= 0");
  }
  if (!(pose_covariance_scale > 0.0) || !std::isfinite(pose_covariance_scale)) {
    throw InputError("reprojection position: pose_covariance_scale must be positive");
  }
  if (!(range_variance_scale > 0.0) || !std::isfinite(range_variance_scale)) {
    throw InputError("reprojection position: range_variance_scale must be positive");
  }
  if (!(pose_correlation_time_s >= 0.0) || !std::isfinite(pose_correlation_time_s)) {
    throw InputError("reprojection position: pose_correlation_time_s must be >= 0");
  }
}

namespace {

// Whitened reprojection residual of a world point in one frame.
struct CentreCost {
  CentreCost(const CameraModel& camera, const Pose& T_camera_world, const Eigen::Vector2d& pixel,
             const Eigen::Matrix2d& sqrt_information)
      : camera(camera),
        R(T_camera_world.linear()),
        t(T_camera_world.translation()),
        pixel(pixel),
        L(sqrt_information) {}
  template <typename T>
  bool operator()(const T* X, T* residual) const {
    T p[3];
    for (int r = 0; r < 3; ++r) p[r] = T(R(r, 0)) * X[0] + T(R(r, 1)) * X[1] + T(R(r, 2)) * X[2] + T(t(r));
    if (!(p[2] > T(0.0))) return false;
    T q[2];
    internal::ProjectPoint(camera, p, q);
    const T e0 = q[0] - T(pixel.x()), e1 = q[1] - T(pixel.y());
    residual[0] = T(L(0, 0)) * e0 + T(L(0, 1)) * e1;
    residual[1] = T(L(1, 0)) * e0 + T(L(1, 1)) * e1;
    return true;
  }
  const CameraModel& camera;
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
  Eigen::Vector2d pixel;
  Eigen::Matrix2d L;
};

// Whitened distance residual: |camera-frame point| against the code's own PnP distance.
struct RangeCost {
  RangeCost(const Pose& T_camera_world, double range_m, double sigma_m)
      : R(T_camera_world.linear()), t(T_camera_world.translation()), range_m(range_m), sigma_m(sigma_m) {}
  template <typename T>
  bool operator()(const T* X, T* residual) const {
    T p[3];
    for (int r = 0; r < 3; ++r) p[r] = T(R(r, 0)) * X[0] + T(R(r, 1)) * X[1] + T(R(r, 2)) * X[2] + T(t(r));
    residual[0] = (ceres::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]) - T(range_m)) / T(sigma_m);
    return true;
  }
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
  double range_m;
  double sigma_m;
};

struct Linearised {
  bool ok = false;
  Eigen::Matrix<double, 2, 6> J_pose;
  Eigen::Vector2d residual;         // raw pixels
  Eigen::Matrix<double, 2, 3> J_X;  // d pixel / d X_world
  Eigen::Matrix2d pose_part;        // J_pose Sigma_pose J_pose^T
  // The distance residual, when the observation has one: d range / d X, d range / d pose, and
  // its total variance (own noise + pose part).
  bool has_range = false;
  Eigen::RowVector3d J_range_X = Eigen::RowVector3d::Zero();
  Eigen::Matrix<double, 1, 6> J_range_pose = Eigen::Matrix<double, 1, 6>::Zero();
  double range_residual = 0.0;
  double range_variance = 0.0;
};

Linearised Linearise(const PositionObservation& o, const CameraModel& camera, const Eigen::Vector3d& X,
                     double pose_covariance_scale, double range_variance_scale) {
  Linearised l;
  const Eigen::Vector3d pc = o.T_camera_world * X;
  if (!(pc.z() > 0.0)) return l;
  Eigen::Matrix<double, 2, 3> J_point;
  l.residual = ProjectWithJacobian(camera, pc, &J_point) - o.pixel;
  l.J_X = J_point * o.T_camera_world.linear();
  // X in the marker frame is fixed; X_camera = R X_m + t with R = exp(w) R0: d/dw = -[R0 X_m]x.
  const Pose T_camera_marker = o.T_camera_world * o.T_marker_world.inverse(Eigen::Isometry);
  const Eigen::Vector3d Rx = pc - T_camera_marker.translation();
  Eigen::Matrix<double, 3, 6> d_point;
  d_point << 0, Rx.z(), -Rx.y(), 1, 0, 0,  //
      -Rx.z(), 0, Rx.x(), 0, 1, 0,         //
      Rx.y(), -Rx.x(), 0, 0, 0, 1;
  const Eigen::Matrix<double, 2, 6> J_pose = J_point * d_point;
  l.pose_part = pose_covariance_scale * J_pose * o.pose_covariance * J_pose.transpose();
  l.J_pose = J_pose;
  l.ok = l.residual.allFinite() && l.J_X.allFinite() && l.pose_part.allFinite();
  if (o.range_sigma_m > 0.0 && o.range_m > 0.0) {
    const Eigen::RowVector3d u = pc.normalized().transpose();
    l.J_range_X = u * o.T_camera_world.linear();
    l.J_range_pose = u * d_point;
    l.range_residual = pc.norm() - o.range_m;
    l.range_variance = range_variance_scale * o.range_sigma_m * o.range_sigma_m +
                       pose_covariance_scale * (l.J_range_pose * o.pose_covariance * l.J_range_pose.transpose())(0, 0);
    l.has_range = l.J_range_X.allFinite() && std::isfinite(l.range_residual) && l.range_variance > 0.0;
  }
  return l;
}

double Chi2(const std::vector<Linearised>& lin, double sigma2) {
  double chi2 = 0.0;
  for (const Linearised& l : lin) {
    if (!l.ok) continue;
    const Eigen::Matrix2d S = sigma2 * Eigen::Matrix2d::Identity() + l.pose_part;
    chi2 += l.residual.dot(S.ldlt().solve(l.residual));
  }
  return chi2;
}

// sigma_c^2 >= floor with chi2(sigma_c^2) = dof (chi2 decreases in sigma^2): bisection on a log scale.
double CalibrateSigma2(const std::vector<Linearised>& lin, double dof, double floor2) {
  if (Chi2(lin, floor2) <= dof) return floor2;
  double lo = floor2, hi = std::max(1.0, floor2);
  while (Chi2(lin, hi) > dof && hi < 1e8) hi *= 4.0;
  for (int i = 0; i < 50; ++i) {
    const double mid = std::sqrt(lo * hi);
    (Chi2(lin, mid) > dof ? lo : hi) = mid;
  }
  return hi;
}

// Whitened squared centre residual of one observation.
double WhitenedChi2(const Linearised& l, double sigma2) {
  const Eigen::Matrix2d S = sigma2 * Eigen::Matrix2d::Identity() + l.pose_part;
  return l.residual.dot(S.ldlt().solve(l.residual));
}

// sigma_c^2 >= floor with the median whitened residual at the chi-square (2 dof) median, 1.386:
// a noise level the outliers do not set.
double CalibrateSigma2OnMedian(const std::vector<Linearised>& lin, double floor2) {
  const auto median_at = [&](double sigma2) {
    std::vector<double> r2;
    for (const Linearised& l : lin) {
      if (l.ok) r2.push_back(WhitenedChi2(l, sigma2));
    }
    if (r2.empty()) return 0.0;
    std::nth_element(r2.begin(), r2.begin() + r2.size() / 2, r2.end());
    return r2[r2.size() / 2];
  };
  constexpr double kChi2Median2Dof = 1.386;
  if (median_at(floor2) <= kChi2Median2Dof) return floor2;
  double lo = floor2, hi = std::max(1.0, floor2);
  while (median_at(hi) > kChi2Median2Dof && hi < 1e8) hi *= 4.0;
  for (int i = 0; i < 50; ++i) {
    const double mid = std::sqrt(lo * hi);
    (median_at(mid) > kChi2Median2Dof ? lo : hi) = mid;
  }
  return hi;
}

bool Solve(const std::vector<PositionObservation>& obs, const std::vector<Linearised>& lin, const CameraModel& camera,
           double sigma2, const ReprojectionPositionOptions& options, Eigen::Vector3d& X) {
  ceres::Problem::Options problem_options;
  ceres::Problem problem(problem_options);
  double x[3] = {X.x(), X.y(), X.z()};
  int blocks = 0;
  for (size_t i = 0; i < obs.size(); ++i) {
    if (!lin[i].ok) continue;
    const Eigen::Matrix2d S = sigma2 * Eigen::Matrix2d::Identity() + lin[i].pose_part;
    // S^-1 = L^T L with L = chol(S)^-1 (lower): whitened residual L e.
    const Eigen::Matrix2d chol = S.llt().matrixL();
    const Eigen::Matrix2d L = chol.inverse();
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<CentreCost, 2, 3>(
                                 new CentreCost(camera, obs[i].T_camera_world, obs[i].pixel, L)),
                             new ceres::HuberLoss(options.huber), x);
    if (lin[i].has_range) {
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<RangeCost, 1, 3>(new RangeCost(
                                   obs[i].T_camera_world, obs[i].range_m, std::sqrt(lin[i].range_variance))),
                               new ceres::HuberLoss(options.huber), x);
    }
    ++blocks;
  }
  if (blocks < 2) return false;
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::DENSE_QR;
  solver.max_num_iterations = options.max_iterations;
  solver.num_threads = 1;
  solver.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);
  if (!summary.IsSolutionUsable()) return false;
  const Eigen::Vector3d next(x[0], x[1], x[2]);
  if (!next.allFinite()) return false;
  X = next;
  return true;
}

std::vector<Linearised> LineariseAll(const std::vector<PositionObservation>& obs, const CameraModel& camera,
                                     const Eigen::Vector3d& X, double pose_covariance_scale,
                                     double range_variance_scale) {
  std::vector<Linearised> lin;
  lin.reserve(obs.size());
  for (const PositionObservation& o : obs)
    lin.push_back(Linearise(o, camera, X, pose_covariance_scale, range_variance_scale));
  return lin;
}

}  // namespace

ReprojectionPositionResult EstimatePositionByReprojection(const std::vector<PositionObservation>& obs,
                                                          const CameraModel& camera, const Eigen::Vector3d& initial,
                                                          const ReprojectionPositionOptions& options) {
  options.Check();
  ReprojectionPositionResult result;
  result.observations = static_cast<int>(obs.size());
  if (obs.size() < 2 || !initial.allFinite()) return result;
  Eigen::Vector3d X = initial;
  const double floor2 = options.min_sigma_px * options.min_sigma_px;
  std::vector<char> rejected(obs.size(), 0);
  const auto linearise = [&](const Eigen::Vector3d& at) {
    std::vector<Linearised> lin =
        LineariseAll(obs, camera, at, options.pose_covariance_scale, options.range_variance_scale);
    for (size_t i = 0; i < lin.size(); ++i) lin[i].ok = lin[i].ok && !rejected[i];
    return lin;
  };
  const auto count_used = [](const std::vector<Linearised>& lin) {
    int used = 0;
    for (const Linearised& l : lin) used += l.ok;
    return used;
  };
  // Calibrate sigma_c at the start, solve, recalibrate at the solution and solve again.
  double sigma2 = 0.25;
  for (int round = 0; round < 2; ++round) {
    std::vector<Linearised> lin = linearise(X);
    const int used = count_used(lin);
    if (used < 2) return result;
    sigma2 = CalibrateSigma2(lin, 2.0 * used - 3.0, floor2);
    if (!Solve(obs, lin, camera, sigma2, options, X)) return result;
  }
  if (options.consensus_chi2 > 0.0) {
    for (int pass = 0; pass < 3; ++pass) {
      const std::vector<Linearised> lin = linearise(X);
      const double robust_sigma2 = CalibrateSigma2OnMedian(lin, floor2);
      int dropped = 0;
      for (size_t i = 0; i < lin.size(); ++i) {
        if (lin[i].ok && WhitenedChi2(lin[i], robust_sigma2) > options.consensus_chi2) {
          rejected[i] = 1;
          ++dropped;
        }
      }
      if (dropped == 0) break;
      result.rejected += dropped;
      std::vector<Linearised> kept = linearise(X);
      const int used = count_used(kept);
      if (used < 2) return result;
      sigma2 = CalibrateSigma2(kept, 2.0 * used - 3.0, floor2);
      if (!Solve(obs, kept, camera, sigma2, options, X)) return result;
    }
  }
  std::vector<Linearised> lin = linearise(X);
  const int used = count_used(lin);
  if (used < 2) return result;
  sigma2 = CalibrateSigma2(lin, 2.0 * used - 3.0, floor2);

  Eigen::Matrix3d information = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d centre_part = Eigen::Matrix3d::Zero();  // sum J^T W sigma_c^2 W J
  // Pose-error part of sum_i J_i^T W_i e_i over frames: b_i = J^T W J_pose L_pose (3 x 6), pose
  // errors of frames i, j correlated rho_ij = exp(-|t_i - t_j| / tau). The double sum runs in
  // O(n) with a running sum of the earlier b_j, decayed between frames (observations are in
  // frame order).
  Eigen::Matrix3d pose_part = Eigen::Matrix3d::Zero();
  // Column 7: the code's own distance noise, correlated over time the same way (the same code
  // seen from nearly the same place), independent of the pose errors.
  Eigen::Matrix<double, 3, 7> earlier = Eigen::Matrix<double, 3, 7>::Zero();  // sum_j<i rho_ij b_j
  double previous_t = 0.0;
  bool any_earlier = false;
  std::vector<Eigen::Vector2d> whitened;
  double sum_sq = 0.0;
  for (size_t i = 0; i < lin.size(); ++i) {
    const Linearised& l = lin[i];
    if (!l.ok) continue;
    const Eigen::Matrix2d S = sigma2 * Eigen::Matrix2d::Identity() + l.pose_part;
    const Eigen::Matrix2d S_inv = S.inverse();
    information += l.J_X.transpose() * S_inv * l.J_X;
    centre_part += sigma2 * l.J_X.transpose() * S_inv * S_inv * l.J_X;
    // A square root of the (scaled) pose covariance (eigen-decomposition copes with a singular one).
    const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(options.pose_covariance_scale * obs[i].pose_covariance);
    const Matrix6d root = eig.eigenvectors() * eig.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
    Eigen::Matrix<double, 3, 7> b = Eigen::Matrix<double, 3, 7>::Zero();
    b.leftCols<6>() = l.J_X.transpose() * S_inv * l.J_pose * root;
    if (l.has_range) {
      const double w = 1.0 / l.range_variance;
      information += w * l.J_range_X.transpose() * l.J_range_X;
      const double own = l.range_variance - options.pose_covariance_scale * (l.J_range_pose * obs[i].pose_covariance *
                                                                             l.J_range_pose.transpose())(0, 0);
      b.leftCols<6>() += w * l.J_range_X.transpose() * l.J_range_pose * root;
      b.col(6) = w * std::sqrt(std::max(own, 0.0)) * l.J_range_X.transpose();
    }
    if (any_earlier && options.pose_correlation_time_s > 0.0) {
      earlier *= std::exp(-std::abs(obs[i].timestamp_s - previous_t) / options.pose_correlation_time_s);
      const Eigen::Matrix3d cross = b * earlier.transpose();
      pose_part += cross + cross.transpose();
    } else {
      earlier.setZero();
    }
    pose_part += b * b.transpose();
    earlier += b;
    previous_t = obs[i].timestamp_s;
    any_earlier = true;
    const Eigen::Matrix2d L = Eigen::Matrix2d(S.llt().matrixL()).inverse();
    whitened.push_back(L * l.residual);
    sum_sq += l.residual.squaredNorm();
  }
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(information);
  if (ldlt.info() != Eigen::Success) return result;
  Eigen::Matrix3d covariance = ldlt.solve(Eigen::Matrix3d::Identity());
  const Eigen::Matrix3d H_inv = covariance;

  double inflation = 1.0;
  const int m = static_cast<int>(whitened.size());
  if (options.correlation_inflation && m > 3) {
    // Autocorrelation of the whitened residuals (both components pooled), summed over lags
    // while positive (the initial positive sequence), Bartlett-free.
    double c0 = 0.0;
    for (const Eigen::Vector2d& w : whitened) c0 += w.squaredNorm();
    if (c0 > 0.0) {
      double sum = 0.0;
      for (int k = 1; k <= std::min(options.max_lag, m - 1); ++k) {
        double ck = 0.0;
        for (int i = 0; i + k < m; ++i) ck += whitened[i].dot(whitened[i + k]);
        const double rho = ck / c0;
        if (rho <= 0.0) break;
        sum += rho;
      }
      inflation = std::clamp(1.0 + 2.0 * sum, 1.0, static_cast<double>(m));
    }
  }
  // Sandwich: the centre noise independent per frame (inflated by its autocorrelation), the pose
  // errors correlated over time as above.
  covariance = inflation * H_inv * centre_part * H_inv + H_inv * pose_part * H_inv;
  covariance = 0.5 * (covariance + covariance.transpose());
  if (!covariance.allFinite() || !X.allFinite()) return result;
  result.valid = true;
  result.position = X;
  result.covariance = covariance;
  result.sigma_px = std::sqrt(sigma2);
  result.inflation = inflation;
  result.rms_px = std::sqrt(sum_sq / std::max(1, m));
  return result;
}

}  // namespace yardstick
