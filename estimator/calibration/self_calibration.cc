#include "estimator/calibration/self_calibration.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <Eigen/Cholesky>
#include <Eigen/SVD>

#include "core/option_error.h"
#include "estimator/pose/pnp.h"

namespace yardstick {

void SelfCalibrationOptions::Check() const {
  auto positive = [](const char* field, double v) {
    if (!(v > 0.0) || !std::isfinite(v)) throw OptionError(field, "= " + std::to_string(v) + ": must be positive");
  };
  if (max_views < 0) throw OptionError("max_views", "= " + std::to_string(max_views) + ": must be >= 0 (0 = all)");
  if (min_views < 2) throw OptionError("min_views", "= " + std::to_string(min_views) + ": must be at least 2");
  if (max_views > 0 && max_views < min_views) {
    throw OptionError("max_views", "= " + std::to_string(max_views) + ": must be 0 or at least min_views (" +
                                       std::to_string(min_views) + ")");
  }
  if (min_points_per_view < 6) {
    throw OptionError("min_points_per_view", "= " + std::to_string(min_points_per_view) + ": must be at least 6");
  }
  positive("huber_px", huber_px);
  positive("outlier_sigmas", outlier_sigmas);
  positive("covariance_scale", covariance_scale);
  positive("max_focal_sd_rel", max_focal_sd_rel);
  if (!(readout_s >= 0.0) || !std::isfinite(readout_s) || readout_s > 1.0) {
    throw OptionError("readout_s", "= " + std::to_string(readout_s) + ": must be a time in seconds, 0 to 1");
  }
  if (max_iterations < 1) throw OptionError("max_iterations", "= " + std::to_string(max_iterations) + ": must be >= 1");
}

std::string_view ToString(SelfCalibrationStatus status) {
  switch (status) {
    case SelfCalibrationStatus::kOk:
      return "ok";
    case SelfCalibrationStatus::kTooFewViews:
      return "too_few_views";
    case SelfCalibrationStatus::kSolverFailed:
      return "solver_failed";
    case SelfCalibrationStatus::kIllConditioned:
      return "ill_conditioned";
    case SelfCalibrationStatus::kTooUncertain:
      return "too_uncertain";
  }
  return "?";
}

Vector6d IntrinsicsVector(const CameraModel& camera) {
  Vector6d v;
  v << camera.fx, camera.fy, camera.cx, camera.cy, camera.distortion[0], camera.distortion[1];
  return v;
}

CameraModel WithIntrinsics(const CameraModel& base, const Vector6d& intrinsics) {
  CameraModel camera = base;
  camera.fx = intrinsics[0];
  camera.fy = intrinsics[1];
  camera.cx = intrinsics[2];
  camera.cy = intrinsics[3];
  camera.distortion[0] = intrinsics[4];
  camera.distortion[1] = intrinsics[5];
  return camera;
}

namespace {

// Raw pixel of a marker point under (fx fy cx cy k1 k2) and a pose, minus the detection. The
// polynomial is core/distortion.h's, with k1 and k2 free and p1 p2 k3 fixed.
//
// The pose block is (w, u0, v0, s): the rotation exp(w) R0 about the view's current rotation R0
// (the object point comes rotated by R0; an angle-axis of the whole rotation is badly scaled
// near pi, where a floor code seen from above lies), and the marker origin's translation as its
// pinhole pixel (u0, v0) and its image scale s = fx / z. A small target's image hardly changes
// when fx and the distance change together, so with a metric translation the problem is a long
// curved valley in which Levenberg-Marquardt crawls (hundreds of iterations); in these terms a
// change of fx or of the principal point leaves the image where it was, to first order.
struct CalibrationCost {
  CalibrationCost(const Eigen::Vector3d& object, const Eigen::Matrix3d& R0, const Eigen::Vector2d& pixel,
                  const CameraModel& base, const CalibrationView& view)
      : rotated(R0 * object),
        lift(R0.col(2) * (0.5 * object.x() * object.x())),
        pixel(pixel),
        p1(base.distortion[2]),
        p2(base.distortion[3]),
        k3(base.distortion[4]),
        row_fraction(pixel.y() / (base.height - 1) - 0.5),
        w(view.angular_velocity),
        v(view.linear_velocity) {}
  template <typename T>
  bool operator()(const T* intrinsics, const T* readout, const T* bend, const T* pose, T* residual) const {
    const T X[3] = {T(rotated.x()) + bend[0] * T(lift.x()), T(rotated.y()) + bend[0] * T(lift.y()),
                    T(rotated.z()) + bend[0] * T(lift.z())};
    T p[3];
    ceres::AngleAxisRotatePoint(pose, X, p);
    if (!(pose[5] > T(0.0))) return false;
    const T z = intrinsics[0] / pose[5];
    p[0] += (pose[3] - intrinsics[2]) / intrinsics[0] * z;
    p[1] += (pose[4] - intrinsics[3]) / intrinsics[1] * z;
    p[2] += z;
    // The rolling shutter, to first order: the point where the camera was at this row's time.
    const T dt = readout[0] * T(row_fraction);
    const T q[3] = {p[0] - dt * (T(w.y()) * p[2] - T(w.z()) * p[1] + T(v.x())),
                    p[1] - dt * (T(w.z()) * p[0] - T(w.x()) * p[2] + T(v.y())),
                    p[2] - dt * (T(w.x()) * p[1] - T(w.y()) * p[0] + T(v.z()))};
    p[0] = q[0];
    p[1] = q[1];
    p[2] = q[2];
    if (!(p[2] > T(0.0))) return false;
    const T x = p[0] / p[2], y = p[1] / p[2];
    const T r2 = x * x + y * y;
    const T radial = T(1.0) + r2 * (intrinsics[4] + r2 * (intrinsics[5] + r2 * T(k3)));
    const T xd = x * radial + T(2.0 * p1) * x * y + T(p2) * (r2 + T(2.0) * x * x);
    const T yd = y * radial + T(p1) * (r2 + T(2.0) * y * y) + T(2.0 * p2) * x * y;
    residual[0] = intrinsics[0] * xd + intrinsics[2] - T(pixel.x());
    residual[1] = intrinsics[1] * yd + intrinsics[3] - T(pixel.y());
    return true;
  }
  Eigen::Vector3d rotated, lift;  // R0 X of the flat point, and R0 z x^2 / 2 (the curl's direction)
  Eigen::Vector2d pixel;
  double p1, p2, k3, row_fraction;
  Eigen::Vector3d w, v;
};

using PoseBlock = std::array<double, 6>;  // rotation delta, origin's pinhole pixel, fx / z

PoseBlock ToBlock(const Pose& T, const CameraModel& camera) {
  PoseBlock b{};
  const Eigen::Vector3d t = T.translation();
  b[3] = camera.fx * t.x() / t.z() + camera.cx;
  b[4] = camera.fy * t.y() / t.z() + camera.cy;
  b[5] = camera.fx / t.z();
  return b;
}

struct Problem {
  std::vector<const CalibrationView*> views;
  std::vector<Eigen::Matrix3d> R0;        // per view: the rotation the pose block's delta is about
  std::vector<std::vector<char>> active;  // per view and point: not dropped as an outlier
  std::vector<PoseBlock> poses;
  std::array<double, 6> intrinsics{};
  double readout_s = 0.0;
  std::vector<double> bends;  // curvature per sheet, 1/m
  double rigid = 0.0;         // the (constant) curvature of rigid views
  double* Bend(size_t v) { return Sheet(v) >= 0 ? &bends[Sheet(v)] : &rigid; }
  const double* Bend(size_t v) const { return Sheet(v) >= 0 ? &bends[Sheet(v)] : &rigid; }
  int Sheet(size_t v) const { return views[v]->sheet; }
};

struct SolveResult {
  bool ok = false;
  double cost = 0.0;  // sum of squared residuals (no loss), active points
  int points = 0;
};

double SquaredResidual(const Problem& p, size_t v, size_t i, const CameraModel& base, bool* ok) {
  const CalibrationCost cost(p.views[v]->object[i], p.R0[v], p.views[v]->image[i], base, *p.views[v]);
  double r[2] = {0.0, 0.0};
  *ok = cost(p.intrinsics.data(), &p.readout_s, p.Bend(v), p.poses[v].data(), r);
  return r[0] * r[0] + r[1] * r[1];
}

SolveResult Solve(Problem& p, const CameraModel& base, const SelfCalibrationOptions& options, bool intrinsics_fixed,
                  bool estimate_readout) {
  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  problem_options.loss_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  auto ordering = std::make_shared<ceres::ParameterBlockOrdering>();
  for (size_t v = 0; v < p.views.size(); ++v) {
    for (size_t i = 0; i < p.views[v]->object.size(); ++i) {
      if (!p.active[v][i]) continue;
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<CalibrationCost, 2, 6, 1, 1, 6>(new CalibrationCost(
                                   p.views[v]->object[i], p.R0[v], p.views[v]->image[i], base, *p.views[v])),
                               new ceres::HuberLoss(options.huber_px), p.intrinsics.data(), &p.readout_s, p.Bend(v),
                               p.poses[v].data());
    }
    if (problem.HasParameterBlock(p.poses[v].data())) ordering->AddElementToGroup(p.poses[v].data(), 0);
  }
  if (!problem.HasParameterBlock(p.intrinsics.data())) return {};
  ordering->AddElementToGroup(p.intrinsics.data(), 1);
  ordering->AddElementToGroup(&p.readout_s, 1);
  if (intrinsics_fixed) problem.SetParameterBlockConstant(p.intrinsics.data());
  if (intrinsics_fixed || !estimate_readout) problem.SetParameterBlockConstant(&p.readout_s);
  if (problem.HasParameterBlock(&p.rigid)) {
    ordering->AddElementToGroup(&p.rigid, 1);
    problem.SetParameterBlockConstant(&p.rigid);
  }
  for (double& bend : p.bends) {
    if (!problem.HasParameterBlock(&bend)) continue;
    ordering->AddElementToGroup(&bend, 1);
    if (intrinsics_fixed || !options.estimate_sheet_bend) problem.SetParameterBlockConstant(&bend);
  }
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::DENSE_SCHUR;
  solver.linear_solver_ordering = ordering;
  solver.max_num_iterations = options.max_iterations;
  solver.function_tolerance = 1e-12;
  solver.parameter_tolerance = 1e-12;
  solver.gradient_tolerance = 1e-14;
  solver.num_threads = 1;  // determinism
  // Dogleg: on these long, curved valleys it converged where Levenberg-Marquardt crawled.
  solver.trust_region_strategy_type = ceres::DOGLEG;
  solver.logging_type = ceres::SILENT;
  solver.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);
  SolveResult out;
  if (!summary.IsSolutionUsable()) return out;
  for (size_t v = 0; v < p.views.size(); ++v) {  // re-centre the rotations: each delta back to 0
    double R[9];
    ceres::AngleAxisToRotationMatrix(p.poses[v].data(), R);  // column major
    p.R0[v] = Eigen::Map<const Eigen::Matrix3d>(R) * p.R0[v];
    p.poses[v][0] = p.poses[v][1] = p.poses[v][2] = 0.0;
  }
  for (double v : p.intrinsics) {
    if (!std::isfinite(v)) return out;
  }
  for (size_t v = 0; v < p.views.size(); ++v) {
    for (size_t i = 0; i < p.views[v]->object.size(); ++i) {
      if (!p.active[v][i]) continue;
      bool ok = false;
      const double r2 = SquaredResidual(p, v, i, base, &ok);
      if (!ok || !std::isfinite(r2)) return out;
      out.cost += r2;
      ++out.points;
    }
  }
  out.ok = out.points > 0;
  return out;
}

