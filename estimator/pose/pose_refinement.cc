#include "estimator/pose/pose_refinement.h"

#include <cmath>
#include <string>

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <Eigen/Cholesky>

#include "core/error.h"
#include "estimator/pose/camera_projection.h"

namespace yardstick {

void PoseRefinementOptions::Check() const {
  if (!(huber_px > 0.0) || !std::isfinite(huber_px)) {
    throw InputError("pose refinement: huber_px = " + std::to_string(huber_px) + " must be positive");
  }
  if (max_iterations < 0) throw InputError("pose refinement: max_iterations must be >= 0");
}

namespace {

// One correspondence: raw pixel of R0 X rotated by exp(w), plus t0 + dt, minus the detection;
// with a rolling shutter, the point as the camera saw it at its row's time `row_time_s`.
struct ReprojectionCost {
  ReprojectionCost(const CameraModel& camera, const Eigen::Vector3d& rotated, const Eigen::Vector3d& t0,
                   const Eigen::Vector2d& pixel, const RollingShutterMotion& motion)
      : camera(camera),
        rotated(rotated),
        t0(t0),
        pixel(pixel),
        row_time_s(motion.RowTime(pixel.y())),
        w(motion.angular_velocity),
        v(motion.linear_velocity) {}
  template <typename T>
  bool operator()(const T* delta, T* residual) const {
    const T point[3] = {T(rotated.x()), T(rotated.y()), T(rotated.z())};
    T p[3];
    ceres::AngleAxisRotatePoint(delta, point, p);
    p[0] += T(t0.x()) + delta[3];
    p[1] += T(t0.y()) + delta[4];
    p[2] += T(t0.z()) + delta[5];
    const T dt(row_time_s);
    const T q[3] = {p[0] - dt * (T(w.y()) * p[2] - T(w.z()) * p[1] + T(v.x())),
                    p[1] - dt * (T(w.z()) * p[0] - T(w.x()) * p[2] + T(v.y())),
                    p[2] - dt * (T(w.x()) * p[1] - T(w.y()) * p[0] + T(v.z()))};
    if (!(q[2] > T(0.0))) return false;
    T projected[2];
    internal::ProjectPoint(camera, q, projected);
    residual[0] = projected[0] - T(pixel.x());
    residual[1] = projected[1] - T(pixel.y());
    return true;
  }
  const CameraModel& camera;
  Eigen::Vector3d rotated, t0;
  Eigen::Vector2d pixel;
  double row_time_s;
  Eigen::Vector3d w, v;
};

Eigen::Matrix3d AngleAxisToMatrix(const double* w) {
  double R[9];
  ceres::AngleAxisToRotationMatrix(w, R);  // column major
  return Eigen::Map<const Eigen::Matrix3d>(R);
}

}  // namespace

Eigen::Vector2d ProjectWithJacobian(const CameraModel& camera, const Eigen::Vector3d& point_camera,
                                    Eigen::Matrix<double, 2, 3>* jacobian) {
  using Jet = ceres::Jet<double, 3>;
  Jet p[3], pixel[2];
  for (int i = 0; i < 3; ++i) p[i] = Jet(point_camera[i], i);
  internal::ProjectPoint(camera, p, pixel);
  if (jacobian) {
    jacobian->row(0) = pixel[0].v.transpose();
    jacobian->row(1) = pixel[1].v.transpose();
  }
  return {pixel[0].a, pixel[1].a};
}

PoseRefinement RefineMarkerPose(const std::vector<Eigen::Vector3d>& object_points,
                                const std::vector<Eigen::Vector2d>& raw_pixels, const CameraModel& camera,
                                const Pose& initial, const PoseRefinementOptions& options,
                                const RollingShutterMotion& rolling_shutter) {
  options.Check();
  PoseRefinement out;
  out.T_camera_marker = initial;
  const int n = static_cast<int>(object_points.size());
  if (n < 4 || raw_pixels.size() != object_points.size()) return out;
  const Eigen::Matrix3d R0 = initial.linear();
  const Eigen::Vector3d t0 = initial.translation();
  double delta[6] = {0, 0, 0, 0, 0, 0};

  Pose result = initial;
  if (options.max_iterations > 0) {
    ceres::Problem::Options problem_options;
    problem_options.cost_function_ownership = ceres::TAKE_OWNERSHIP;
    problem_options.loss_function_ownership = ceres::TAKE_OWNERSHIP;
    ceres::Problem problem(problem_options);
    for (int i = 0; i < n; ++i) {
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<ReprojectionCost, 2, 6>(new ReprojectionCost(
                                   camera, R0 * object_points[i], t0, raw_pixels[i], rolling_shutter)),
                               new ceres::HuberLoss(options.huber_px), delta);
    }
    ceres::Solver::Options solver;
    solver.linear_solver_type = ceres::DENSE_QR;
    solver.max_num_iterations = options.max_iterations;
    solver.num_threads = 1;
    solver.logging_type = ceres::SILENT;
    solver.minimizer_progress_to_stdout = false;
    ceres::Solver::Summary summary;
    ceres::Solve(solver, &problem, &summary);
    if (!summary.IsSolutionUsable()) return out;
    result.linear() = AngleAxisToMatrix(delta) * R0;
    result.translation() = t0 + Eigen::Vector3d(delta[3], delta[4], delta[5]);
    if (!result.matrix().allFinite()) return out;
  }

