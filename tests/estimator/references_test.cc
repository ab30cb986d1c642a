// Several reference codes per frame (--all-references) and site maps with full poses
// (--site-map): estimator/site_map.h, estimator/drone_pose.h.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <utility>

#include <Eigen/Geometry>

#include "core/error.h"
#include "estimator/pose/drone_pose.h"
#include "estimator/pose/site_map.h"
#include "tests/support/synthetic_detections.h"

namespace yardstick {
namespace {

namespace fs = std::filesystem;

const CameraModel& Camera() {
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

TEST(ReferencesTest, AllReferencesSolveOnePoseFromEveryGroundCode) {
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
      ASSERT_TRUE(testing::ProjectMarker(Camera(), T_world_camera, GroundMarkerPose(g), 0.2, code));
      if (trial > 0) Jitter(code, 0.2, rng);
      frame.codes.push_back(code);
    }
    const ClassifiedCodes codes = ClassifyCodes(frame);
    const FramePose one = EstimateFramePose(frame, codes, Camera(), KeypointSet::kDataZone, PnpMethod::kIppe);
    const FramePose joint =
        EstimateFramePose(frame, codes, Camera(), KeypointSet::kDataZone, PnpMethod::kIppe, false, all);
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

TEST(ReferencesTest, AMisplacedReferenceIsLeftOut) {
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
    ASSERT_TRUE(testing::ProjectMarker(Camera(), T_world_camera, pose, 0.2, code));
    frame.codes.push_back(code);
  }
  ReferenceOptions all;
  all.all_references = true;
  const FramePose pose =
      EstimateFramePose(frame, ClassifyCodes(frame), Camera(), KeypointSet::kDataZone, PnpMethod::kIppe, false, all);
  ASSERT_EQ(pose.status, FramePoseStatus::kOk);
  EXPECT_EQ(pose.references, 1);
  EXPECT_EQ(pose.correspondences, 4);
  EXPECT_LT((pose.drone_position - T_world_camera.translation()).norm(), 1e-9);
}

TEST(ReferencesTest, SiteMapGivesAWallCodeItsPose) {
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
  ASSERT_TRUE(testing::ProjectMarker(Camera(), T_world_camera, T_world_wall, 0.25, wall_code));
  ASSERT_TRUE(testing::ProjectMarker(Camera(), T_world_camera, GroundMarkerPose(floor), 0.2, floor_code));
  FrameDetections frame;
  frame.codes = {wall_code};
  ReferenceOptions with_map;
  with_map.site_map["W1"] = SiteReference{T_world_wall, 0.25};
  const FramePose mapped = EstimateFramePose(frame, ClassifyCodes(frame), Camera(), KeypointSet::kDataZone,
                                             PnpMethod::kIppe, false, with_map);
  ASSERT_EQ(mapped.status, FramePoseStatus::kOk);
  EXPECT_LT((mapped.drone_position - T_world_camera.translation()).norm(), 1e-9);
  const FramePose unmapped =
      EstimateFramePose(frame, ClassifyCodes(frame), Camera(), KeypointSet::kDataZone, PnpMethod::kIppe);
  ASSERT_EQ(unmapped.status, FramePoseStatus::kOk);
  EXPECT_GT((unmapped.drone_position - T_world_camera.translation()).norm(), 0.2);  // 0.47 m
  // The wall code and a floor code together are not coplanar: SQPnP solves them, still exactly.
  frame.codes = {wall_code, floor_code};
  with_map.all_references = true;
  const FramePose joint = EstimateFramePose(frame, ClassifyCodes(frame), Camera(), KeypointSet::kDataZone,
                                            PnpMethod::kIppe, true, with_map);
  ASSERT_EQ(joint.status, FramePoseStatus::kOk);
  EXPECT_EQ(joint.references, 2);
  EXPECT_FALSE(joint.has_alternative);
  EXPECT_LT((joint.drone_position - T_world_camera.translation()).norm(), 1e-6);
}

class SiteMapFileTest : public ::testing::Test {
 protected:
  fs::path Write(const std::string& text) {
    const fs::path path = fs::temp_directory_path() / ("yardstick_site_map_" + std::to_string(getpid()) + ".json");
    std::ofstream(path) << text;
    paths_.push_back(path);
    return path;
  }
  void TearDown() override {
    for (const fs::path& p : paths_) fs::remove(p);
  }
  std::vector<fs::path> paths_;
};

TEST_F(SiteMapFileTest, ReadsReferencesAndNamesBadFields) {
  const std::string identity = "[[1,0,0,2],[0,1,0,0],[0,0,1,1],[0,0,0,1]]";
  const SiteMap map = ReadSiteMap(Write(R"({"format": "yardstick-site-map", "version": 1, "references": [
      {"id": "W1", "side_m": 0.25, "T_world_marker": )" +
                                        identity + "}]}"));
  ASSERT_EQ(map.size(), 1u);
  EXPECT_DOUBLE_EQ(map.at("W1").side_m, 0.25);
  EXPECT_DOUBLE_EQ(map.at("W1").T_world_marker.translation().x(), 2.0);
  const auto message = [&](const std::string& text) {
    try {
      ReadSiteMap(Write(text));
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(R"({"format": "other", "references": []})").find("format"), std::string::npos);
  EXPECT_NE(
      message(R"({"format": "yardstick-site-map", "references": [{"id": "w-1", "side_m": 0.2, "T_world_marker": )" +
              identity + "}]}")
          .find("references[0].id"),
      std::string::npos);
  EXPECT_NE(message(R"({"format": "yardstick-site-map", "references": [{"id": "W1", "side_m": -1, "T_world_marker": )" +
                    identity + "}]}")
                .find("side_m"),
            std::string::npos);
  EXPECT_NE(
      message(
          R"({"format": "yardstick-site-map", "references": [{"id": "W1", "side_m": 0.2, "T_world_marker": [[2,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}]})")
          .find("T_world_marker"),
      std::string::npos);
  EXPECT_NE(
      message(R"({"format": "yardstick-site-map", "references": [{"id": "W1", "side_m": 0.2, "T_world_marker": )" +
              identity + R"(}, {"id": "W1", "side_m": 0.2, "T_world_marker": )" + identity + "}]}")
          .find("twice"),
      std::string::npos);
}

}  // namespace
}  // namespace yardstick