// Each view's pose by IPPE under `camera`; a view IPPE cannot pose drops out.
void InitialPoses(Problem& p, const CameraModel& camera) {
  p.poses.resize(p.views.size());
  p.R0.resize(p.views.size());
  for (size_t v = 0; v < p.views.size(); ++v) {
    const PnpResult pnp = SolveMarkerPose(p.views[v]->object, p.views[v]->image, camera, PnpMethod::kIppe);
    const Pose T = pnp.status == PnpStatus::kOk ? pnp.T_camera_marker : Pose::Identity();
    if (pnp.status != PnpStatus::kOk || !(T.translation().z() > 0.0)) p.active[v].assign(p.active[v].size(), 0);
    p.poses[v] = ToBlock(pnp.status == PnpStatus::kOk ? T : Pose(Eigen::Translation3d(0, 0, 1)), camera);
    p.R0[v] = T.linear();
  }
}

// The 3x3 homography (marker x, y to pixel u, v) by the normalised DLT.
bool Homography(const CalibrationView& view, const Eigen::Matrix3d& pixel_normaliser, Eigen::Matrix3d* H) {
  const int n = static_cast<int>(view.object.size());
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const Eigen::Vector3d& X : view.object) mean += X.head<2>();
  mean /= n;
  double spread = 0.0;
  for (const Eigen::Vector3d& X : view.object) spread += (X.head<2>() - mean).norm();
  spread /= n;
  if (!(spread > 0.0)) return false;
  Eigen::Matrix3d object_normaliser;
  object_normaliser << 1.0 / spread, 0, -mean.x() / spread, 0, 1.0 / spread, -mean.y() / spread, 0, 0, 1;
  Eigen::MatrixXd A(2 * n, 9);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d X = object_normaliser * Eigen::Vector3d(view.object[i].x(), view.object[i].y(), 1.0);
    const Eigen::Vector3d u = pixel_normaliser * Eigen::Vector3d(view.image[i].x(), view.image[i].y(), 1.0);
    A.row(2 * i) << X.transpose(), 0, 0, 0, -u.x() * X.transpose();
    A.row(2 * i + 1) << 0, 0, 0, X.transpose(), -u.y() * X.transpose();
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
  const Eigen::Matrix<double, 9, 1> h = svd.matrixV().col(8);
  Eigen::Matrix3d Hn;
  Hn << h(0), h(1), h(2), h(3), h(4), h(5), h(6), h(7), h(8);
  *H = Hn * object_normaliser;  // in normalised pixels, from marker metres
  return H->allFinite();
}

}  // namespace