  // Jacobian at the result, re-centred (w = 0), so the covariance is in the documented convention.
  Eigen::Matrix<double, 6, 6> JtJ = Eigen::Matrix<double, 6, 6>::Zero();
  double chi2 = 0.0;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d rotated = result.linear() * object_points[i];
    const double dt = rolling_shutter.RowTime(raw_pixels[i].y());
    const Eigen::Vector3d pc = PointAtTime(rolling_shutter, rotated + result.translation(), dt);
    if (!(pc.z() > 0.0)) return out;
    Eigen::Matrix<double, 2, 3> J_point;
    const Eigen::Vector2d r = ProjectWithJacobian(camera, pc, &J_point) - raw_pixels[i];
    // d(p - dt (w x p + v))/dp = I - dt [w]x.
    Eigen::Matrix3d w_cross;
    w_cross << 0, -rolling_shutter.angular_velocity.z(), rolling_shutter.angular_velocity.y(),
        rolling_shutter.angular_velocity.z(), 0, -rolling_shutter.angular_velocity.x(),
        -rolling_shutter.angular_velocity.y(), rolling_shutter.angular_velocity.x(), 0;
    J_point = J_point * (Eigen::Matrix3d::Identity() - dt * w_cross);
    Eigen::Matrix<double, 3, 6> d_point;
    // d(exp(w) X)/dw = -[X]x at w = 0.
    d_point << 0, rotated.z(), -rotated.y(), 1, 0, 0,  //
        -rotated.z(), 0, rotated.x(), 0, 1, 0,         //
        rotated.y(), -rotated.x(), 0, 0, 0, 1;
    const Eigen::Matrix<double, 2, 6> J = J_point * d_point;
    JtJ += J.transpose() * J;
    chi2 += r.squaredNorm();
  }
  const Eigen::LDLT<Matrix6d> ldlt(JtJ);
  if (ldlt.info() != Eigen::Success) return out;
  const Matrix6d inverse = ldlt.solve(Matrix6d::Identity());
  if (!inverse.allFinite() || !std::isfinite(chi2)) return out;
  out.ok = true;
  out.T_camera_marker = result;
  out.information_inverse = 0.5 * (inverse + inverse.transpose());
  out.chi2_px2 = chi2;
  out.dof = 2 * n - 6;
  out.rms_px = std::sqrt(chi2 / n);
  return out;
}

}  // namespace yardstick
