#include "estimator/pose/drone_pose.h"

#include <gtest/gtest.h>

#include <numbers>
#include <random>
#include <utility>

#include <Eigen/Geometry>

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

// A code read mirrored is the code's mirror image: counted, and neither a ground code for the
// pose nor an inventory sighting, though its payload is valid.
TEST(DronePoseTest, MirroredCodesAreCountedAndUsedForNothing) {
  FrameDetections frame;
  frame.codes = {Square("YS1:G:0:+0:+0:+0:0:200", 0, 0, 20), Square("YS1:I:A", 0, 0, 10),
                 Square("YS1:G:1:+1000:+0:+0:0:200", 0, 0, 30), Square("YS1:I:B", 0, 0, 10)};
  frame.codes[2].mirrored = true;
  frame.codes[3].mirrored = true;
  const ClassifiedCodes c = ClassifyCodes(frame);
  EXPECT_EQ(c.mirrored, 2);
  EXPECT_EQ(c.outside_schema, 0);
  ASSERT_EQ(c.ground.size(), 1u);
  EXPECT_EQ(c.ground[0].code, 0);
  ASSERT_EQ(c.inventory.size(), 1u);
  EXPECT_EQ(c.inventory[0].payload, "YS1:I:A");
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

// ---- Several reference codes per frame (--all-references) and site maps (--site-map) ----

const CameraModel& DistortedCamera() {
  static const CameraModel camera = [] {
    CameraModel c = CameraModel::FromFieldOfView(1440, 1440, 70.0);
    c.distortion = {-0.05, 0.01, 0, 0, 0};
    return c;
  }();
  return camera;
}

GroundPayload Ground(const std::string& id, int x_mm, int y_mm, int yaw_deg) {
  GroundPayload g = testing::PaperGroundPayload();
  g.id = id;
  g.x_mm = x_mm;
  g.y_mm = y_mm;
  g.yaw_deg = yaw_deg;
  return g;
}

void Jitter(CodeDetection& code, double sigma, std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, sigma);
  for (Eigen::Vector2d& p : code.datazone) p += Eigen::Vector2d(n(rng), n(rng));
}

TEST(DronePoseTest, AllReferencesSolveOnePoseFromEveryGroundCode) {
  const Pose T_world_camera = testing::LookAt({0.9, 0.3, 1.3}, {-0.4, 0.0, 0.0});
  const std::vector<GroundPayload> grounds = {Ground("0", 0, 0, 0), Ground("1", -600, 350, 30),
                                              Ground("2", -500, -400, 300)};
  ReferenceOptions all;
  all.all_references = true;
  double error_one = 0.0, error_all = 0.0;
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 40; ++trial) {
    FrameDetections frame;
    for (const GroundPayload& g : grounds) {
      CodeDetection code;
      code.payload = FormatGroundPayload(g);
      ASSERT_TRUE(testing::ProjectMarker(DistortedCamera(), T_world_camera, GroundMarkerPose(g), 0.2, code));
      if (trial > 0) Jitter(code, 0.2, rng);
      frame.codes.push_back(code);
    }
    const ClassifiedCodes codes = ClassifyCodes(frame);
    const FramePose one = EstimateFramePose(frame, codes, DistortedCamera(), KeypointSet::kDataZone, PnpMethod::kIppe);
    const FramePose joint =
        EstimateFramePose(frame, codes, DistortedCamera(), KeypointSet::kDataZone, PnpMethod::kIppe, false, all);
    ASSERT_EQ(one.status, FramePoseStatus::kOk);
    ASSERT_EQ(joint.status, FramePoseStatus::kOk);
    EXPECT_EQ(one.correspondences, 4);
    EXPECT_EQ(joint.correspondences, 12);
    EXPECT_EQ(joint.references, 3);
    const double e_one = (one.drone_position - T_world_camera.translation()).norm();
    const double e_all = (joint.drone_position - T_world_camera.translation()).norm();
    if (trial == 0) {  // exact projections: exact either way
      EXPECT_LT(e_one, 1e-9);
      EXPECT_LT(e_all, 1e-9);
      continue;
    }
    error_one += e_one;
    error_all += e_all;
  }
  // Three codes spread over a metre pin the pose down far better than the largest one alone.
  EXPECT_LT(error_all, 0.5 * error_one) << error_all / 39 << " vs " << error_one / 39 << " m";
}