bool ZhangIntrinsics(const std::vector<CalibrationView>& views, CameraModel* camera) {
  // Pixels normalised about the image centre to O(1), so B's entries are of one order.
  const double scale = std::max(camera->width, camera->height);
  const double u0 = 0.5 * (camera->width - 1), v0 = 0.5 * (camera->height - 1);
  Eigen::Matrix3d N;
  N << 1.0 / scale, 0, -u0 / scale, 0, 1.0 / scale, -v0 / scale, 0, 0, 1;
  std::vector<Eigen::Matrix<double, 6, 1>> rows;
  auto v_ij = [](const Eigen::Matrix3d& H, int i, int j) {
    const Eigen::Vector3d hi = H.col(i), hj = H.col(j);
    Eigen::Matrix<double, 6, 1> v;
    v << hi(0) * hj(0), hi(0) * hj(1) + hi(1) * hj(0), hi(1) * hj(1), hi(2) * hj(0) + hi(0) * hj(2),
        hi(2) * hj(1) + hi(1) * hj(2), hi(2) * hj(2);
    return v;
  };
  for (const CalibrationView& view : views) {
    if (view.object.size() < 4) continue;
    Eigen::Matrix3d H;
    if (!Homography(view, N, &H)) continue;
    H /= H.col(0).norm();
    rows.push_back(v_ij(H, 0, 1));
    rows.push_back(v_ij(H, 0, 0) - v_ij(H, 1, 1));
  }
  if (rows.size() < 4) return false;
  Eigen::MatrixXd V(rows.size() + 1, 6);
  for (size_t r = 0; r < rows.size(); ++r) V.row(r) = rows[r].transpose();
  V.row(rows.size()) << 0, 1, 0, 0, 0, 0;  // zero skew: B12 = 0
  V.row(rows.size()) *= std::sqrt(static_cast<double>(rows.size()));
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(V, Eigen::ComputeFullV);
  Eigen::Matrix<double, 6, 1> b = svd.matrixV().col(5);
  if (b(0) < 0) b = -b;
  const double B11 = b(0), B12 = b(1), B22 = b(2), B13 = b(3), B23 = b(4), B33 = b(5);
  const double denominator = B11 * B22 - B12 * B12;
  if (!(B11 > 0.0) || !(denominator > 0.0)) return false;
  const double py = (B12 * B13 - B11 * B23) / denominator;
  const double lambda = B33 - (B13 * B13 + py * (B12 * B13 - B11 * B23)) / B11;
  if (!(lambda / B11 > 0.0)) return false;
  const double alpha = std::sqrt(lambda / B11);
  const double beta = std::sqrt(lambda * B11 / denominator);
  const double px = -B13 * alpha * alpha / lambda;
  CameraModel out = *camera;
  out.fx = alpha * scale;
  out.fy = beta * scale;
  out.cx = px * scale + u0;
  out.cy = py * scale + v0;
  if (!std::isfinite(out.fx + out.fy + out.cx + out.cy) || !(out.fx > 0.0) || !(out.fy > 0.0)) return false;
  *camera = out;
  return true;
}

