#include "estimator/position_estimator.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include <random>

#include "core/error.h"
#include "core/payload.h"
#include "estimator/estimate_io.h"
#include "tests/support/synthetic_detections.h"

namespace yardstick {
namespace {

// paper_yard-like: the drone orbits over a 90 degree arc (r 0.8 m, altitude 1.3 m) looking
// across the ground code at inventory codes 2-2.5 m away on the far side.
testing::SyntheticScene YardScene(int frames) {
  testing::SyntheticScene scene;
  scene.T_world_camera = testing::OrbitPoses(frames, 0.8, 1.3, -45.0, 90.0, 1.6);
  scene.inventory = {{"YS1:I:A", Eigen::Vector3d(-2.2, 0.0, 0.8)},
                     {"YS1:I:B", Eigen::Vector3d(-2.0, 0.6, 0.4)},
                     {"YS1:I:C", Eigen::Vector3d(-2.3, -0.5, 1.2)}};
  return scene;
}

EstimatorOptions Variant(bool dbscan, bool correction, KeypointSet keypoints = KeypointSet::kQuad,
                         PnpMethod pnp = PnpMethod::kIppe) {
  EstimatorOptions o;
  o.use_dbscan = dbscan;
  o.use_correction = correction;
  o.keypoints = keypoints;
  o.pnp = pnp;
  return o;
}

const InventoryEstimate& Find(const EstimateResult& r, const std::string& payload) {
  for (const InventoryEstimate& e : r.inventory) {
    if (e.payload == payload) return e;
  }
  throw std::runtime_error("no " + payload);
}

TEST(PositionEstimatorTest, VariantNames) {
  EXPECT_EQ(VariantName(Variant(false, false)), "base");
  EXPECT_EQ(VariantName(Variant(true, true)), "proposed");
  EXPECT_EQ(VariantName(Variant(false, true)), "without_dbscan");
  EXPECT_EQ(VariantName(Variant(true, false)), "without_correction");
}

// The geometry check: exact detections, every variant and keypoint set, errors < 1 cm (in fact
// at rounding level), with and without lens distortion.
TEST(PositionEstimatorTest, ExactDetectionsGiveExactPositions) {
  for (bool distorted : {false, true}) {
    testing::SyntheticScene scene = YardScene(60);
    if (distorted) scene.camera.distortion = {-0.05, 0.01, 0, 0, 0};
    const auto frames = testing::SyntheticDetections(scene);
    const DetectionsHeader header = testing::SyntheticHeader(scene);
    for (KeypointSet keypoints : {KeypointSet::kQuad, KeypointSet::kDataZone}) {
      for (int v = 0; v < 4; ++v) {
        const EstimateResult r = EstimatePositions(header, frames, Variant(v & 1, v & 2, keypoints));
        EXPECT_EQ(r.frames_with_pose, 60);
        ASSERT_EQ(r.inventory.size(), 3u);
        for (const testing::SyntheticInventory& truth : scene.inventory) {
          const InventoryEstimate& e = Find(r, truth.payload);
          ASSERT_EQ(e.status, InventoryStatus::kOk) << truth.payload;
          EXPECT_EQ(e.frames_counted, 60);
          EXPECT_EQ(e.frames_used, 60);
          EXPECT_EQ(e.pairs_used, 60 * 59 / 2);
          EXPECT_LT((e.position - truth.position).norm(), 1e-6)
              << truth.payload << " " << VariantName(Variant(v & 1, v & 2));
        }
      }
    }
  }
}

TEST(PositionEstimatorTest, NoisyDetectionsStayWithinCentimetres) {
  testing::SyntheticScene scene = YardScene(120);
  scene.pixel_noise = 0.3;
  const auto frames = testing::SyntheticDetections(scene);
  const EstimateResult r = EstimatePositions(testing::SyntheticHeader(scene), frames, Variant(true, true));
  for (const testing::SyntheticInventory& truth : scene.inventory) {
    const InventoryEstimate& e = Find(r, truth.payload);
    ASSERT_EQ(e.status, InventoryStatus::kOk);
    EXPECT_LT((e.position - truth.position).norm(), 0.05) << truth.payload;
  }
}

TEST(PositionEstimatorTest, DbscanKeepsTheLargestClusterOfDronePositions) {
  // 30 frames from one stretch of the orbit, and 5 frames from far away (10 cm apart on
  // another arc): DBSCAN (0.2 m, 3) makes two clusters and keeps the 30.
  testing::SyntheticScene scene = YardScene(0);
  scene.inventory.resize(1);
  scene.T_world_camera = testing::OrbitPoses(30, 0.8, 1.3, -20.0, 20.0, 1.6);
  for (const Pose& pose : testing::OrbitPoses(5, 0.8, 1.3, 20.0, 30.0, 1.6)) scene.T_world_camera.push_back(pose);
  const auto frames = testing::SyntheticDetections(scene);
  const EstimateResult r = EstimatePositions(testing::SyntheticHeader(scene), frames, Variant(true, true));
  const InventoryEstimate& e = r.inventory.at(0);
  ASSERT_EQ(e.status, InventoryStatus::kOk);
  EXPECT_EQ(e.frames_counted, 35);
  EXPECT_EQ(e.clusters, 2);
  EXPECT_EQ(e.frames_used, 30);
  EXPECT_EQ(e.pairs_used, 30 * 29 / 2);
  for (int f = 0; f < 35; ++f) {
    ASSERT_EQ(r.frames[f].codes.size(), 1u);
    EXPECT_EQ(r.frames[f].codes[0].label, f < 30 ? 0 : 1);
    EXPECT_EQ(r.frames[f].codes[0].kept, f < 30);
  }
  // Without DBSCAN every frame counts, and no label is given.
  const EstimateResult all = EstimatePositions(testing::SyntheticHeader(scene), frames, Variant(false, true));
  EXPECT_EQ(all.inventory.at(0).frames_used, 35);
  EXPECT_EQ(all.frames[0].codes[0].label, FrameCodeEstimate::kNoLabel);
}

TEST(PositionEstimatorTest, NoGroundCodeAnywhere) {
  testing::SyntheticScene scene = YardScene(20);
  scene.include_ground = false;
  const auto frames = testing::SyntheticDetections(scene);
  const EstimateResult r = EstimatePositions(testing::SyntheticHeader(scene), frames, Variant(true, true));
  EXPECT_EQ(r.frames_with_pose, 0);
  for (const FrameEstimate& f : r.frames) EXPECT_EQ(f.pose.status, FramePoseStatus::kNoGroundCode);
  for (const InventoryEstimate& e : r.inventory) {
    EXPECT_EQ(e.status, InventoryStatus::kNoGroundFrames);
    EXPECT_EQ(e.frames_seen, 20);
    EXPECT_EQ(e.frames_counted, 0);
  }
  EXPECT_NO_THROW(EstimateToJson(testing::SyntheticHeader(scene), Variant(true, true), r));
}

TEST(PositionEstimatorTest, OneFrameIsTooFew) {
  testing::SyntheticScene scene = YardScene(1);
  const auto frames = testing::SyntheticDetections(scene);
  for (bool dbscan : {false, true}) {
    const EstimateResult r = EstimatePositions(testing::SyntheticHeader(scene), frames, Variant(dbscan, true));
    for (const InventoryEstimate& e : r.inventory) EXPECT_EQ(e.status, InventoryStatus::kTooFewFrames);
  }
}

TEST(PositionEstimatorTest, EmptyInput) {
  const EstimateResult r = EstimatePositions(DetectionsHeader{}, {}, Variant(true, true));
  EXPECT_TRUE(r.frames.empty());
  EXPECT_TRUE(r.inventory.empty());
}

TEST(PositionEstimatorTest, SpreadOutFramesFormNoCluster) {
  // 6 frames 0.5 m apart on a wide arc: no drone position has 3 neighbours within 0.2 m.
  testing::SyntheticScene scene = YardScene(0);
  scene.inventory.resize(1);
  scene.T_world_camera = testing::OrbitPoses(6, 0.8, 1.3, -75.0, 150.0, 1.6);
  const auto frames = testing::SyntheticDetections(scene);
  const EstimateResult r = EstimatePositions(testing::SyntheticHeader(scene), frames, Variant(true, true));
  const InventoryEstimate& e = r.inventory.at(0);
  EXPECT_EQ(e.frames_counted, 6);
  EXPECT_EQ(e.status, InventoryStatus::kNoCluster);
  EXPECT_EQ(e.frames_used, 0);
  // Without DBSCAN the same frames triangulate fine.
  EXPECT_EQ(EstimatePositions(testing::SyntheticHeader(scene), frames, Variant(false, true)).inventory.at(0).status,
            InventoryStatus::kOk);
}

TEST(PositionEstimatorTest, ParallelRaysAreDegenerate) {
  // The drone moves straight towards the inventory code: every ray has the same direction.
  testing::SyntheticScene scene;
  const Eigen::Vector3d target(-2.2, 0.0, 0.8);
  scene.inventory = {{"YS1:I:A", target}};
  const Eigen::Vector3d start(0.8, 0.05, 1.3);
  for (int i = 0; i < 10; ++i) {
    const Eigen::Vector3d eye = start + 0.02 * i * (target - start).normalized();
    scene.T_world_camera.push_back(testing::LookAt(eye, Eigen::Vector3d(-0.8, 0.0, 0.0)));
  }
  const auto frames = testing::SyntheticDetections(scene);
  const EstimateResult r = EstimatePositions(testing::SyntheticHeader(scene), frames, Variant(false, false));
  ASSERT_EQ(r.frames_with_pose, 10);
  const InventoryEstimate& e = r.inventory.at(0);
  EXPECT_EQ(e.status, InventoryStatus::kDegenerate);
  EXPECT_EQ(e.pairs_used, 0);
  EXPECT_NO_THROW(EstimateToJson(testing::SyntheticHeader(scene), Variant(false, false), r));
}

TEST(PositionEstimatorTest, SamePositionIsDegenerate) {
  testing::SyntheticScene scene = YardScene(0);
  scene.inventory.resize(1);
  scene.T_world_camera.assign(5, testing::LookAt({0.8, 0.0, 1.3}, {-1.6, 0.0, 0.0}));
  const auto frames = testing::SyntheticDetections(scene);
  const EstimateResult r = EstimatePositions(testing::SyntheticHeader(scene), frames, Variant(true, true));
  EXPECT_EQ(r.inventory.at(0).status, InventoryStatus::kDegenerate);
}

TEST(PositionEstimatorTest, PayloadsOutsideTheSchemaAreCounted) {
  testing::SyntheticScene scene = YardScene(10);
  scene.extra_payloads = {"hello", "YS1:X:1", "YS1:I:a"};  // lower case is outside the alphabet
  const auto frames = testing::SyntheticDetections(scene);
  const EstimateResult r = EstimatePositions(testing::SyntheticHeader(scene), frames, Variant(true, true));
  EXPECT_EQ(r.payloads_outside_schema, 30);
  EXPECT_EQ(r.frames[0].outside_schema, 3);
  EXPECT_EQ(r.inventory.size(), 3u);
}

TEST(PositionEstimatorTest, EveryPnpMethodRuns) {
  testing::SyntheticScene scene = YardScene(30);
  const auto frames = testing::SyntheticDetections(scene);
  for (PnpMethod pnp :
       {PnpMethod::kEpnp, PnpMethod::kIppe, PnpMethod::kIppeSquare, PnpMethod::kSqpnp, PnpMethod::kIterative}) {
    for (KeypointSet keypoints : {KeypointSet::kQuad, KeypointSet::kDataZone}) {
      const EstimatorOptions options = Variant(true, true, keypoints, pnp);
      const EstimateResult r = EstimatePositions(testing::SyntheticHeader(scene), frames, options);
      EXPECT_EQ(r.pnp_used, EffectivePnpMethod(pnp, keypoints));
      EXPECT_NO_THROW(EstimateToJson(testing::SyntheticHeader(scene), options, r));  // finite throughout
      if (pnp != PnpMethod::kEpnp) {
        for (const InventoryEstimate& e : r.inventory) EXPECT_EQ(e.status, InventoryStatus::kOk);
      }
    }
  }
}

TEST(PositionEstimatorTest, BadOptionsAreInputErrors) {
  EstimatorOptions o;
  o.dbscan_eps = -1;
  EXPECT_THROW(EstimatePositions(DetectionsHeader{}, {}, o), InputError);
  o = EstimatorOptions{};
  o.dbscan_min_pts = 0;
  EXPECT_THROW(o.Check(), InputError);
  DetectionsHeader bad;
  bad.camera.fx = -1;
  EXPECT_THROW(EstimatePositions(bad, {}, EstimatorOptions{}), InputError);
}

// ---- Beyond the paper (docs/design/best-estimator.md) ----

constexpr double kChi2_3dof_95 = 7.815;

// The back half with every switch on a noisy synthetic flight: accurate, and the reported
// covariance covers the true error (Monte Carlo over seeds, 3 codes each).
TEST(PositionEstimatorTest, BestMethodIsAccurateAndCalibrated) {
  int inside = 0, located = 0;
  double error_best = 0.0, error_paper = 0.0;
  for (uint32_t seed = 1; seed <= 25; ++seed) {
    testing::SyntheticScene scene;
    scene.camera.distortion = {-0.05, 0.01, 0, 0, 0};
    scene.T_world_camera = testing::OrbitPoses(60, 0.8, 1.3, -45.0, 90.0, 1.6);
    scene.inventory = {{"YS1:I:A", Eigen::Vector3d(-2.2, 0.0, 0.8)},
                       {"YS1:I:B", Eigen::Vector3d(-2.0, 0.6, 0.4)},
                       {"YS1:I:C", Eigen::Vector3d(-2.3, -0.5, 1.2)}};
    scene.pixel_noise = 0.3;
    scene.seed = seed;
    const DetectionsHeader header = testing::SyntheticHeader(scene);
    const auto frames = testing::SyntheticDetections(scene);
    EstimatorOptions paper;
    paper.keypoints = KeypointSet::kDataZone;
    EstimatorOptions best = paper;
    ApplyMethodPreset("best", best);
    const EstimateResult rp = EstimatePositions(header, frames, paper);
    const EstimateResult rb = EstimatePositions(header, frames, best);
    ASSERT_EQ(rb.inventory.size(), 3u);
    for (size_t i = 0; i < 3; ++i) {
      const testing::SyntheticInventory& truth = scene.inventory[i];
      ASSERT_EQ(rb.inventory[i].payload, truth.payload);
      if (rb.inventory[i].status != InventoryStatus::kOk || rp.inventory[i].status != InventoryStatus::kOk) continue;
      ASSERT_TRUE(rb.inventory[i].has_covariance);
      const Eigen::Vector3d e = rb.inventory[i].position - truth.position;
      inside += e.dot(rb.inventory[i].covariance.ldlt().solve(e)) <= kChi2_3dof_95;
      ++located;
      error_best += e.norm();
      error_paper += (rp.inventory[i].position - truth.position).norm();
    }
  }
  ASSERT_GT(located, 60);
  EXPECT_LT(error_best, error_paper);
  const double share = static_cast<double>(inside) / located;
  EXPECT_GT(share, 0.85) << share;
  EXPECT_LE(share, 1.0);
}

TEST(PositionEstimatorTest, MethodPresetsAndParsing) {
  EstimatorOptions o;
  ApplyMethodPreset("best", o);
  EXPECT_EQ(o.position, PositionMethod::kReprojection);
  EXPECT_TRUE(o.disambiguate_pose && o.refine_pose);
  EXPECT_EQ(o.keypoints, KeypointSet::kPatterns);
  ApplyMethodPreset("paper", o);
  EXPECT_EQ(o.position, PositionMethod::kPairwise);
  EXPECT_FALSE(o.disambiguate_pose || o.refine_pose);
  EXPECT_THROW(ApplyMethodPreset("magic", o), InputError);
  EXPECT_THROW(ParsePositionMethod("midpoint"), InputError);
  EXPECT_EQ(ParseKeypointSet("patterns"), KeypointSet::kPatterns);
}

// A code seen in a few frames over a short arc: the rays barely converge, so depth is poorly
// determined; the code's own PnP distance (its side known) pins it down.
TEST(PositionEstimatorTest, OwnCodePoseFixesShortBaselines) {
  double fused = 0.0, rays_only = 0.0;
  int located = 0;
  for (uint32_t seed = 1; seed <= 10; ++seed) {
    testing::SyntheticScene scene;
    scene.T_world_camera = testing::OrbitPoses(6, 0.8, 1.3, -3.0, 6.0, 1.6);
    scene.inventory = {{"YS1:I:A", Eigen::Vector3d(-2.2, 0.1, 0.8)}};
    scene.pixel_noise = 0.1;
    scene.seed = seed;
    const DetectionsHeader header = testing::SyntheticHeader(scene);
    const auto frames = testing::SyntheticDetections(scene);
    EstimatorOptions options;
    ApplyMethodPreset("best", options);
    options.keypoints = KeypointSet::kDataZone;
    options.inventory_side_m = testing::kInventorySideM;
    const EstimateResult with = EstimatePositions(header, frames, options);
    options.fuse_code_pose = false;
    const EstimateResult without = EstimatePositions(header, frames, options);
    if (with.inventory[0].status != InventoryStatus::kOk || without.inventory[0].status != InventoryStatus::kOk)
      continue;
    fused += (with.inventory[0].position - scene.inventory[0].position).norm();
    rays_only += (without.inventory[0].position - scene.inventory[0].position).norm();
    ++located;
  }
  ASSERT_GE(located, 8);
  EXPECT_LT(fused, 0.5 * rays_only) << fused / located << " vs " << rays_only / located << " m";
}

TEST(PositionEstimatorTest, OwnCodePoseOptionsAreChecked) {
  EstimatorOptions options;
  options.fuse_code_pose = true;  // with the paper's pairwise position: refused
  EXPECT_THROW(options.Check(), InputError);
  options.position = PositionMethod::kReprojection;
  EXPECT_NO_THROW(options.Check());
  options.inventory_side_m = 0.0;
  EXPECT_THROW(options.Check(), InputError);
  options.inventory_side_m = 0.2;
  options.position = PositionMethod::kPairwise;
  options.fuse_code_pose = false;
  options.reprojection_consensus = true;  // also needs the reprojection position
  EXPECT_THROW(options.Check(), InputError);
  ApplyMethodPreset("best", options);
  EXPECT_TRUE(options.fuse_code_pose && options.reprojection_consensus && options.references.all_references);
  ApplyMethodPreset("paper", options);
  EXPECT_FALSE(options.fuse_code_pose || options.reprojection_consensus || options.references.all_references);
}

}  // namespace
}  // namespace yardstick

