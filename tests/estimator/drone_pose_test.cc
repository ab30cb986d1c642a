#include "estimator/pose/drone_pose.h"

#include <gtest/gtest.h>

#include <numbers>

#include "tests/support/synthetic_detections.h"

namespace yardstick {
namespace {

CodeDetection Square(const std::string& payload, double x, double y, double size) {
  CodeDetection code;
  code.payload = payload;
  code.quad = {Eigen::Vector2d(x, y), Eigen::Vector2d(x + size, y), Eigen::Vector2d(x + size, y + size),
               Eigen::Vector2d(x, y + size)};
  code.datazone = code.quad;
  code.centre = Eigen::Vector2d(x + size / 2, y + size / 2);
  return code;
}

TEST(DronePoseTest, QuadAreaIsTheShoelace) {
  EXPECT_DOUBLE_EQ(QuadArea(Square("", 10, 10, 4).quad), 16.0);  // image rows down: TL, TR, BR, BL
}

TEST(DronePoseTest, ClassifiesPayloads) {
  FrameDetections frame;
  frame.codes = {Square("YS1:I:B", 0, 0, 10),
                 Square("YS1:G:0:+0:+0:+0:0:200", 0, 0, 20),
                 Square("hello", 0, 0, 10),
                 Square("YS1:I:A", 0, 0, 10),
                 Square("YS1:G:1:+1000:+0:+0:0:200", 0, 0, 30),
                 Square("YS1:I:B", 50, 50, 12),              // the same payload again, larger
                 Square("YS1:G:0:+0:+0:+0:0:0", 0, 0, 40)};  // side 0: outside the schema
  const ClassifiedCodes c = ClassifyCodes(frame);
  EXPECT_EQ(c.outside_schema, 2);
  EXPECT_EQ(c.duplicates, 1);
  ASSERT_EQ(c.ground.size(), 2u);
  EXPECT_EQ(c.ground[0].code, 4);  // largest first
  EXPECT_EQ(c.ground[1].code, 1);
  ASSERT_EQ(c.inventory.size(), 2u);
  EXPECT_EQ(c.inventory[0].payload, "YS1:I:A");
  EXPECT_EQ(c.inventory[1].payload, "YS1:I:B");
  EXPECT_EQ(c.inventory[1].code, 5);
  EXPECT_EQ(c.inventory[1].item, "B");
}

TEST(DronePoseTest, WorldPoseThroughTheGroundPayload) {
  // A ground code at (1, -0.5, 0) turned 90 degrees: the drone's world pose comes out exactly.
  GroundPayload ground = testing::PaperGroundPayload();
  ground.x_mm = 1000;
  ground.y_mm = -500;
  ground.yaw_deg = 90;
  const Pose T_world_marker = GroundMarkerPose(ground);
  const CameraModel camera = CameraModel::FromFieldOfView(1440, 1440, 70.0);
  const Pose T_world_camera = testing::LookAt({1.8, 0.3, 1.3}, {0.9, -0.6, 0.0});
  CodeDetection code;
  code.payload = FormatGroundPayload(ground);
  ASSERT_TRUE(testing::ProjectMarker(camera, T_world_camera, T_world_marker, 0.2, code));
  FrameDetections frame;
  frame.codes = {code};
  for (KeypointSet keypoints : {KeypointSet::kQuad, KeypointSet::kDataZone}) {
    const FramePose pose = EstimateFramePose(frame, ClassifyCodes(frame), camera, keypoints, PnpMethod::kIppe);
    ASSERT_EQ(pose.status, FramePoseStatus::kOk);
    EXPECT_EQ(pose.ground_code, 0);
    EXPECT_EQ(pose.ground_payload, code.payload);
    EXPECT_LT((pose.drone_position - T_world_camera.translation()).norm(), 1e-9);
    EXPECT_LT((pose.T_world_camera.matrix() - T_world_camera.matrix()).norm(), 1e-9);
    // D = T_world_marker * (-R^T t).
    EXPECT_LT((T_world_marker * CameraPositionInMarker(pose.T_camera_marker) - pose.drone_position).norm(), 1e-12);
  }
}

TEST(DronePoseTest, GroundCodeTurnedByEachQuarter) {
  const CameraModel camera = CameraModel::FromFieldOfView(1440, 1440, 70.0);
  const Pose T_world_camera = testing::LookAt({-0.4, 1.1, 1.4}, {0.2, -0.3, 0.0});
  for (int yaw : {0, 90, 180, 270, 33}) {
    GroundPayload ground = testing::PaperGroundPayload();
    ground.yaw_deg = yaw;
    ground.x_mm = 200;
    ground.z_mm = 50;  // a code on a low box
    ground.side_mm = 150;
    CodeDetection code;
    code.payload = FormatGroundPayload(ground);
    ASSERT_TRUE(testing::ProjectMarker(camera, T_world_camera, GroundMarkerPose(ground), 0.15, code));
    FrameDetections frame;
    frame.codes = {code};
    for (KeypointSet keypoints : {KeypointSet::kQuad, KeypointSet::kDataZone}) {
      for (PnpMethod method : {PnpMethod::kIppe, PnpMethod::kIppeSquare, PnpMethod::kSqpnp}) {
        const FramePose pose = EstimateFramePose(frame, ClassifyCodes(frame), camera, keypoints, method);
        ASSERT_EQ(pose.status, FramePoseStatus::kOk);
        EXPECT_LT((pose.T_world_camera.matrix() - T_world_camera.matrix()).norm(), 1e-9) << "yaw " << yaw;
      }
    }
  }
}

TEST(DronePoseTest, LargestGroundCodeIsUsed) {
  const CameraModel camera = CameraModel::FromFieldOfView(1440, 1440, 70.0);
  const Pose T_world_camera = testing::LookAt({0.8, 0.2, 1.3}, {-0.5, 0.0, 0.0});
  GroundPayload near = testing::PaperGroundPayload();
  GroundPayload far = testing::PaperGroundPayload();
  far.id = "1";
  far.x_mm = -1500;
  CodeDetection a, b;
  a.payload = FormatGroundPayload(far);
  b.payload = FormatGroundPayload(near);
  ASSERT_TRUE(testing::ProjectMarker(camera, T_world_camera, GroundMarkerPose(far), 0.2, a));
  ASSERT_TRUE(testing::ProjectMarker(camera, T_world_camera, GroundMarkerPose(near), 0.2, b));
  FrameDetections frame;
  frame.codes = {a, b};
  const FramePose pose = EstimateFramePose(frame, ClassifyCodes(frame), camera, KeypointSet::kQuad, PnpMethod::kIppe);
  ASSERT_EQ(pose.status, FramePoseStatus::kOk);
  EXPECT_EQ(pose.ground_code, 1);  // the nearer code is the larger one
  EXPECT_LT((pose.drone_position - T_world_camera.translation()).norm(), 1e-9);
}

TEST(DronePoseTest, StatusesWithoutAUsableGroundCode) {
  const CameraModel camera = CameraModel::FromFieldOfView(1440, 1440, 70.0);
  FrameDetections frame;
  frame.codes = {Square("YS1:I:A", 0, 0, 10), Square("YS1:G:bad", 0, 0, 10)};
  FramePose pose = EstimateFramePose(frame, ClassifyCodes(frame), camera, KeypointSet::kQuad, PnpMethod::kIppe);
  EXPECT_EQ(pose.status, FramePoseStatus::kNoGroundCode);
  // A ground code whose points are all on one spot: PnP fails or lands behind the camera.
  frame.codes = {Square("YS1:G:0:+0:+0:+0:0:200", 5, 5, 0)};
  pose = EstimateFramePose(frame, ClassifyCodes(frame), camera, KeypointSet::kQuad, PnpMethod::kIppe);
  if (pose.status == FramePoseStatus::kOk) {
    EXPECT_TRUE(pose.T_world_camera.matrix().allFinite());
  } else {
    EXPECT_EQ(pose.status, FramePoseStatus::kPnpFailed);
  }
}

}  // namespace
}  // namespace yardstick
