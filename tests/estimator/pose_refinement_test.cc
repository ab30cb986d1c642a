// Ceres refinement of a marker pose in raw pixels (estimator/pose/pose_refinement.h).
#include "estimator/pose/pose_refinement.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Cholesky>

#include "core/marker_geometry.h"
#include "estimator/pose/pnp.h"
#include "tests/support/synthetic_detections.h"

namespace yardstick {
namespace {

constexpr double kChi2_3dof_95 = 7.815;

// Ceres refinement in raw pixels reduces the pose error of IPPE on noisy projections.
TEST(PoseRefinementTest, ReducesPoseErrorOnNoisyProjections) {
  CameraModel camera = CameraModel::FromFieldOfView(1440, 1440, 70.0);
  camera.distortion = {-0.05, 0.01, 0, 0, 0};
  std::mt19937_64 rng(6);
  double before = 0.0, after = 0.0;
  int inside = 0, trials = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const double a = trial * 0.1;
    const Pose T_world_camera = testing::LookAt(Eigen::Vector3d(0.8 * std::cos(a), 0.8 * std::sin(a), 1.3),
                                                Eigen::Vector3d(-1.6 * std::cos(a), -1.6 * std::sin(a), 0));
    const Pose truth = T_world_camera.inverse(Eigen::Isometry);
    CodeDetection code;
    if (!testing::ProjectMarker(camera, T_world_camera, Pose::Identity(), 0.2, code)) continue;
    testing::AddPatternPoints(camera, truth, 0.2, 0.3, rng, code);
    code.quad = {code.pattern_points[0].pixel, code.pattern_points[1].pixel, code.pattern_points[2].pixel,
                 code.pattern_points[3].pixel};  // only pattern points matter here
    std::vector<Eigen::Vector3d> object;
    std::vector<Eigen::Vector2d> image;
    for (const PatternPoint& p : code.pattern_points) {
      object.push_back(ModuleCentreInMarker(0.2, p.module.x(), p.module.y()));
      image.push_back(p.pixel);
    }
    // IPPE on undistorted pixels, then Ceres on raw ones.
    const PnpResult ippe = SolveMarkerPose(object, image, camera, PnpMethod::kIppe);
    ASSERT_EQ(ippe.status, PnpStatus::kOk);
    const PoseRefinement refined = RefineMarkerPose(object, image, camera, ippe.T_camera_marker, {});
    ASSERT_TRUE(refined.ok);
    const Eigen::Vector3d p_truth = CameraPositionInMarker(truth);
    before += (CameraPositionInMarker(ippe.T_camera_marker) - p_truth).norm();
    after += (CameraPositionInMarker(refined.T_camera_marker) - p_truth).norm();
    // The covariance (scaled by the known noise) covers the translation error.
    const Matrix6d cov = 0.09 * refined.information_inverse;
    const Eigen::Vector3d dt = refined.T_camera_marker.translation() - truth.translation();
    inside += dt.dot(cov.block<3, 3>(3, 3).ldlt().solve(dt)) <= kChi2_3dof_95;
    ++trials;
  }
  ASSERT_GT(trials, 40);
  EXPECT_LT(after, before);
  EXPECT_GT(static_cast<double>(inside) / trials, 0.85);
}

}  // namespace
}  // namespace yardstick
