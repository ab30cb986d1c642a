// The reprojection position's covariance (estimator/reprojection_position.h) against Monte Carlo
// truth: pose errors drawn independent per frame or shared by the whole flight, and the model
// of their correlation over time that must match to cover the true error.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "core/camera.h"
#include "estimator/position/reprojection_position.h"
#include "tests/support/synthetic_detections.h"

namespace yardstick {
namespace {

constexpr double kChi2_3dof_95 = 7.815;

enum class PoseErrors { kIndependent, kShared };

// Share of 120 trials whose true error lies inside the 95% ellipsoid. 40 frames 1/30 s apart on
// an arc; the ground marker at the world origin; the estimator is handed each frame's perturbed
// pose with the covariance the perturbations were drawn from.
double Coverage(PoseErrors errors, const ReprojectionPositionOptions& options) {
  const CameraModel camera = CameraModel::FromFieldOfView(1440, 1440, 70.0);
  const Eigen::Vector3d X(-2.2, 0.3, 0.8);
  const std::vector<Pose> T_world_camera = testing::OrbitPoses(40, 0.8, 1.3, -20.0, 40.0, 1.6);
  Matrix6d pose_covariance = Matrix6d::Zero();
  pose_covariance.diagonal() << 4e-8, 4e-8, 4e-8, 1e-7, 1e-7, 1e-7;  // 0.2 mrad, 0.3 mm
  const Eigen::LLT<Matrix6d> root(pose_covariance);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  const auto draw = [&] {
    Eigen::Matrix<double, 6, 1> z;
    for (int k = 0; k < 6; ++k) z(k) = normal(rng);
    return Eigen::Matrix<double, 6, 1>(root.matrixL() * z);
  };
  int inside = 0, trials = 0;
  for (int trial = 0; trial < 120; ++trial) {
    const Eigen::Matrix<double, 6, 1> shared = draw();
    std::vector<PositionObservation> observations;
    for (size_t f = 0; f < T_world_camera.size(); ++f) {
      const Pose T_camera_world = T_world_camera[f].inverse(Eigen::Isometry);
      // The marker is the world: T_camera_marker = T_camera_world. Perturb it as
      // pose_refinement.h does: R = exp([w]x) R0, t = t0 + dt.
      const Eigen::Matrix<double, 6, 1> delta = errors == PoseErrors::kShared ? shared : draw();
      const Eigen::Vector3d w = delta.head<3>();
      Pose estimated = T_camera_world;
      if (w.norm() > 0.0)
        estimated.linear() = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix() * T_camera_world.linear();
      estimated.translation() += delta.tail<3>();
      PositionObservation o;
      o.T_camera_world = estimated;
      o.T_marker_world = Pose::Identity();
      o.pose_covariance = pose_covariance;
      o.pixel = camera.Project(T_camera_world * X) + 0.05 * Eigen::Vector2d(normal(rng), normal(rng));
      o.timestamp_s = static_cast<double>(f) / 30.0;
      observations.push_back(o);
    }
    const ReprojectionPositionResult r =
        EstimatePositionByReprojection(observations, camera, X + Eigen::Vector3d(0.01, -0.01, 0.01), options);
    if (!r.valid) continue;
    const Eigen::Vector3d e = r.position - X;
    inside += e.dot(r.covariance.ldlt().solve(e)) <= kChi2_3dof_95;
    ++trials;
  }
  EXPECT_GT(trials, 110);
  return static_cast<double>(inside) / std::max(1, trials);
}

ReprojectionPositionOptions Model(double correlation_time_s) {
  ReprojectionPositionOptions options;
  options.pose_covariance_scale = 1.0;  // the covariances handed in are exact here
  options.pose_correlation_time_s = correlation_time_s;
  options.correlation_inflation = false;
  return options;
}

TEST(ReprojectionPositionTest, IndependentPoseErrorsAreCoveredByTheIndependentModel) {
  const double coverage = Coverage(PoseErrors::kIndependent, Model(0.0));
  EXPECT_GT(coverage, 0.88);
  EXPECT_LT(coverage, 0.995);
}

TEST(ReprojectionPositionTest, SharedPoseErrorsNeedTheirCorrelation) {
  // Treated as independent, 40 frames would shrink the pose share 40 times: far too small.
  EXPECT_LT(Coverage(PoseErrors::kShared, Model(0.0)), 0.6);
  // Correlated over far longer than the flight: covered.
  const double coverage = Coverage(PoseErrors::kShared, Model(1e6));
  EXPECT_GT(coverage, 0.88);
  EXPECT_LT(coverage, 0.995);
}

// A few frames whose centre is a few pixels off (a misread, a neighbour's centre): Huber only
// down-weights them; the consensus drops exactly those and recovers the clean accuracy.
TEST(ReprojectionPositionTest, ConsensusDropsOutlierFrames) {
  const CameraModel camera = CameraModel::FromFieldOfView(1440, 1440, 70.0);
  const Eigen::Vector3d X(-2.2, 0.3, 0.8);
  const std::vector<Pose> T_world_camera = testing::OrbitPoses(40, 0.8, 1.3, -20.0, 40.0, 1.6);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<PositionObservation> observations;
  for (size_t f = 0; f < T_world_camera.size(); ++f) {
    PositionObservation o;
    o.T_camera_world = T_world_camera[f].inverse(Eigen::Isometry);
    o.pixel = camera.Project(o.T_camera_world * X) + 0.05 * Eigen::Vector2d(normal(rng), normal(rng));
    if (f % 10 == 3) o.pixel += Eigen::Vector2d(6.0, -4.0);  // 4 outliers, all the same way
    o.timestamp_s = static_cast<double>(f) / 30.0;
    observations.push_back(o);
  }
  ReprojectionPositionOptions huber_only;
  ReprojectionPositionOptions consensus;
  consensus.consensus_chi2 = 13.82;
  const Eigen::Vector3d start = X + Eigen::Vector3d(0.01, -0.01, 0.01);
  const ReprojectionPositionResult soft = EstimatePositionByReprojection(observations, camera, start, huber_only);
  const ReprojectionPositionResult hard = EstimatePositionByReprojection(observations, camera, start, consensus);
  ASSERT_TRUE(soft.valid && hard.valid);
  EXPECT_EQ(soft.rejected, 0);
  EXPECT_EQ(hard.rejected, 4);
  EXPECT_LT((hard.position - X).norm(), 0.3 * (soft.position - X).norm());
  // Clean data: nothing is dropped.
  for (size_t f = 3; f < observations.size(); f += 10) observations[f].pixel -= Eigen::Vector2d(6.0, -4.0);
  EXPECT_EQ(EstimatePositionByReprojection(observations, camera, start, consensus).rejected, 0);
}

TEST(ReprojectionPositionTest, RefusesBadCorrelationOptions) {
  ReprojectionPositionOptions options;
  options.pose_covariance_scale = 0.0;
  EXPECT_ANY_THROW(options.Check());
  options = ReprojectionPositionOptions{};
  options.pose_correlation_time_s = -1.0;
  EXPECT_ANY_THROW(options.Check());
  options = ReprojectionPositionOptions{};
  options.consensus_chi2 = -1.0;
  EXPECT_ANY_THROW(options.Check());
}

}  // namespace
}  // namespace yardstick
