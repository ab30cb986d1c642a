// Rolling-shutter-aware poses and rays (estimator/pose/rolling_shutter.h, --rolling-shutter), on
// synthetic detections seen at their rows' times: no images.
#include "estimator/pose/rolling_shutter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>
#include <vector>

#include "core/marker_geometry.h"
#include "core/option_error.h"
#include "estimator/pose/pnp.h"
#include "estimator/pose/pose_refinement.h"
#include "estimator/position_estimator.h"
#include "tests/support/synthetic_detections.h"

namespace yardstick {
namespace {

RollingShutterMotion OrbitMotion() {
  RollingShutterMotion m;
  m.readout_s = 0.027;
  m.image_height = 1440;
  m.angular_velocity = Eigen::Vector3d(0.05, -0.6, 0.1);
  m.linear_velocity = Eigen::Vector3d(0.8, 0.05, -0.1);
  return m;
}

TEST(RollingShutterTest, RowTimesSpanTheReadoutAroundTheCentreRow) {
  const RollingShutterMotion m = OrbitMotion();
  EXPECT_DOUBLE_EQ(m.RowTime(0.0), -0.0135);
  EXPECT_DOUBLE_EQ(m.RowTime(1439.0), 0.0135);
  EXPECT_DOUBLE_EQ(m.RowTime(719.5), 0.0);
  RollingShutterMotion global = m;
  global.readout_s = 0.0;
  EXPECT_FALSE(global.active());
  EXPECT_EQ(global.RowTime(0.0), 0.0);
  EXPECT_EQ(RollingShutterMotion{}.RowTime(100.0), 0.0);
}

// The first-order point motion is the exact camera motion's to second order in dt.
TEST(RollingShutterTest, PointMotionAgreesWithTheCameraPoseAtThatTime) {
  const RollingShutterMotion m = OrbitMotion();
  const Pose T_world_camera = testing::LookAt(Eigen::Vector3d(0.8, 0, 1.3), Eigen::Vector3d(-1.6, 0, 0));
  const Eigen::Vector3d p_world(-1.0, 0.4, 0.3);
  const Eigen::Vector3d p0 = T_world_camera.inverse(Eigen::Isometry) * p_world;
  for (const double dt : {-0.0135, -0.004, 0.002, 0.0135}) {
    const Eigen::Vector3d exact = CameraPoseAtTime(T_world_camera, m, dt).inverse(Eigen::Isometry) * p_world;
    const Eigen::Vector3d first_order = PointAtTime(m, p0, dt);
    EXPECT_GT((exact - p0).norm(), 5e-4) << dt;  // the motion is not negligible
    EXPECT_LT((exact - first_order).norm(), 2e-4) << dt;
  }
  EXPECT_TRUE(CameraPoseAtTime(T_world_camera, m, 0.0).isApprox(T_world_camera, 0.0));
}

// A 27 ms readout on a 0.8 m orbit: the global-shutter refinement absorbs the shutter as pose
// error (centimetres); given the motion, the refinement recovers the frame-time pose.
TEST(RollingShutterTest, RefinementWithTheMotionRecoversTheFramePose) {
  testing::SyntheticScene scene;
  scene.camera.distortion = {-0.05, 0.01, 0, 0, 0};
  scene.readout_s = 0.027;
  scene.T_world_camera = testing::OrbitPoses(300, 0.8, 1.3, 0.0, 360.0, 1.6);
  std::mt19937_64 rng(3);
  double error_global = 0.0, error_aware = 0.0;
  int frames = 0;
  for (size_t f = 1; f + 1 < scene.T_world_camera.size(); f += 7) {
    CodeDetection code;
    testing::AddPatternPointsInFrame(scene, f, Pose::Identity(), 0.2, 0.0, rng, code);
    if (code.pattern_points.size() < testing::PatternModules().size()) continue;
    std::vector<Eigen::Vector3d> object;
    std::vector<Eigen::Vector2d> image;
    for (const PatternPoint& p : code.pattern_points) {
      object.push_back(ModuleCentreInMarker(0.2, p.module.x(), p.module.y()));
      image.push_back(p.pixel);
    }
    // The motion as the estimator has it: central differences of the true neighbour poses.
    const Pose& a = scene.T_world_camera[f - 1];
    const Pose& b = scene.T_world_camera[f + 1];
    const Pose& T = scene.T_world_camera[f];
    RollingShutterMotion motion;
    motion.readout_s = scene.readout_s;
    motion.image_height = scene.camera.height;
    const Eigen::AngleAxisd turn(Eigen::Matrix3d(a.linear().transpose() * b.linear()));
    motion.angular_velocity = turn.angle() * turn.axis() * 15.0;
    motion.linear_velocity = T.linear().transpose() * (b.translation() - a.translation()) * 15.0;

    const PnpResult ippe = SolveMarkerPose(object, image, scene.camera, PnpMethod::kIppe);
    ASSERT_EQ(ippe.status, PnpStatus::kOk);
    const PoseRefinement global = RefineMarkerPose(object, image, scene.camera, ippe.T_camera_marker, {});
    const PoseRefinement aware = RefineMarkerPose(object, image, scene.camera, ippe.T_camera_marker, {}, motion);
    ASSERT_TRUE(global.ok && aware.ok);
    const Eigen::Vector3d truth = CameraPositionInMarker(T.inverse(Eigen::Isometry));
    error_global += (CameraPositionInMarker(global.T_camera_marker) - truth).norm();
    error_aware += (CameraPositionInMarker(aware.T_camera_marker) - truth).norm();
    EXPECT_LT(aware.rms_px, 0.05) << f;  // the model explains the rows' times
    ++frames;
  }
  ASSERT_GT(frames, 20);
  EXPECT_GT(error_global / frames, 0.005);  // the shutter matters: > 5 mm a frame
  EXPECT_LT(error_aware, 0.05 * error_global);
}

// End to end: an orbit past upright codes with a 27 ms shutter. --rolling-shutter with the
// readout given, or estimated by the self-calibration, beats the global-shutter poses and rays.
class RollingShutterFlight : public ::testing::Test {
 protected:
  void SetUp() override { Build(0.027); }