namespace yardstick {
namespace {

// --calibration full end to end: a flight past the ground code and upright codes at many azimuths,
// every code with pattern points, the camera supplied 3% off. The calibration comes back in the
// result, and every later stage uses it: the positions beat those of the supplied camera.
TEST(PositionEstimatorTest, SelfCalibrationIsUsedDownstream) {
  testing::SyntheticScene scene;
  scene.T_world_camera = testing::OrbitPoses(240, 0.8, 1.3, 0.0, 360.0, 1.6);
  for (int k = 0; k < 8; ++k) {
    const double a = 2.0 * M_PI * k / 8.0 + 0.3;
    scene.inventory.push_back(
        {"YS1:I:C" + std::to_string(k), Eigen::Vector3d(2.2 * std::cos(a), 2.2 * std::sin(a), 0.6 + 0.1 * k)});
  }
  scene.camera.distortion = {-0.05, 0.01, 0, 0, 0};
  std::vector<FrameDetections> frames = testing::SyntheticDetections(scene);
  std::mt19937_64 rng(5);
  const Pose T_world_ground = GroundMarkerPose(scene.ground);
  for (size_t f = 0; f < frames.size(); ++f) {
    const Pose T_camera_world = scene.T_world_camera[f].inverse(Eigen::Isometry);
    for (CodeDetection& code : frames[f].codes) {
      Pose T_world_marker = T_world_ground;
      for (const testing::SyntheticInventory& item : scene.inventory) {
        if (item.payload == code.payload) T_world_marker = testing::InventoryMarkerPose(item.position);
      }
      testing::AddPatternPoints(scene.camera, T_camera_world * T_world_marker, 0.2, 0.15, rng, code);
    }
  }
  DetectionsHeader header = testing::SyntheticHeader(scene);
  header.camera.fx *= 1.03;
  header.camera.fy *= 1.03;
  header.camera.cx += 10.0;
  header.camera.distortion[0] = -0.04;

  EstimatorOptions options;
  ApplyMethodPreset("best", options);
  ASSERT_TRUE(options.self_calibrate);
  const EstimateResult calibrated = EstimatePositions(header, frames, options);
  options.self_calibrate = false;
  const EstimateResult supplied = EstimatePositions(header, frames, options);
  ASSERT_TRUE(calibrated.calibration_attempted);
  EXPECT_FALSE(supplied.calibration_attempted);
  ASSERT_TRUE(calibrated.calibration.ok()) << ToString(calibrated.calibration.status);
  EXPECT_EQ(calibrated.calibration.supplied.fx, header.camera.fx);
  EXPECT_LT(std::abs(calibrated.calibration.camera.fx / scene.camera.fx - 1.0), 0.003);
  EXPECT_GT(calibrated.calibration.views_usable, 240);  // the upright codes count, not only the floor's
  EXPECT_GT(calibrated.timings.calibration_ms, 0.0);

  double error_calibrated = 0.0, error_supplied = 0.0;
  for (const testing::SyntheticInventory& item : scene.inventory) {
    const InventoryEstimate& c = Find(calibrated, item.payload);
    const InventoryEstimate& s = Find(supplied, item.payload);
    ASSERT_EQ(c.status, InventoryStatus::kOk) << item.payload;
    ASSERT_EQ(s.status, InventoryStatus::kOk) << item.payload;
    error_calibrated += (c.position - item.position).norm();
    error_supplied += (s.position - item.position).norm();
  }
  EXPECT_LT(error_calibrated, 0.5 * error_supplied);

  // The calibration's own uncertainty widens every located code's covariance.
  options.self_calibrate = true;
  options.calibration.propagate = false;
  const EstimateResult unpropagated = EstimatePositions(header, frames, options);
  for (const testing::SyntheticInventory& item : scene.inventory) {
    const InventoryEstimate& with = Find(calibrated, item.payload);
    const InventoryEstimate& without = Find(unpropagated, item.payload);
    ASSERT_TRUE(with.has_covariance && without.has_covariance);
    EXPECT_EQ(with.position, without.position);  // positions do not depend on it
    EXPECT_GT(with.covariance.trace(), without.covariance.trace()) << item.payload;
  }

  // In estimate.json: both cameras, the covariance, the readout.
  const Json doc = EstimateToJson(header, options, calibrated);
  ASSERT_TRUE(doc.contains("calibration"));
  EXPECT_EQ(doc["calibration"]["status"], "ok");
  EXPECT_EQ(doc["calibration"]["covariance"].size(), 36u);
  EXPECT_DOUBLE_EQ(doc["calibration"]["calibrated"]["fx"].get<double>(), calibrated.calibration.camera.fx);
  EXPECT_DOUBLE_EQ(doc["calibration"]["supplied"]["fx"].get<double>(), header.camera.fx);
  EXPECT_TRUE(doc["calibration"].contains("readout_s"));
}

}  // namespace
}  // namespace yardstick

namespace yardstick {
namespace {

TEST(PositionEstimatorTest, CalibrationModes) {
  EstimatorOptions options;
  ApplyMethodPreset("best", options);
  EXPECT_TRUE(options.self_calibrate && options.calibration.estimate_readout &&
              options.calibration.estimate_sheet_bend);
  ApplyCalibrationMode("plain", options);
  EXPECT_TRUE(options.self_calibrate);
  EXPECT_FALSE(options.calibration.estimate_readout || options.calibration.estimate_sheet_bend);
  ApplyCalibrationMode("rolling", options);
  EXPECT_TRUE(options.calibration.estimate_readout);
  EXPECT_FALSE(options.calibration.estimate_sheet_bend);
  ApplyCalibrationMode("off", options);
  EXPECT_FALSE(options.self_calibrate);
  try {
    ApplyCalibrationMode("fast", options);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--calibration"), std::string::npos);
  }
}

}  // namespace
}  // namespace yardstick