TEST(DronePoseTest, AMisplacedReferenceIsLeftOut) {
  // Code 1 was moved 0.4 m after its payload was printed: it must not join the joint PnP.
  const Pose T_world_camera = testing::LookAt({0.9, 0.3, 1.3}, {-0.4, 0.0, 0.0});
  const GroundPayload true_place = Ground("1", -600, 350, 30);
  GroundPayload printed = true_place;
  printed.x_mm += 400;
  FrameDetections frame;
  for (const auto& [payload, pose] : {std::pair{Ground("0", 0, 0, 0), GroundMarkerPose(Ground("0", 0, 0, 0))},
                                      std::pair{printed, GroundMarkerPose(true_place)}}) {
    CodeDetection code;
    code.payload = FormatGroundPayload(payload);
    ASSERT_TRUE(testing::ProjectMarker(DistortedCamera(), T_world_camera, pose, 0.2, code));
    frame.codes.push_back(code);
  }
  ReferenceOptions all;
  all.all_references = true;
  const FramePose pose = EstimateFramePose(frame, ClassifyCodes(frame), DistortedCamera(), KeypointSet::kDataZone,
                                           PnpMethod::kIppe, false, all);
  ASSERT_EQ(pose.status, FramePoseStatus::kOk);
  EXPECT_EQ(pose.references, 1);
  EXPECT_EQ(pose.correspondences, 4);
  EXPECT_LT((pose.drone_position - T_world_camera.translation()).norm(), 1e-9);
}

TEST(DronePoseTest, SiteMapGivesAWallCodeItsPose) {
  // A code on a wall (facing -x, 1 m up) whose payload cannot say so: the site map does.
  Pose T_world_wall = Pose::Identity();
  T_world_wall.linear() << 0, 0, -1, -1, 0, 0, 0, 1, 0;  // x -> world -y, y -> world z, z -> world -x
  T_world_wall.translation() = Eigen::Vector3d(2.0, 0.2, 1.0);
  ASSERT_NEAR(T_world_wall.linear().determinant(), 1.0, 1e-12);
  const Pose T_world_camera = testing::LookAt({0.6, 0.0, 1.2}, {2.0, 0.2, 0.6});
  const GroundPayload wall = Ground("W1", 0, 0, 0);
  const GroundPayload floor = Ground("0", 1900, -300, 0);
  CodeDetection wall_code, floor_code;
  wall_code.payload = FormatGroundPayload(wall);
  floor_code.payload = FormatGroundPayload(floor);
  ASSERT_TRUE(testing::ProjectMarker(DistortedCamera(), T_world_camera, T_world_wall, 0.25, wall_code));
  ASSERT_TRUE(testing::ProjectMarker(DistortedCamera(), T_world_camera, GroundMarkerPose(floor), 0.2, floor_code));
  FrameDetections frame;
  frame.codes = {wall_code};
  ReferenceOptions with_map;
  with_map.site_map["W1"] = SiteReference{T_world_wall, 0.25};
  const FramePose mapped = EstimateFramePose(frame, ClassifyCodes(frame), DistortedCamera(), KeypointSet::kDataZone,
                                             PnpMethod::kIppe, false, with_map);
  ASSERT_EQ(mapped.status, FramePoseStatus::kOk);
  EXPECT_LT((mapped.drone_position - T_world_camera.translation()).norm(), 1e-9);
  const FramePose unmapped =
      EstimateFramePose(frame, ClassifyCodes(frame), DistortedCamera(), KeypointSet::kDataZone, PnpMethod::kIppe);
  ASSERT_EQ(unmapped.status, FramePoseStatus::kOk);
  EXPECT_GT((unmapped.drone_position - T_world_camera.translation()).norm(), 0.2);  // 0.47 m
  // The wall code and a floor code together are not coplanar: SQPnP solves them, still exactly.
  frame.codes = {wall_code, floor_code};
  with_map.all_references = true;
  const FramePose joint = EstimateFramePose(frame, ClassifyCodes(frame), DistortedCamera(), KeypointSet::kDataZone,
                                            PnpMethod::kIppe, true, with_map);
  ASSERT_EQ(joint.status, FramePoseStatus::kOk);
  EXPECT_EQ(joint.references, 2);
  EXPECT_FALSE(joint.has_alternative);
  EXPECT_LT((joint.drone_position - T_world_camera.translation()).norm(), 1e-6);
}

}  // namespace
}  // namespace yardstick
