#include "core/pose.h"

#include <gtest/gtest.h>

#include <fstream>

#include "core/error.h"
#include "core/payload.h"

namespace yardstick {
namespace {

TEST(PoseTest, GroundMarkerYawIsCounterClockwiseAboutZ) {
  GroundPayload g;
  g.id = "0";
  g.x_mm = 1000;
  g.y_mm = -500;
  g.yaw_deg = 90;
  const Pose T_world_marker = GroundMarkerPose(g);
  EXPECT_TRUE((T_world_marker * Eigen::Vector3d(0, 0, 0)).isApprox(Eigen::Vector3d(1.0, -0.5, 0.0)));
  EXPECT_TRUE((T_world_marker.linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY()));
  EXPECT_TRUE((T_world_marker.linear() * Eigen::Vector3d::UnitZ()).isApprox(Eigen::Vector3d::UnitZ()));
}

TEST(PoseTest, TumRoundTrip) {
  Pose T = Pose::Identity();
  T.linear() = Eigen::AngleAxisd(2.5, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(1.25, -3.5, 7.125);
  const std::string path = ::testing::TempDir() + "tum_test.txt";
  {
    std::ofstream out(path);
    out << "# timestamp tx ty tz qx qy qz qw\n" << FormatTumLine({0.5, T}) << "\n";
  }
  const std::vector<TumPose> poses = ReadTumFile(path);
  ASSERT_EQ(poses.size(), 1u);
  EXPECT_DOUBLE_EQ(poses[0].timestamp_s, 0.5);
  EXPECT_TRUE(poses[0].T_world_camera.isApprox(T, 1e-14));
  {
    std::ofstream out(path);
    out << "0 1 2 3 0 0 0\n";
  }
  EXPECT_THROW(ReadTumFile(path), InputError);
}

TEST(PoseTest, JsonRoundTripAndRejection) {
  Pose T = Pose::Identity();
  T.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(1, 2, 3);
  EXPECT_TRUE(PoseFromJson(PoseToJson(T), "pose").isApprox(T, 1e-15));
  Json bad = PoseToJson(T);
  bad[0][0] = 2.0;
  EXPECT_THROW(PoseFromJson(bad, "pose"), InputError);
  EXPECT_THROW(PoseFromJson(Json::array({1, 2}), "pose"), InputError);
}

}  // namespace
}  // namespace yardstick
