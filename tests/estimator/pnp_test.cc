#include "estimator/pose/pnp.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "core/error.h"
#include "tests/support/synthetic_detections.h"

namespace yardstick {
namespace {

using testing::LookAt;
using testing::ProjectMarker;
using testing::Rolled;

constexpr double kSide = 0.2;

// A 0.2 m code at the origin seen from several poses: near and far, frontal to 60 degrees,
// rolled, off-centre in the image.
std::vector<Pose> ViewPoses() {
  const double pi = std::numbers::pi;
  return {
      LookAt({0.3, 0.2, 1.5}, {0, 0, 0}),
      LookAt({1.2, 0.4, 1.3}, {0, 0, 0}),                     // paper_yard-like, ~45 deg
      Rolled(LookAt({-2.0, 1.0, 1.5}, {0.3, -0.2, 0}), 0.7),  // ~56 deg, off-centre
      Rolled(LookAt({0.1, -2.5, 1.5}, {0, 0, 0}), pi),        // upside down
      LookAt({0.5, 0.5, 3.5}, {0.6, -0.4, 0}),
      Rolled(LookAt({0.6, -0.8, 0.9}, {-0.1, 0.1, 0}), -1.2),
  };
}

CameraModel Camera() { return CameraModel::FromFieldOfView(1440, 1440, 70.0); }

double PositionError(const PnpResult& r, const Pose& T_world_camera) {
  return (CameraPositionInMarker(r.T_camera_marker) - T_world_camera.translation()).norm();
}

TEST(PnpTest, NamesRoundTrip) {
  for (PnpMethod m :
       {PnpMethod::kEpnp, PnpMethod::kIppe, PnpMethod::kIppeSquare, PnpMethod::kSqpnp, PnpMethod::kIterative}) {
    EXPECT_EQ(ParsePnpMethod(ToString(m)), m);
  }
  EXPECT_EQ(ParseKeypointSet("quad"), KeypointSet::kQuad);
  EXPECT_EQ(ParseKeypointSet("datazone"), KeypointSet::kDataZone);
  EXPECT_THROW(ParsePnpMethod("p3p"), InputError);
  try {
    ParseKeypointSet("corners");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--keypoints"), std::string::npos);
  }
}

TEST(PnpTest, IppeSquareOnlyForTheQuad) {
  EXPECT_EQ(EffectivePnpMethod(PnpMethod::kIppeSquare, KeypointSet::kQuad), PnpMethod::kIppeSquare);
  EXPECT_EQ(EffectivePnpMethod(PnpMethod::kIppeSquare, KeypointSet::kDataZone), PnpMethod::kIppe);
  EXPECT_EQ(EffectivePnpMethod(PnpMethod::kEpnp, KeypointSet::kDataZone), PnpMethod::kEpnp);
  // Our quad order is OpenCV's IPPE_SQUARE order: (-s/2, s/2), (s/2, s/2), (s/2, -s/2), (-s/2, -s/2).
  const auto quad = MarkerKeypoints(KeypointSet::kQuad, kSide);
  const double h = kSide / 2;
  const Eigen::Vector3d expected[4] = {{-h, h, 0}, {h, h, 0}, {h, -h, 0}, {-h, -h, 0}};
  for (int i = 0; i < 4; ++i) EXPECT_LT((quad[i] - expected[i]).norm(), 1e-15);
}

// IPPE, IPPE_SQUARE, SQPnP and the iterative solver recover the exact pose on exact data.
TEST(PnpTest, ExactSolversOnExactProjections) {
  const CameraModel camera = Camera();
  for (KeypointSet keypoints : {KeypointSet::kQuad, KeypointSet::kDataZone}) {
    for (PnpMethod method : {PnpMethod::kIppe, PnpMethod::kIppeSquare, PnpMethod::kSqpnp, PnpMethod::kIterative}) {
      const PnpMethod effective = EffectivePnpMethod(method, keypoints);
      for (const Pose& pose : ViewPoses()) {
        CodeDetection code;
        ASSERT_TRUE(ProjectMarker(camera, pose, Pose::Identity(), kSide, code));
        const PnpResult r =
            SolveMarkerPose(MarkerKeypoints(keypoints, kSide), DetectionKeypoints(code, keypoints), camera, effective);
        ASSERT_EQ(r.status, PnpStatus::kOk) << ToString(method) << " " << ToString(keypoints);
        EXPECT_LT(PositionError(r, pose), 1e-6) << ToString(method) << " " << ToString(keypoints);
        EXPECT_LT(r.rms_reprojection_px, 1e-4);
        EXPECT_TRUE(r.T_camera_marker.matrix().allFinite());
      }
    }
  }
}

// EPnP (the paper's solver) is kept to reproduce the paper; on 4 coplanar points OpenCV 4.6's
// implementation is often far off (pnp_accuracy_bench measures how often). Here: it never
// returns NaN, and a returned pose is a valid rigid transform.
TEST(PnpTest, EpnpIsFiniteOrAStatus) {
  const CameraModel camera = Camera();
  for (KeypointSet keypoints : {KeypointSet::kQuad, KeypointSet::kDataZone}) {
    for (const Pose& pose : ViewPoses()) {
      CodeDetection code;
      ASSERT_TRUE(ProjectMarker(camera, pose, Pose::Identity(), kSide, code));
      const PnpResult r = SolveMarkerPose(MarkerKeypoints(keypoints, kSide), DetectionKeypoints(code, keypoints),
                                          camera, PnpMethod::kEpnp);
      if (r.status == PnpStatus::kOk) {
        EXPECT_TRUE(r.T_camera_marker.matrix().allFinite());
        EXPECT_NEAR(r.T_camera_marker.linear().determinant(), 1.0, 1e-9);
      }
    }
  }
}

TEST(PnpTest, NoisyProjectionsStayClose) {
  const CameraModel camera = Camera();
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, 0.3);  // pixels
  for (KeypointSet keypoints : {KeypointSet::kQuad, KeypointSet::kDataZone}) {
    for (PnpMethod method : {PnpMethod::kIppe, PnpMethod::kSqpnp, PnpMethod::kIterative}) {
      double worst = 0.0;
      for (const Pose& pose : ViewPoses()) {
        CodeDetection code;
        ASSERT_TRUE(ProjectMarker(camera, pose, Pose::Identity(), kSide, code));
        for (auto* points : {&code.quad, &code.datazone}) {
          for (Eigen::Vector2d& p : *points) p += Eigen::Vector2d(noise(rng), noise(rng));
        }
        const PnpResult r =
            SolveMarkerPose(MarkerKeypoints(keypoints, kSide), DetectionKeypoints(code, keypoints), camera, method);
        ASSERT_EQ(r.status, PnpStatus::kOk);
        // 0.3 px on a 0.2 m code 1.3-3 m away: centimetres, not the planar flip (metres).
        // Beyond ~3 m the 0.2 m code spans ~60 px and the planar ambiguity (the mirrored pose)
        // takes over under noise: the far view is only checked for being finite.
        if (pose.translation().norm() < 3.0)
          worst = std::max(worst, PositionError(r, pose) / pose.translation().norm());
        EXPECT_TRUE(r.T_camera_marker.matrix().allFinite());
        EXPECT_LT(r.rms_reprojection_px, 2.0);
      }
      EXPECT_LT(worst, 0.1) << ToString(method) << " " << ToString(keypoints);
    }
  }
}

TEST(PnpTest, UndistortsThePointsFirst) {
  CameraModel camera = Camera();
  camera.distortion = {-0.05, 0.01, 0.0005, -0.0003, 0.0};
  for (const Pose& pose : ViewPoses()) {
    CodeDetection code;
    ASSERT_TRUE(ProjectMarker(camera, pose, Pose::Identity(), kSide, code));
    const PnpResult r =
        SolveMarkerPose(MarkerKeypoints(KeypointSet::kDataZone, kSide), code.datazone, camera, PnpMethod::kIppe);
    ASSERT_EQ(r.status, PnpStatus::kOk);
    EXPECT_LT(PositionError(r, pose), 1e-6);
  }
}

TEST(PnpTest, BadInputGivesAStatusNeverNaN) {
  const CameraModel camera = Camera();
  const auto object = MarkerKeypoints(KeypointSet::kQuad, kSide);
  std::array<Eigen::Vector2d, 4> image = {Eigen::Vector2d(100, 100), Eigen::Vector2d(200, 100),
                                          Eigen::Vector2d(200, 200), Eigen::Vector2d(100, 200)};
  image[2].x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(SolveMarkerPose(object, image, camera, PnpMethod::kIppe).status, PnpStatus::kInvalidInput);
  // All image points on one spot or a line: whatever the solver does, no NaN comes back.
  for (PnpMethod method :
       {PnpMethod::kEpnp, PnpMethod::kIppe, PnpMethod::kIppeSquare, PnpMethod::kSqpnp, PnpMethod::kIterative}) {
    for (const auto& points : {std::array<Eigen::Vector2d, 4>{Eigen::Vector2d(5, 5), Eigen::Vector2d(5, 5),
                                                              Eigen::Vector2d(5, 5), Eigen::Vector2d(5, 5)},
                               std::array<Eigen::Vector2d, 4>{Eigen::Vector2d(0, 0), Eigen::Vector2d(10, 0),
                                                              Eigen::Vector2d(20, 0), Eigen::Vector2d(30, 0)}}) {
      const PnpResult r = SolveMarkerPose(object, points, camera, method);
      if (r.status == PnpStatus::kOk) {
        EXPECT_TRUE(r.T_camera_marker.matrix().allFinite());
        EXPECT_TRUE(std::isfinite(r.rms_reprojection_px));
      }
    }
  }
}

TEST(PnpTest, ExactlyFrontalViewIsFiniteOrAStatus) {
  // Camera straight above the code, looking down, x aligned: OpenCV's IPPE rotation-vector
  // conversion is singular at exactly 180 degrees; the result must still be finite or a status.
  const CameraModel camera = Camera();
  Pose pose = Pose::Identity();
  pose.linear() << 1, 0, 0, 0, -1, 0, 0, 0, -1;  // camera z = world -z, y = world -y
  pose.translation() = Eigen::Vector3d(0, 0, 2);
  CodeDetection code;
  ASSERT_TRUE(ProjectMarker(camera, pose, Pose::Identity(), kSide, code));
  for (PnpMethod method : {PnpMethod::kIppe, PnpMethod::kIppeSquare, PnpMethod::kSqpnp, PnpMethod::kIterative}) {
    const PnpResult r = SolveMarkerPose(MarkerKeypoints(KeypointSet::kQuad, kSide), code.quad, camera, method);
    if (r.status == PnpStatus::kOk) {
      EXPECT_LT(PositionError(r, pose), 1e-6) << ToString(method);
    } else {
      ADD_FAILURE() << ToString(method) << ": " << ToString(r.status);
    }
  }
}

// Pattern points join the data zone in the PnP; without any, kPatterns falls back to the data zone.
TEST(PnpTest, PatternPointsJoinTheDataZone) {
  CameraModel camera = CameraModel::FromFieldOfView(1440, 1440, 70.0);
  camera.distortion = {-0.05, 0.01, 0, 0, 0};
  const Pose T_world_camera = testing::LookAt(Eigen::Vector3d(0.6, 0.4, 1.3), Eigen::Vector3d(-0.3, 0, 0));
  const Pose truth = T_world_camera.inverse(Eigen::Isometry);
  CodeDetection code;
  ASSERT_TRUE(testing::ProjectMarker(camera, T_world_camera, Pose::Identity(), 0.2, code));
  EXPECT_EQ(KeypointCorrespondences(code, KeypointSet::kPatterns, 0.2).object.size(), 4u);  // fallback: data zone
  std::mt19937_64 rng(5);
  testing::AddPatternPoints(camera, truth, 0.2, 0.0, rng, code);
  const Correspondences c = KeypointCorrespondences(code, KeypointSet::kPatterns, 0.2);
  EXPECT_EQ(c.object.size(), 4 + testing::PatternModules().size());  // data zone + pattern points
  const PnpResult r = SolveMarkerPose(c.object, c.image, camera, PnpMethod::kIppe);
  ASSERT_EQ(r.status, PnpStatus::kOk);
  EXPECT_LT((r.T_camera_marker.matrix() - truth.matrix()).norm(), 1e-9);
}

}  // namespace
}  // namespace yardstick