  void Build(double readout_s) {
    scene = testing::SyntheticScene{};
    scene.camera.distortion = {-0.05, 0.01, 0, 0, 0};
    scene.readout_s = readout_s;
    scene.T_world_camera = testing::OrbitPoses(240, 0.8, 1.3, 0.0, 360.0, 1.6);
    for (int k = 0; k < 8; ++k) {
      const double a = 2.0 * M_PI * k / 8.0 + 0.3;
      scene.inventory.push_back(
          {"YS1:I:R" + std::to_string(k), Eigen::Vector3d(2.2 * std::cos(a), 2.2 * std::sin(a), 0.6 + 0.1 * k)});
    }
    frames = testing::SyntheticDetections(scene);
    std::mt19937_64 rng(5);
    const Pose T_world_ground = GroundMarkerPose(scene.ground);
    for (size_t f = 0; f < frames.size(); ++f) {
      for (CodeDetection& code : frames[f].codes) {
        Pose T_world_marker = T_world_ground;
        for (const testing::SyntheticInventory& item : scene.inventory) {
          if (item.payload == code.payload) T_world_marker = testing::InventoryMarkerPose(item.position);
        }
        testing::AddPatternPointsInFrame(scene, f, T_world_marker, 0.2, 0.1, rng, code);
      }
    }
    header = testing::SyntheticHeader(scene);
  }

  // Mean error over the codes; every code must be located.
  double MeanError(const EstimatorOptions& options, EstimateResult* result_out = nullptr) {
    const EstimateResult result = EstimatePositions(header, frames, options);
    double sum = 0.0;
    for (const testing::SyntheticInventory& item : scene.inventory) {
      bool found = false;
      for (const InventoryEstimate& e : result.inventory) {
        if (e.payload != item.payload) continue;
        found = e.status == InventoryStatus::kOk;
        sum += (e.position - item.position).norm();
      }
      EXPECT_TRUE(found) << item.payload;
    }
    if (result_out) *result_out = result;
    return sum / scene.inventory.size();
  }