SelfCalibration SelfCalibrate(const std::vector<CalibrationView>& views, const CameraModel& supplied,
                              const SelfCalibrationOptions& options) {
  options.Check();
  supplied.Check();
  SelfCalibration out;
  out.supplied = supplied;
  out.camera = supplied;

  std::vector<const CalibrationView*> usable;
  for (const CalibrationView& view : views) {
    if (static_cast<int>(view.object.size()) >= options.min_points_per_view && view.image.size() == view.object.size())
      usable.push_back(&view);
  }
  out.views_usable = static_cast<int>(usable.size());
  if (out.views_usable < options.min_views) return out;
  Problem p;
  const size_t n = usable.size();
  const size_t keep = options.max_views > 0 ? std::min<size_t>(n, options.max_views) : n;
  for (size_t k = 0; k < keep; ++k) {
    // Evenly spaced keyframes, the first and the last included.
    const size_t index = keep == 1 ? 0 : (k * (n - 1) + (keep - 1) / 2) / (keep - 1);
    p.views.push_back(usable[index]);
  }
  p.views.erase(std::unique(p.views.begin(), p.views.end()), p.views.end());
  p.active.resize(p.views.size());
  for (size_t v = 0; v < p.views.size(); ++v) p.active[v].assign(p.views[v]->object.size(), 1);
  out.views_used = static_cast<int>(p.views.size());
  // The readout is observable only where the camera moves; otherwise it stays as given.
  bool any_motion = false;
  for (const CalibrationView* view : p.views) {
    any_motion = any_motion || view->angular_velocity.squaredNorm() + view->linear_velocity.squaredNorm() > 0.0;
  }
  const bool estimate_readout = options.estimate_readout && any_motion;
  p.readout_s = options.readout_s;
  int sheets = 0;
  for (const CalibrationView* view : p.views) sheets = std::max(sheets, view->sheet + 1);
  p.bends.assign(sheets, 0.0);

  // Two starts: the supplied camera and Zhang's closed form; the one whose poses alone fit
  // better goes into the joint solve.
  std::vector<CameraModel> starts = {supplied};
  std::vector<CalibrationView> zhang_views;
  for (const CalibrationView* view : p.views) zhang_views.push_back(*view);
  CameraModel zhang = supplied;
  if (ZhangIntrinsics(zhang_views, &zhang)) starts.push_back(zhang);
  double best_cost = std::numeric_limits<double>::infinity();
  Problem best;
  for (size_t s = 0; s < starts.size(); ++s) {
    Problem trial = p;
    trial.intrinsics = {starts[s].fx,           starts[s].fy, starts[s].cx, starts[s].cy, starts[s].distortion[0],
                        starts[s].distortion[1]};
    InitialPoses(trial, starts[s]);
    const SolveResult fit = Solve(trial, supplied, options, /*intrinsics_fixed=*/true, false);
    if (!fit.ok) continue;
    if (s == 0) out.rms_supplied_px = std::sqrt(fit.cost / fit.points);
    if (fit.cost < best_cost) {
      best_cost = fit.cost;
      best = std::move(trial);
      out.started_from_zhang = s == 1;
    }
  }
  if (!std::isfinite(best_cost)) {
    out.status = SelfCalibrationStatus::kSolverFailed;
    return out;
  }
  p = std::move(best);
  SolveResult fit = Solve(p, supplied, options, /*intrinsics_fixed=*/false, estimate_readout);
  if (!fit.ok) {
    out.status = SelfCalibrationStatus::kSolverFailed;
    return out;
  }

  // One outlier pass: residuals beyond outlier_sigmas robust sigmas (1.4826 MAD of the norms'
  // chi-2 equivalent) drop, and the problem is solved again.
  std::vector<double> norms;
  for (size_t v = 0; v < p.views.size(); ++v) {
    for (size_t i = 0; i < p.views[v]->object.size(); ++i) {
      bool ok = false;
      norms.push_back(std::sqrt(SquaredResidual(p, v, i, supplied, &ok)));
    }
  }
  std::vector<double> sorted = norms;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  // The median of a 2-D Gaussian residual's norm is sigma sqrt(2 ln 2) = 1.1774 sigma.
  const double robust_sigma = sorted[sorted.size() / 2] / 1.1774;
  size_t at = 0;
  for (size_t v = 0; v < p.views.size(); ++v) {
    for (size_t i = 0; i < p.views[v]->object.size(); ++i, ++at) {
      if (norms[at] > options.outlier_sigmas * robust_sigma) {
        p.active[v][i] = 0;
        ++out.points_dropped;
      }
    }
  }
  if (out.points_dropped > 0) fit = Solve(p, supplied, options, /*intrinsics_fixed=*/false, estimate_readout);
  if (!fit.ok) {
    out.status = SelfCalibrationStatus::kSolverFailed;
    return out;
  }
  out.points_used = fit.points;
  out.rms_px = std::sqrt(fit.cost / fit.points);

  // Marginal information of the intrinsics, the readout and the sheets' curvatures: each view's
  // pose eliminated (Schur complement), Huber's IRLS weights applied; scaled by the residual
  // variance. Global index: 0-5 intrinsics, 6 readout, 7 + sheet its curvature.
  using Jet = ceres::Jet<double, 14>;
  using Matrix8d = Eigen::Matrix<double, 8, 8>;
  using Matrix86d = Eigen::Matrix<double, 8, 6>;
  const int global = 7 + sheets;
  Eigen::MatrixXd H_global = Eigen::MatrixXd::Zero(global, global);
  double weighted_chi2 = 0.0;
  for (size_t v = 0; v < p.views.size(); ++v) {
    Matrix8d H_cc = Matrix8d::Zero();
    Matrix86d H_cp = Matrix86d::Zero();
    Matrix6d H_pp = Matrix6d::Zero();
    Jet intrinsics[6], readout(p.readout_s, 6), bend(*p.Bend(v), 7), pose[6];
    for (int k = 0; k < 6; ++k) {
      intrinsics[k] = Jet(p.intrinsics[k], k);
      pose[k] = Jet(p.poses[v][k], 8 + k);
    }
    for (size_t i = 0; i < p.views[v]->object.size(); ++i) {
      if (!p.active[v][i]) continue;
      const CalibrationCost cost(p.views[v]->object[i], p.R0[v], p.views[v]->image[i], supplied, *p.views[v]);
      Jet r[2];
      if (!cost(intrinsics, &readout, &bend, pose, r)) continue;
      const double norm = std::hypot(r[0].a, r[1].a);
      const double w = norm > options.huber_px ? options.huber_px / norm : 1.0;
      Eigen::Matrix<double, 2, 14> J;
      J.row(0) = r[0].v.transpose();
      J.row(1) = r[1].v.transpose();
      H_cc += w * J.leftCols<8>().transpose() * J.leftCols<8>();
      H_cp += w * J.leftCols<8>().transpose() * J.rightCols<6>();
      H_pp += w * J.rightCols<6>().transpose() * J.rightCols<6>();
      weighted_chi2 += w * norm * norm;
    }
    const Eigen::LDLT<Matrix6d> pose_ldlt(H_pp);
    if (pose_ldlt.info() != Eigen::Success) continue;
    const Matrix8d reduced = H_cc - H_cp * pose_ldlt.solve(H_cp.transpose());
    const int sheet = p.Sheet(v);
    const int n_local = sheet >= 0 ? 8 : 7;
    for (int a = 0; a < n_local; ++a) {
      const int ga = a < 7 ? a : 7 + sheet;
      for (int b = 0; b < n_local; ++b) H_global(ga, b < 7 ? b : 7 + sheet) += reduced(a, b);
    }
  }
  // The estimated parameters only (held ones are no unknowns).
  std::vector<int> estimated = {0, 1, 2, 3, 4, 5};
  if (estimate_readout) estimated.push_back(6);
  if (options.estimate_sheet_bend) {
    for (int c = 0; c < sheets; ++c) {
      if (H_global(7 + c, 7 + c) > 0.0) estimated.push_back(7 + c);
    }
  }
  const int parameters = static_cast<int>(estimated.size());
  Eigen::MatrixXd H(parameters, parameters);
  for (int a = 0; a < parameters; ++a) {
    for (int b = 0; b < parameters; ++b)
      H(a, b) = 0.5 * (H_global(estimated[a], estimated[b]) + H_global(estimated[b], estimated[a]));
  }
  const int dof = 2 * out.points_used - parameters - 6 * static_cast<int>(p.views.size());
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(H);
  const Eigen::MatrixXd information_inverse = ldlt.solve(Eigen::MatrixXd::Identity(parameters, parameters));
  if (dof <= 0 || ldlt.info() != Eigen::Success || !information_inverse.allFinite() ||
      (information_inverse.diagonal().array() <= 0.0).any()) {
    out.status = SelfCalibrationStatus::kIllConditioned;
    return out;
  }
  const double sigma2 = weighted_chi2 / dof;
  out.sigma_px = std::sqrt(sigma2);
  const Eigen::MatrixXd covariance =
      options.covariance_scale * sigma2 * 0.5 * (information_inverse + information_inverse.transpose());
  out.covariance = covariance.topLeftCorner<6, 6>();
  out.readout_s = p.readout_s;
  out.readout_estimated = estimate_readout;
  out.readout_sd_s = estimate_readout ? std::sqrt(covariance(6, 6)) : 0.0;
  out.sheet_curvature_per_m = p.bends;
  out.camera = WithIntrinsics(supplied, Eigen::Map<const Vector6d>(p.intrinsics.data()));
  try {
    out.camera.Check();
  } catch (const InputError&) {
    out.camera = supplied;
    out.status = SelfCalibrationStatus::kSolverFailed;
    return out;
  }
  if (std::sqrt(out.covariance(0, 0)) > options.max_focal_sd_rel * out.camera.fx) {
    // Reported (calibrated camera, covariance) but not used: the supplied camera stays.
    out.status = SelfCalibrationStatus::kTooUncertain;
    return out;
  }
  out.status = SelfCalibrationStatus::kOk;
  return out;
}

}  // namespace yardstick
