// The planar-pose ambiguity (estimator/pose/pose_ambiguity.h): IPPE's two solutions and the
// choice between them over a flight.
#include "estimator/pose/pose_ambiguity.h"

#include <gtest/gtest.h>

#include <vector>

#include <Eigen/Geometry>

#include "estimator/pose/pnp.h"
#include "tests/support/synthetic_detections.h"

namespace yardstick {
namespace {

// A camera over the ground code: both IPPE solutions and their reprojection errors.
struct Sequence {
  std::vector<PoseChoiceFrame> frames;
  std::vector<int> truth;  // index of the true pose
};

Sequence FlippedSequence() {
  // The true pose tilts smoothly; its mirror (the planar ambiguity) tilts the other way. Every
  // fifth frame the wrong one reprojects a hair better, as noise makes it in near-affine views.
  Sequence s;
  for (int f = 0; f < 60; ++f) {
    const double tilt = 0.3 + 0.004 * f;
    const Pose truth =
        Pose(Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitX()) * Eigen::AngleAxisd(0.01 * f, Eigen::Vector3d::UnitZ()));
    const Pose mirror = Pose(Eigen::AngleAxisd(-tilt, Eigen::Vector3d::UnitX()) *
                             Eigen::AngleAxisd(0.01 * f, Eigen::Vector3d::UnitZ()));
    PoseChoiceFrame frame;
    frame.frame_index = f;
    const bool wrong_first = f % 5 == 2;
    frame.T_world_camera = wrong_first ? std::vector<Pose>{mirror, truth} : std::vector<Pose>{truth, mirror};
    frame.rms_px = {0.30, 0.31};
    s.truth.push_back(wrong_first ? 1 : 0);
    s.frames.push_back(frame);
  }
  return s;
}

TEST(PoseAmbiguityTest, PicksTheTrueSolutionOnAFlippedSequence) {
  const Sequence s = FlippedSequence();
  const std::vector<int> chosen = ChoosePoseSolutions(s.frames, {});
  EXPECT_EQ(chosen, s.truth);
  // A clear reprojection difference wins over continuity.
  Sequence clear = FlippedSequence();
  clear.frames[10].rms_px = {0.3, 5.0};
  clear.frames[10].T_world_camera = {clear.frames[10].T_world_camera[1], clear.frames[10].T_world_camera[0]};
  EXPECT_EQ(ChoosePoseSolutions(clear.frames, {})[10], 0);
}

TEST(PoseAmbiguityTest, IppeGivesBothSolutions) {
  const CameraModel camera = CameraModel::FromFieldOfView(1440, 1440, 70.0);
  const Pose T_world_camera = testing::LookAt(Eigen::Vector3d(0.6, 0.4, 1.3), Eigen::Vector3d(-0.3, 0, 0));
  CodeDetection code;
  ASSERT_TRUE(testing::ProjectMarker(camera, T_world_camera, Pose::Identity(), 0.2, code));
  const Correspondences c = KeypointCorrespondences(code, KeypointSet::kDataZone, 0.2);
  const PnpCandidates candidates = SolveMarkerPoseCandidates(c.object, c.image, camera, PnpMethod::kIppe);
  ASSERT_EQ(candidates.status, PnpStatus::kOk);
  ASSERT_EQ(candidates.solutions.size(), 2u);
  const Pose truth = T_world_camera.inverse(Eigen::Isometry);
  EXPECT_LT(RotationAngle(candidates.solutions[0].T_camera_marker.linear(), truth.linear()), 1e-8);
  EXPECT_GT(RotationAngle(candidates.solutions[1].T_camera_marker.linear(), truth.linear()), 1e-3);
  EXPECT_LE(candidates.solutions[0].rms_reprojection_px, candidates.solutions[1].rms_reprojection_px);
}

}  // namespace
}  // namespace yardstick