  testing::SyntheticScene scene;
  std::vector<FrameDetections> frames;
  DetectionsHeader header;
};

EstimatorOptions BestWithoutCalibration() {
  EstimatorOptions options;
  ApplyMethodPreset("best", options);
  options.self_calibrate = false;
  options.reference_prior = ReferencePrior{};
  options.rolling_shutter = false;
  return options;
}

TEST_F(RollingShutterFlight, GivenReadoutRemovesTheShuttersError) {
  EstimatorOptions options = BestWithoutCalibration();
  const double global = MeanError(options);
  options.rolling_shutter = true;
  options.rolling_shutter_readout_s = 0.027;
  EstimateResult aware_result;
  const double aware = MeanError(options, &aware_result);
  EXPECT_GT(global, 0.004);  // the shutter costs millimetres here
  EXPECT_LT(aware, 0.05 * global) << "global " << global << " aware " << aware;
  std::cout << "mean error, global shutter " << global << " m, rolling-shutter aware " << aware << " m\n";
  EXPECT_DOUBLE_EQ(aware_result.rolling_shutter_readout_s, 0.027);
  EXPECT_EQ(aware_result.rolling_shutter_readout_from, "given");
  // The motion is recorded per posed frame with a posed neighbour: the orbit turns about the
  // world's vertical at 2 pi over 239 frames (a few frames where the ground code leaves the
  // image are posed worse, and their differences with them).
  const double rate = 2.0 * M_PI * 30.0 / 239.0;
  int with_motion = 0, near_rate = 0;
  for (const FrameEstimate& f : aware_result.frames) {
    if (!f.pose.rolling_shutter.active()) continue;
    ++with_motion;
    const Eigen::Vector3d w_world = f.pose.T_world_camera.linear() * f.pose.rolling_shutter.angular_velocity;
    near_rate += std::abs(w_world.z() - rate) < 0.02;
  }
  EXPECT_GT(with_motion, 200);
  EXPECT_GT(near_rate, 0.95 * with_motion);
}

TEST_F(RollingShutterFlight, ReadoutFromTheSelfCalibration) {
  EstimatorOptions options = BestWithoutCalibration();
  options.self_calibrate = true;
  const double global = MeanError(options);
  options.rolling_shutter = true;
  EstimateResult result;
  const double aware = MeanError(options, &result);
  ASSERT_TRUE(result.calibration.ok());
  EXPECT_EQ(result.rolling_shutter_readout_from, "calibration");
  EXPECT_NEAR(result.rolling_shutter_readout_s, 0.027, 0.003);
  EXPECT_LT(aware, 0.1 * global) << "global " << global << " aware " << aware;
  std::cout << "mean error, global shutter " << global << " m, rolling-shutter aware " << aware << " m, readout "
            << result.rolling_shutter_readout_s << " s\n";
}

// A global-shutter flight: the calibrated readout is within 3 sd of zero, so none is used and
// the estimate is the one without the switch.
// Without a calibration or a given readout, the readout that best fits the refined poses.
TEST_F(RollingShutterFlight, ReadoutFromThePoses) {
  EstimatorOptions options = BestWithoutCalibration();
  const double global = MeanError(options);
  options.rolling_shutter = true;
  EstimateResult result;
  const double aware = MeanError(options, &result);
  EXPECT_EQ(result.rolling_shutter_readout_from, "poses");
  EXPECT_GT(result.rolling_shutter_readout_sd_s, 0.0);
  EXPECT_NEAR(result.rolling_shutter_readout_s, 0.027, std::max(3.0 * result.rolling_shutter_readout_sd_s, 0.002));
  EXPECT_LT(aware, 0.1 * global) << "global " << global << " aware " << aware;
  std::cout << "readout from the poses " << result.rolling_shutter_readout_s << " +- "
            << result.rolling_shutter_readout_sd_s << " s; mean error " << global << " -> " << aware << " m\n";
}

TEST_F(RollingShutterFlight, AGlobalShutterFlightIsLeftAsItIs) {
  Build(0.0);
  EstimatorOptions options = BestWithoutCalibration();
  options.self_calibrate = true;
  EstimateResult plain, aware;
  MeanError(options, &plain);
  options.rolling_shutter = true;
  MeanError(options, &aware);
  ASSERT_TRUE(aware.calibration.ok());
  EXPECT_LT(aware.calibration.readout_s, 3.0 * aware.calibration.readout_sd_s);
  EXPECT_EQ(aware.rolling_shutter_readout_s, 0.0);
  EXPECT_EQ(aware.rolling_shutter_readout_from, "none");
  ASSERT_EQ(plain.inventory.size(), aware.inventory.size());
  for (size_t k = 0; k < plain.inventory.size(); ++k) {
    EXPECT_EQ(plain.inventory[k].position, aware.inventory[k].position) << plain.inventory[k].payload;
  }
  // Without the calibration the poses' own fit finds no readout either.
  options.self_calibrate = false;
  EstimateResult from_poses;
  MeanError(options, &from_poses);
  EXPECT_EQ(from_poses.rolling_shutter_readout_from, "none") << from_poses.rolling_shutter_readout_s;
  EXPECT_EQ(from_poses.rolling_shutter_readout_s, 0.0);
}

TEST(RollingShutterOptionsTest, NeedsThePoseRefinementAndAReadoutInSeconds) {
  EstimatorOptions options;
  options.rolling_shutter = true;
  try {
    options.Check();
    FAIL() << "no error";
  } catch (const OptionError& e) {
    EXPECT_EQ(e.field(), "rolling_shutter");
  }
  options.refine_pose = true;
  EXPECT_NO_THROW(options.Check());
  for (const double bad : {-0.01, 2.0, std::nan("")}) {
    options.rolling_shutter_readout_s = bad;
    try {
      options.Check();
      FAIL() << "no error for " << bad;
    } catch (const OptionError& e) {
      EXPECT_EQ(e.field(), "rolling_shutter_readout_s");
    }
  }
}

}  // namespace
}  // namespace yardstick
