// The stages of the back half one at a time, on synthetic flights with known poses.
#include "estimator/estimate_stages.h"

#include <gtest/gtest.h>

#include <algorithm>

#include <Eigen/Cholesky>

#include "estimator/position/dbscan.h"
#include "tests/support/synthetic_detections.h"

namespace yardstick {
namespace {

// paper_yard-like: an orbit over a 90 degree arc looking across the ground code at three codes.
testing::SyntheticScene YardScene(int frames) {
  testing::SyntheticScene scene;
  scene.T_world_camera = testing::OrbitPoses(frames, 0.8, 1.3, -45.0, 90.0, 1.6);
  scene.inventory = {{"YS1:I:A", Eigen::Vector3d(-2.2, 0.0, 0.8)},
                     {"YS1:I:B", Eigen::Vector3d(-2.0, 0.6, 0.4)},
                     {"YS1:I:C", Eigen::Vector3d(-2.3, -0.5, 1.2)}};
  return scene;
}

bool IsGround(const CodeDetection& code) { return code.payload.rfind("YS1:G:", 0) == 0; }

void DropGroundCode(FrameDetections& frame) { std::erase_if(frame.codes, IsGround); }

double MaxDronePositionError(const std::vector<FrameEstimate>& frames, const testing::SyntheticScene& scene) {
  double worst = 0.0;
  for (size_t f = 0; f < frames.size(); ++f) {
    if (frames[f].pose.status != FramePoseStatus::kOk) continue;
    worst = std::max(worst, (frames[f].pose.drone_position - scene.T_world_camera[f].translation()).norm());
  }
  return worst;
}

TEST(PoseFramesTest, PosesEveryFrameWithAGroundCodeAndListsTheSightings) {
  const testing::SyntheticScene scene = YardScene(20);
  std::vector<FrameDetections> detections = testing::SyntheticDetections(scene);
  DropGroundCode(detections[3]);
  DropGroundCode(detections[7]);
  detections[5].codes.push_back(detections[5].codes.back());  // an inventory code decoded twice
  detections[2].codes.push_back(detections[2].codes.back());
  detections[2].codes.back().payload = "YS1:X:1";  // outside the schema
  const PosedFrames posed = PoseFrames(detections, scene.camera, EstimatorOptions{});

  ASSERT_EQ(posed.frames.size(), 20u);
  ASSERT_EQ(posed.classified.size(), 20u);
  EXPECT_EQ(posed.frames_with_pose, 18);
  EXPECT_EQ(posed.duplicate_detections, 1);
  EXPECT_EQ(posed.payloads_outside_schema, 1);
  EXPECT_EQ(posed.frames[2].outside_schema, 1);
  EXPECT_EQ(posed.frames[3].pose.status, FramePoseStatus::kNoGroundCode);
  EXPECT_EQ(posed.frames[7].pose.status, FramePoseStatus::kNoGroundCode);
  EXPECT_LT(MaxDronePositionError(posed.frames, scene), 1e-6);
  for (size_t f = 0; f < 20; ++f) {
    EXPECT_EQ(posed.frames[f].frame_index, detections[f].frame_index);
    EXPECT_FALSE(posed.frames[f].pose.has_alternative);  // neither disambiguation nor keep_pose_alternatives
  }

  ASSERT_EQ(posed.sightings.size(), 3u);
  auto it = posed.sightings.begin();
  for (const std::string payload : {"YS1:I:A", "YS1:I:B", "YS1:I:C"}) {
    const auto& [key, sightings] = *it++;
    EXPECT_EQ(key, payload);
    EXPECT_EQ(sightings.item, payload.substr(6));
    ASSERT_EQ(sightings.seen.size(), 20u) << payload;  // frames without a pose see it too
    for (size_t k = 0; k < sightings.seen.size(); ++k) {
      const Sighting& s = sightings.seen[k];
      EXPECT_EQ(s.frame, static_cast<int>(k));
      EXPECT_EQ(detections[s.frame].codes.at(s.code).payload, payload);
      const FrameCodeEstimate& code = posed.frames[s.frame].codes.at(s.entry);
      EXPECT_EQ(code.payload, payload);
      EXPECT_EQ(code.counted, s.frame != 3 && s.frame != 7);
      EXPECT_EQ(code.label, FrameCodeEstimate::kNoLabel);
      EXPECT_FALSE(code.kept);
    }
  }
}

TEST(PoseFramesTest, SameBitsOnEveryThreadCount) {
  testing::SyntheticScene scene = YardScene(300);
  scene.pixel_noise = 0.5;
  const std::vector<FrameDetections> detections = testing::SyntheticDetections(scene);
  EstimatorOptions options;
  options.num_threads = 1;
  const PosedFrames one = PoseFrames(detections, scene.camera, options);
  options.num_threads = 4;
  const PosedFrames four = PoseFrames(detections, scene.camera, options);
  ASSERT_EQ(one.frames.size(), four.frames.size());
  for (size_t f = 0; f < one.frames.size(); ++f) {
    ASSERT_EQ(one.frames[f].pose.status, FramePoseStatus::kOk);
    EXPECT_EQ(one.frames[f].pose.T_world_camera.matrix(), four.frames[f].pose.T_world_camera.matrix()) << f;
  }
}

TEST(PoseFramesTest, KeepsTheAlternativeWhenAskedWithoutChangingThePose) {
  const testing::SyntheticScene scene = YardScene(20);
  const std::vector<FrameDetections> detections = testing::SyntheticDetections(scene);
  EstimatorOptions options;
  options.keypoints = KeypointSet::kDataZone;
  const PosedFrames plain = PoseFrames(detections, scene.camera, options);
  options.keep_pose_alternatives = true;
  const PosedFrames kept = PoseFrames(detections, scene.camera, options);
  int alternatives = 0;
  for (size_t f = 0; f < plain.frames.size(); ++f) {
    EXPECT_EQ(plain.frames[f].pose.T_world_camera.matrix(), kept.frames[f].pose.T_world_camera.matrix());
    alternatives += kept.frames[f].pose.has_alternative;
  }
  EXPECT_GT(alternatives, 10);
}

// Exact detections posed with both IPPE solutions; `flipped` frames then carry the wrong one
// first, as noise makes them in near-affine views.
PosedFrames PosedWithAlternatives(const testing::SyntheticScene& scene, const std::vector<int>& flipped) {
  EstimatorOptions options;
  options.keypoints = KeypointSet::kDataZone;
  options.keep_pose_alternatives = true;
  PosedFrames posed = PoseFrames(testing::SyntheticDetections(scene), scene.camera, options);
  for (int f : flipped) SwapWithAlternative(posed.frames[f].pose);
  return posed;
}

TEST(DisambiguatePosesTest, TakesTheAlternativeWhereItIsTheTruePose) {
  const testing::SyntheticScene scene = YardScene(40);
  const std::vector<int> flipped = {3, 11, 12, 30};
  PosedFrames posed = PosedWithAlternatives(scene, flipped);
  int with_alternative = 0;
  for (const FrameEstimate& frame : posed.frames) with_alternative += frame.pose.has_alternative;
  for (int f : flipped) ASSERT_TRUE(posed.frames[f].pose.alternative_chosen) << f;
  ASSERT_GT(MaxDronePositionError(posed.frames, scene), 0.01);

  const DisambiguationCounts counts = DisambiguatePoses(posed.frames);
  EXPECT_EQ(counts.frames_with_alternative, with_alternative);
  EXPECT_EQ(counts.alternatives_chosen, static_cast<int>(flipped.size()));
  EXPECT_LT(MaxDronePositionError(posed.frames, scene), 1e-6);
  for (const FrameEstimate& frame : posed.frames) EXPECT_FALSE(frame.pose.alternative_chosen);
}

TEST(DisambiguatePosesTest, FramesWithoutAPoseAreLeftAlone) {
  testing::SyntheticScene scene = YardScene(10);
  scene.include_ground = false;
  PosedFrames posed = PoseFrames(testing::SyntheticDetections(scene), scene.camera, EstimatorOptions{});
  const DisambiguationCounts counts = DisambiguatePoses(posed.frames);
  EXPECT_EQ(counts.frames_with_alternative, 0);
  EXPECT_EQ(counts.alternatives_chosen, 0);
  for (const FrameEstimate& frame : posed.frames) EXPECT_EQ(frame.pose.status, FramePoseStatus::kNoGroundCode);
}

struct RefinedFlight {
  testing::SyntheticScene scene;
  std::vector<FrameDetections> detections;
  PosedFrames posed;
  std::vector<FrameEstimate> before;  // the poses as solved, before RefinePoses
  double sigma_px = 0.0;
};

// A noisy flight in which frame 4 has no ground code, through PoseFrames and RefinePoses.
RefinedFlight Refine(const EstimatorOptions& options, double pixel_noise) {
  RefinedFlight out;
  out.scene = YardScene(40);
  out.scene.pixel_noise = pixel_noise;
  out.detections = testing::SyntheticDetections(out.scene);
  DropGroundCode(out.detections[4]);
  out.posed = PoseFrames(out.detections, out.scene.camera, options);
  out.before = out.posed.frames;
  out.sigma_px = RefinePoses(out.detections, out.posed.classified, out.scene.camera,
                             EffectivePnpMethod(options.pnp, options.keypoints), options, out.posed.frames);
  return out;
}

bool PositiveDefinite(const Matrix6d& covariance) {
  return covariance.allFinite() && covariance.llt().info() == Eigen::Success;
}

TEST(RefinePosesTest, RefinesEveryPoseAndPoolsThePixelNoise) {
  EstimatorOptions options;
  options.refine_pose = true;
  const RefinedFlight flight = Refine(options, 0.5);
  // 40 frames less one, 2 degrees of freedom each: the pooled sigma is within ~30% of the truth.
  EXPECT_GT(flight.sigma_px, 0.35);
  EXPECT_LT(flight.sigma_px, 0.65);
  double rms_before = 0.0, rms_after = 0.0;
  for (size_t f = 0; f < flight.posed.frames.size(); ++f) {
    const FramePose& pose = flight.posed.frames[f].pose;
    if (f == 4) {
      EXPECT_EQ(pose.status, FramePoseStatus::kNoGroundCode);
      EXPECT_FALSE(pose.refined || pose.has_covariance);
      continue;
    }
    ASSERT_EQ(pose.status, FramePoseStatus::kOk);
    EXPECT_TRUE(pose.refined) << f;
    ASSERT_TRUE(pose.has_covariance) << f;
    EXPECT_TRUE(PositiveDefinite(pose.covariance)) << f;
    EXPECT_EQ(pose.drone_position, pose.T_world_camera.translation());
    EXPECT_NE(pose.T_camera_marker.matrix(), flight.before[f].pose.T_camera_marker.matrix()) << f;
    rms_before += flight.before[f].pose.rms_reprojection_px;
    rms_after += pose.rms_reprojection_px;
  }
  EXPECT_LE(rms_after, rms_before);
}

TEST(RefinePosesTest, WithoutRefinePoseOnlyCovariances) {
  EstimatorOptions options;
  options.position = PositionMethod::kReprojection;
  const RefinedFlight flight = Refine(options, 0.5);
  EXPECT_GT(flight.sigma_px, 0.35);
  EXPECT_LT(flight.sigma_px, 0.65);
  for (size_t f = 0; f < flight.posed.frames.size(); ++f) {
    const FramePose& pose = flight.posed.frames[f].pose;
    EXPECT_FALSE(pose.refined);
    EXPECT_EQ(pose.T_world_camera.matrix(), flight.before[f].pose.T_world_camera.matrix());
    EXPECT_EQ(pose.has_covariance, f != 4);
    if (pose.has_covariance) {
      EXPECT_TRUE(PositiveDefinite(pose.covariance)) << f;
    }
  }
}

TEST(RefinePosesTest, NoPoseNoSigma) {
  EstimatorOptions options;
  options.refine_pose = true;
  testing::SyntheticScene scene = YardScene(5);
  scene.include_ground = false;
  const std::vector<FrameDetections> detections = testing::SyntheticDetections(scene);
  PosedFrames posed = PoseFrames(detections, scene.camera, options);
  EXPECT_EQ(RefinePoses(detections, posed.classified, scene.camera, PnpMethod::kIppe, options, posed.frames), 0.0);
  for (const FrameEstimate& frame : posed.frames) EXPECT_FALSE(frame.pose.has_covariance);
}

// A flight posed by the first stage, ready for LocateCode.
struct Located {
  testing::SyntheticScene scene;
  std::vector<FrameDetections> detections;
  PosedFrames posed;
};

Located PoseFlight(const testing::SyntheticScene& scene, const EstimatorOptions& options) {
  Located out{scene, testing::SyntheticDetections(scene), {}};
  out.posed = PoseFrames(out.detections, scene.camera, options);
  return out;
}

InventoryEstimate Locate(Located& flight, const std::string& payload, const EstimatorOptions& options,
                         EstimateTimings& timings) {
  return LocateCode(payload, flight.posed.sightings.at(payload), flight.detections, flight.scene.camera, options,
                    flight.posed.frames, timings);
}

TEST(LocateCodeTest, ExactSightingsGiveTheExactPositionByEveryMethod) {
  for (PositionMethod method : {PositionMethod::kPairwise, PositionMethod::kRays, PositionMethod::kReprojection}) {
    EstimatorOptions options;
    options.position = method;
    Located flight = PoseFlight(YardScene(30), options);
    EstimateTimings timings;
    for (const testing::SyntheticInventory& truth : flight.scene.inventory) {
      const InventoryEstimate e = Locate(flight, truth.payload, options, timings);
      ASSERT_EQ(e.status, InventoryStatus::kOk) << ToString(method);
      EXPECT_EQ(e.payload, truth.payload);
      EXPECT_EQ(e.item, truth.payload.substr(6));
      EXPECT_EQ(e.frames_seen, 30);
      EXPECT_EQ(e.frames_counted, 30);
      EXPECT_EQ(e.frames_used, 30);
      EXPECT_EQ(e.clusters, 1);
      EXPECT_EQ(e.pairs_used, method == PositionMethod::kPairwise ? 30 * 29 / 2 : 0);
      EXPECT_EQ(e.has_covariance, method != PositionMethod::kPairwise);
      EXPECT_LT((e.position - truth.position).norm(), 1e-6) << ToString(method) << " " << truth.payload;
      for (const Sighting& s : flight.posed.sightings.at(truth.payload).seen) {
        EXPECT_EQ(flight.posed.frames[s.frame].codes[s.entry].label, 0);
        EXPECT_TRUE(flight.posed.frames[s.frame].codes[s.entry].kept);
      }
    }
    EXPECT_GE(timings.dbscan_ms, 0.0);
    EXPECT_GT(timings.triangulation_ms, 0.0);
  }
}

TEST(LocateCodeTest, FramesWithoutAPoseAreSeenButNotCounted) {
  EstimatorOptions options;
  options.use_dbscan = false;
  testing::SyntheticScene scene = YardScene(10);
  Located flight{scene, testing::SyntheticDetections(scene), {}};
  for (int f = 1; f < 10; ++f) DropGroundCode(flight.detections[f]);
  flight.posed = PoseFrames(flight.detections, scene.camera, options);
  EstimateTimings timings;
  InventoryEstimate e = Locate(flight, "YS1:I:A", options, timings);
  EXPECT_EQ(e.status, InventoryStatus::kTooFewFrames);
  EXPECT_EQ(e.frames_seen, 10);
  EXPECT_EQ(e.frames_counted, 1);
  DropGroundCode(flight.detections[0]);
  flight.posed = PoseFrames(flight.detections, scene.camera, options);
  e = Locate(flight, "YS1:I:A", options, timings);
  EXPECT_EQ(e.status, InventoryStatus::kNoGroundFrames);
  EXPECT_EQ(e.frames_counted, 0);
  EXPECT_EQ(timings.triangulation_ms, 0.0);  // never got that far
}

TEST(LocateCodeTest, NoClusterLeavesEveryRayOut) {
  // 6 frames 0.5 m apart: no drone position has 3 neighbours within 0.2 m.
  testing::SyntheticScene scene = YardScene(0);
  scene.inventory.resize(1);
  scene.T_world_camera = testing::OrbitPoses(6, 0.8, 1.3, -75.0, 150.0, 1.6);
  EstimatorOptions options;
  Located flight = PoseFlight(scene, options);
  EstimateTimings timings;
  const InventoryEstimate e = Locate(flight, "YS1:I:A", options, timings);
  EXPECT_EQ(e.status, InventoryStatus::kNoCluster);
  EXPECT_EQ(e.frames_counted, 6);
  EXPECT_EQ(e.frames_used, 0);
  EXPECT_EQ(e.clusters, 0);
  for (const FrameEstimate& frame : flight.posed.frames) {
    ASSERT_EQ(frame.codes.size(), 1u);
    EXPECT_EQ(frame.codes[0].label, kDbscanNoise);
    EXPECT_FALSE(frame.codes[0].kept);
  }
}

TEST(LocateCodeTest, ParallelRaysAreDegenerate) {
  // The drone moves straight towards the code: every ray has the same direction.
  testing::SyntheticScene scene;
  const Eigen::Vector3d target(-2.2, 0.0, 0.8);
  scene.inventory = {{"YS1:I:A", target}};
  const Eigen::Vector3d start(0.8, 0.05, 1.3);
  for (int i = 0; i < 10; ++i) {
    scene.T_world_camera.push_back(
        testing::LookAt(start + 0.02 * i * (target - start).normalized(), Eigen::Vector3d(-0.8, 0.0, 0.0)));
  }
  for (PositionMethod method : {PositionMethod::kPairwise, PositionMethod::kRays}) {
    EstimatorOptions options;
    options.use_dbscan = false;
    options.position = method;
    Located flight = PoseFlight(scene, options);
    EstimateTimings timings;
    const InventoryEstimate e = Locate(flight, "YS1:I:A", options, timings);
    EXPECT_EQ(e.status, InventoryStatus::kDegenerate) << ToString(method);
    EXPECT_EQ(e.frames_used, 10);
    EXPECT_EQ(e.pairs_used, 0);
    EXPECT_FALSE(e.has_covariance);
  }
}

}  // namespace
}  // namespace yardstick
