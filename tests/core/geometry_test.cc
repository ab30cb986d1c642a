#include "core/geometry.h"

#include <gtest/gtest.h>

#include <array>
#include <stdexcept>
#include <vector>

namespace yardstick {
namespace {

TEST(GeometryTest, ApplyHomographyDividesByTheThirdRow) {
  // x' = (2x + 1) / (0.1x + 1), y' = (3y - 2) / (0.1x + 1).
  const cv::Matx33d h(2, 0, 1, 0, 3, -2, 0.1, 0, 1);
  const cv::Point2d p = ApplyHomography(h, cv::Point2d(10, 4));
  EXPECT_DOUBLE_EQ(p.x, 21.0 / 2.0);
  EXPECT_DOUBLE_EQ(p.y, 10.0 / 2.0);
  Eigen::Matrix3d e;
  e << 2, 0, 1, 0, 3, -2, 0.1, 0, 1;
  const Eigen::Vector2d q = ApplyHomography(e, Eigen::Vector2d(10, 4));
  EXPECT_DOUBLE_EQ(q.x(), 21.0 / 2.0);
  EXPECT_DOUBLE_EQ(q.y(), 10.0 / 2.0);
}

TEST(GeometryTest, ApplyHomographyOfTheIdentityIsThePoint) {
  const cv::Point2d p = ApplyHomography(cv::Matx33d::eye(), cv::Point2d(-3.25, 7.5));
  EXPECT_EQ(p, cv::Point2d(-3.25, 7.5));
  EXPECT_EQ(ApplyHomography(Eigen::Matrix3d::Identity(), Eigen::Vector2d(-3.25, 7.5)), Eigen::Vector2d(-3.25, 7.5));
}

TEST(GeometryTest, PolygonAreaIsTheShoelaceForAnyVertexCount) {
  // Image rows down: TL, TR, BR, BL runs clockwise on screen and has a positive signed area.
  const std::array<Eigen::Vector2d, 4> square = {Eigen::Vector2d(10, 10), Eigen::Vector2d(14, 10),
                                                 Eigen::Vector2d(14, 14), Eigen::Vector2d(10, 14)};
  EXPECT_DOUBLE_EQ(SignedPolygonArea(square), 16.0);
  EXPECT_DOUBLE_EQ(PolygonArea(square), 16.0);
  const std::array<Eigen::Vector2d, 4> reversed = {square[0], square[3], square[2], square[1]};
  EXPECT_DOUBLE_EQ(SignedPolygonArea(reversed), -16.0);
  EXPECT_DOUBLE_EQ(PolygonArea(reversed), 16.0);
  const std::vector<cv::Point2d> triangle = {{0, 0}, {4, 0}, {0, 3}};
  EXPECT_DOUBLE_EQ(PolygonArea(triangle), 6.0);
  // An L of three unit squares.
  const std::vector<Eigen::Vector2d> l_shape = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  EXPECT_DOUBLE_EQ(PolygonArea(l_shape), 3.0);
}

TEST(GeometryTest, PolygonAreaIsTheSameForBothPointTypes) {
  const std::array<cv::Point2d, 4> cv_quad = {cv::Point2d(1.5, 2.25), cv::Point2d(9.75, 3.0), cv::Point2d(8.0, 11.5),
                                              cv::Point2d(0.5, 9.0)};
  std::array<Eigen::Vector2d, 4> eigen_quad;
  for (int i = 0; i < 4; ++i) eigen_quad[i] = Eigen::Vector2d(cv_quad[i].x, cv_quad[i].y);
  EXPECT_EQ(SignedPolygonArea(cv_quad), SignedPolygonArea(eigen_quad));
  EXPECT_EQ(PolygonArea(cv_quad), PolygonArea(eigen_quad));
  EXPECT_GT(SignedPolygonArea(cv_quad), 0.0);
}

void ExpectRotation(const Pose& pose) {
  EXPECT_LT((pose.linear().transpose() * pose.linear() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_NEAR(pose.linear().determinant(), 1.0, 1e-12);
}

TEST(GeometryTest, LookAtPoseAimsTheOpticalAxisWithImageUpTowardsTheSky) {
  const Eigen::Vector3d position(1.2, -0.4, 1.3), target(-0.3, 0.2, 0.0);
  const Pose T_world_camera = LookAtPose(position, target);
  ExpectRotation(T_world_camera);
  EXPECT_EQ(T_world_camera.translation(), position);
  const Eigen::Vector3d z = T_world_camera.linear().col(2);
  EXPECT_LT((z - (target - position).normalized()).norm(), 1e-12);
  EXPECT_NEAR(T_world_camera.linear().col(0).z(), 0.0, 1e-12);  // image x stays horizontal
  EXPECT_LT(T_world_camera.linear().col(1).z(), 0.0);           // image y (down) points down
  // The target lands on the optical axis, in front of the camera.
  const Eigen::Vector3d target_camera = T_world_camera.inverse() * target;
  EXPECT_NEAR(target_camera.x(), 0.0, 1e-12);
  EXPECT_NEAR(target_camera.y(), 0.0, 1e-12);
  EXPECT_GT(target_camera.z(), 0.0);
}

TEST(GeometryTest, LookAtPoseStraightDownKeepsImageUpAlongWorldY) {
  const Pose T_world_camera = LookAtPose({0.5, 0.5, 2.0}, {0.5, 0.5, 0.0});
  ExpectRotation(T_world_camera);
  EXPECT_LT((T_world_camera.linear().col(2) - Eigen::Vector3d(0, 0, -1)).norm(), 1e-12);
  EXPECT_LT((T_world_camera.linear().col(0) - Eigen::Vector3d(1, 0, 0)).norm(), 1e-12);
  EXPECT_LT((T_world_camera.linear().col(1) - Eigen::Vector3d(0, -1, 0)).norm(), 1e-12);  // image up = world +y
}

TEST(GeometryTest, LookAtPoseRefusesATargetAtThePosition) {
  EXPECT_THROW(LookAtPose({1, 2, 3}, {1, 2, 3}), std::invalid_argument);
}

}  // namespace
}  // namespace yardstick
