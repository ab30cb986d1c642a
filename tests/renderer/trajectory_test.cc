#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Geometry>

#include "renderer/trajectory.h"

namespace yardstick {
namespace {

Pose At(const Eigen::Vector3d& position, double yaw_deg) {
  return HeadingPitchPose(position, yaw_deg * M_PI / 180.0, -20.0 * M_PI / 180.0);
}

double AngleBetween(const Pose& a, const Pose& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}

TEST(TrajectoryTest, PassesThroughKeyframesAndClamps) {
  const std::vector<TrajectoryKeyframe> keys = {
      {0.0, At({0, 0, 1}, 0)}, {0.4, At({1, 0.5, 1.2}, 30)}, {1.0, At({1.5, 2, 1.1}, 80)}, {1.7, At({0, 3, 1.5}, 150)}};
  const Trajectory trajectory(keys);
  for (const TrajectoryKeyframe& k : keys) {
    const Pose p = trajectory.PoseAt(k.time_s);
    EXPECT_LT((p.translation() - k.T_world_camera.translation()).norm(), 1e-12);
    EXPECT_LT(AngleBetween(p, k.T_world_camera), 1e-9);
  }
  EXPECT_LT((trajectory.PoseAt(-5).translation() - keys.front().T_world_camera.translation()).norm(), 1e-12);
  EXPECT_LT((trajectory.PoseAt(9).translation() - keys.back().T_world_camera.translation()).norm(), 1e-12);
}

TEST(TrajectoryTest, ReproducesUniformMotionExactly) {
  // Catmull-Rom with finite-difference tangents is exact for constant velocity, even with
  // uneven keyframe spacing.
  const Eigen::Vector3d p0(1, -2, 1.5), v(0.4, 0.3, -0.1);
  std::vector<TrajectoryKeyframe> keys;
  for (double t : {0.0, 0.3, 0.5, 1.1, 1.6}) keys.push_back({t, At(p0 + v * t, 10)});
  const Trajectory trajectory(keys);
  for (double t = 0.0; t <= 1.6; t += 0.037) {
    EXPECT_LT((trajectory.PoseAt(t).translation() - (p0 + v * t)).norm(), 1e-12) << t;
  }
}

TEST(TrajectoryTest, SlerpsRotationAtConstantRate) {
  const Trajectory trajectory({{0.0, At({0, 0, 1}, 0)}, {1.0, At({0, 0, 1}, 60)}});
  // Halfway between yaw 0 and yaw 60 (same pitch): yaw 30.
  const Pose mid = trajectory.PoseAt(0.5);
  EXPECT_LT(AngleBetween(mid, At({0, 0, 1}, 30)), 1e-9);
  const double a = AngleBetween(trajectory.PoseAt(0.0), trajectory.PoseAt(0.25));
  const double b = AngleBetween(trajectory.PoseAt(0.25), trajectory.PoseAt(0.5));
  EXPECT_NEAR(a, b, 1e-9);
}

TEST(TrajectoryTest, PositionIsSmoothAcrossKeyframes) {
  const Trajectory trajectory(
      {{0.0, At({0, 0, 1}, 0)}, {1.0, At({1, 1, 1}, 0)}, {2.0, At({2, 0, 1}, 0)}, {3.0, At({3, 1, 1}, 0)}});
  const double h = 1e-6;
  for (double t : {1.0, 2.0}) {
    const Eigen::Vector3d left = (trajectory.PoseAt(t).translation() - trajectory.PoseAt(t - h).translation()) / h;
    const Eigen::Vector3d right = (trajectory.PoseAt(t + h).translation() - trajectory.PoseAt(t).translation()) / h;
    EXPECT_LT((left - right).norm(), 1e-4) << "velocity jumps at t = " << t;
  }
}

TEST(TrajectoryTest, RejectsUnorderedKeyframes) {
  EXPECT_THROW(Trajectory({{0.0, Pose::Identity()}, {0.0, Pose::Identity()}}), std::invalid_argument);
  EXPECT_THROW(Trajectory({}), std::invalid_argument);
}

TEST(TrajectoryTest, LookAtPoseAxes) {
  const Pose pose = LookAtPose({0, 0, 2}, {3, 0, 0});
  const Eigen::Vector3d z = pose.linear().col(2), x = pose.linear().col(0), y = pose.linear().col(1);
  EXPECT_LT((z - Eigen::Vector3d(3, 0, -2).normalized()).norm(), 1e-12);
  EXPECT_NEAR(x.z(), 0.0, 1e-12);   // no roll: image x is horizontal
  EXPECT_LT(y.z(), 0.0);            // image y points down
  EXPECT_NEAR(x.y(), -1.0, 1e-12);  // looking along +x, image right is world -y
  EXPECT_NEAR(pose.linear().determinant(), 1.0, 1e-12);
  // The target projects onto the optical axis.
  const Eigen::Vector3d target_camera = pose.inverse() * Eigen::Vector3d(3, 0, 0);
  EXPECT_NEAR(target_camera.x(), 0.0, 1e-12);
  EXPECT_NEAR(target_camera.y(), 0.0, 1e-12);
  // Straight down is allowed.
  EXPECT_NEAR(LookAtPose({0, 0, 2}, {0, 0, 0}).linear().determinant(), 1.0, 1e-12);
}

TEST(TrajectoryTest, OrbitStaysOnItsCircleAndLooksAcross) {
  TrajectorySpec spec;
  spec.type = TrajectoryType::kOrbit;
  spec.radius_m = 0.8;
  spec.altitude_m = 1.3;
  spec.duration_s = 10.0;
  spec.look_across_m = 1.6;
  const Trajectory trajectory(BuildTrajectoryKeyframes(spec, 0));
  for (double t = 0.0; t <= 10.0; t += 0.45) {
    const Pose p = trajectory.PoseAt(t);
    EXPECT_NEAR(p.translation().head<2>().norm(), 0.8, 2e-3) << t;  // Catmull-Rom chords of a circle at 10 Hz
    EXPECT_NEAR(p.translation().z(), 1.3, 1e-9);
    // The optical axis points across the centre: its horizontal part opposes the position.
    const Eigen::Vector2d axis = p.linear().col(2).head<2>().normalized();
    EXPECT_LT(axis.dot(p.translation().head<2>().normalized()), -0.99) << t;
  }
  EXPECT_NEAR(trajectory.end_time(), 10.0, 1e-12);
}

TEST(TrajectoryTest, LineBySpeedAndWaypointsByLegs) {
  TrajectorySpec line;
  line.type = TrajectoryType::kLine;
  line.from = {0, 0, 1};
  line.to = {4, 0, 1};
  line.speed_mps = 2.0;
  line.aim.pitch_deg = -30;
  const Trajectory a(BuildTrajectoryKeyframes(line, 0));
  EXPECT_NEAR(a.end_time(), 2.0, 1e-12);
  EXPECT_LT((a.PoseAt(1.0).translation() - Eigen::Vector3d(2, 0, 1)).norm(), 1e-12);
  EXPECT_NEAR(a.PoseAt(1.0).linear().col(2).z(), -0.5, 1e-12);  // sin(-30 deg)

  TrajectorySpec waypoints;
  waypoints.type = TrajectoryType::kWaypoints;
  waypoints.waypoints = {{{0, 0, 1}, {Eigen::Vector3d(5, 0, 0), {}, 0}, 1.0, 0.5},
                         {{0, 3, 1}, {Eigen::Vector3d(5, 0, 0), {}, 0}, 1.5, 0.0}};
  const std::vector<TrajectoryKeyframe> keys = BuildTrajectoryKeyframes(waypoints, 0);
  ASSERT_EQ(keys.size(), 3u);  // hover adds a keyframe
  EXPECT_NEAR(keys[1].time_s, 0.5, 1e-12);
  EXPECT_NEAR(keys[2].time_s, 0.5 + 3.0 / 1.5, 1e-12);
}

TEST(TrajectoryTest, LawnmowerVisitsLanesLookingDown) {
  TrajectorySpec spec;
  spec.type = TrajectoryType::kLawnmower;
  spec.x_range = {-2, 2};
  spec.y_range = {-1, 1};
  spec.lane_spacing_m = 1.0;
  spec.altitude_m = 3.0;
  spec.speed_mps = 1.0;
  spec.aim.pitch_deg = -90;
  const Trajectory trajectory(BuildTrajectoryKeyframes(spec, 0));
  EXPECT_NEAR(trajectory.end_time(), 3 * 4.0 + 2 * 1.0, 1e-9);  // three lanes and two turns
  EXPECT_NEAR(trajectory.PoseAt(2.0).linear().col(2).z(), -1.0, 1e-9);
  EXPECT_NEAR(trajectory.PoseAt(4.5).translation().y(), -0.5, 1e-9);
}

TEST(TrajectoryTest, JitterIsSeededAndBounded) {
  TrajectorySpec spec;
  spec.type = TrajectoryType::kOrbit;
  spec.radius_m = 1.0;
  spec.altitude_m = 1.5;
  spec.duration_s = 4.0;
  spec.jitter.hover_wobble_m = 0.03;
  spec.jitter.yaw_noise_deg = 1.0;
  const auto a = BuildTrajectoryKeyframes(spec, 7), b = BuildTrajectoryKeyframes(spec, 7),
             c = BuildTrajectoryKeyframes(spec, 8);
  ASSERT_EQ(a.size(), b.size());
  double differs = 0.0;
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].T_world_camera.matrix(), b[i].T_world_camera.matrix());
    differs += (a[i].T_world_camera.translation() - c[i].T_world_camera.translation()).norm();
    EXPECT_NEAR(a[i].T_world_camera.translation().z(), 1.5, 0.03 + 1e-12);
  }
  EXPECT_GT(differs, 1e-3);
}

}  // namespace
}  // namespace yardstick
