#include "estimator/estimate_io.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "estimator/detections_io.h"
#include "tests/support/synthetic_detections.h"

namespace yardstick {
namespace {

testing::SyntheticScene Scene() {
  testing::SyntheticScene scene;
  scene.camera.distortion = {-0.05, 0.01, 0, 0, 0};
  scene.T_world_camera = testing::OrbitPoses(80, 0.8, 1.3, -45.0, 90.0, 1.6);
  scene.inventory = {{"YS1:I:A", Eigen::Vector3d(-2.2, 0.0, 0.8)}, {"YS1:I:B", Eigen::Vector3d(-2.0, 0.6, 0.4)}};
  scene.pixel_noise = 0.5;
  scene.extra_payloads = {"junk"};
  return scene;
}

TEST(EstimateIoTest, DeterministicAndThreadIndependent) {
  const testing::SyntheticScene scene = Scene();
  const DetectionsHeader header = testing::SyntheticHeader(scene);
  const auto frames = testing::SyntheticDetections(scene);
  EstimatorOptions options;
  options.num_threads = 1;
  const std::string one = DumpJson(EstimateToJson(header, options, EstimatePositions(header, frames, options)));
  options.num_threads = 2;
  const std::string two = DumpJson(EstimateToJson(header, options, EstimatePositions(header, frames, options)));
  options.num_threads = 5;
  const std::string five = DumpJson(EstimateToJson(header, options, EstimatePositions(header, frames, options)));
  EXPECT_EQ(one, two);
  EXPECT_EQ(one, five);
  EXPECT_EQ(one.find("null"), std::string::npos);
  EXPECT_EQ(one.find("timings"), std::string::npos);
}

// `--from-detections`: the back half on the saved file gives the same document byte for byte.
TEST(EstimateIoTest, FromDetectionsReproducesTheEstimate) {
  const testing::SyntheticScene scene = Scene();
  const DetectionsHeader header = testing::SyntheticHeader(scene);
  const auto frames = testing::SyntheticDetections(scene);
  const std::string path = ::testing::TempDir() + "estimate_io_detections.jsonl";
  WriteDetectionsFile(path, header, frames);
  const DetectionsFile file = ReadDetectionsFile(path);
  for (int v = 0; v < 4; ++v) {
    EstimatorOptions options;
    options.use_dbscan = v & 1;
    options.use_correction = v & 2;
    options.keypoints = KeypointSet::kDataZone;
    const std::string direct = DumpJson(EstimateToJson(header, options, EstimatePositions(header, frames, options)));
    const std::string replay =
        DumpJson(EstimateToJson(file.header, options, EstimatePositions(file.header, file.frames, options)));
    EXPECT_EQ(direct, replay) << VariantName(options);
  }
}

TEST(EstimateIoTest, DocumentLayout) {
  const testing::SyntheticScene scene = Scene();
  const DetectionsHeader header = testing::SyntheticHeader(scene);
  EstimatorOptions options;
  options.pnp = PnpMethod::kIppeSquare;
  options.keypoints = KeypointSet::kDataZone;
  const EstimateResult result = EstimatePositions(header, testing::SyntheticDetections(scene), options);
  const std::string path = ::testing::TempDir() + "estimate_io_estimate.json";
  WriteEstimateJson(path, header, options, result, Json{{"front_half_ms", 12.5}});
  const Json doc = ReadJsonFile(path);
  EXPECT_EQ(doc["format"], kEstimateFormat);
  EXPECT_EQ(doc["variant"]["name"], "proposed");
  EXPECT_EQ(doc["variant"]["pnp"], "ippe_square");
  EXPECT_EQ(doc["variant"]["pnp_used"], "ippe");
  EXPECT_EQ(doc["variant"]["keypoints"], "datazone");
  EXPECT_EQ(doc["summary"]["payloads_outside_schema"], 80);
  EXPECT_EQ(doc.back().size(), 8u);           // timings is the last key: 7 back-half entries + 1 extra
  EXPECT_FALSE(doc.contains("calibration"));  // only with --calibration
  EXPECT_EQ(doc["variant"]["calibrate"], false);
  EXPECT_EQ(doc["timings"]["front_half_ms"], 12.5);
  ASSERT_EQ(doc["frames"].size(), 80u);
  const Json& frame = doc["frames"][0];
  EXPECT_EQ(frame["status"], "ok");
  EXPECT_EQ(frame["T_world_camera"].size(), 4u);
  EXPECT_EQ(frame["inventory"][0]["payload"], "YS1:I:A");
  EXPECT_EQ(frame["inventory"][0]["label"], 0);
  ASSERT_EQ(doc["inventory"].size(), 2u);
  EXPECT_EQ(doc["inventory"][0]["status"], "ok");
  EXPECT_EQ(doc["inventory"][0]["position"].size(), 3u);

  const std::vector<EstimatedPosition> positions = ReadEstimatedPositions(path);
  ASSERT_EQ(positions.size(), 2u);
  EXPECT_EQ(positions[0].payload, "YS1:I:A");
  EXPECT_EQ(positions[0].status, "ok");
  EXPECT_EQ(positions[0].position, result.inventory[0].position);  // exact through the text
  EXPECT_EQ(positions[0].pairs_used, result.inventory[0].pairs_used);
  EXPECT_LT((positions[0].position - scene.inventory[0].position).norm(), 0.05);
}

TEST(EstimateIoTest, StatusesInsteadOfPositions) {
  testing::SyntheticScene scene = Scene();
  scene.include_ground = false;
  const DetectionsHeader header = testing::SyntheticHeader(scene);
  const EstimateResult result = EstimatePositions(header, testing::SyntheticDetections(scene), EstimatorOptions{});
  const Json doc = EstimateToJson(header, EstimatorOptions{}, result);
  for (const Json& item : doc["inventory"]) {
    EXPECT_EQ(item["status"], "no_ground_frames");
    EXPECT_FALSE(item.contains("position"));
  }
  EXPECT_EQ(doc["frames"][0]["status"], "no_ground_code");
  EXPECT_FALSE(doc["frames"][0].contains("T_world_camera"));
}

TEST(EstimateIoTest, ReadingABadEstimateNamesTheField) {
  const std::string path = ::testing::TempDir() + "estimate_io_bad.json";
  {
    std::ofstream out(path);
    out << R"({"format": "yardstick-estimate", "inventory": [{"payload": "YS1:I:A", "status": "ok"}]})";
  }
  try {
    ReadEstimatedPositions(path);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("inventory[0].position"), std::string::npos) << e.what();
  }
}

TEST(EstimateIoTest, CovarianceRoundTripsExactly) {
  testing::SyntheticScene scene;
  scene.T_world_camera = testing::OrbitPoses(40, 0.8, 1.3, -45.0, 90.0, 1.6);
  scene.inventory = {{"YS1:I:A", Eigen::Vector3d(-2.2, 0.0, 0.8)}};
  scene.pixel_noise = 0.3;
  const DetectionsHeader header = testing::SyntheticHeader(scene);
  const auto frames = testing::SyntheticDetections(scene);
  EstimatorOptions options;
  options.position = PositionMethod::kRays;
  const EstimateResult result = EstimatePositions(header, frames, options);
  ASSERT_TRUE(result.inventory.at(0).has_covariance);
  const std::string path = ::testing::TempDir() + "best_estimator_roundtrip_" + std::to_string(::getpid()) + ".json";
  WriteEstimateJson(path, header, options, result);
  const std::vector<EstimatedPosition> read = ReadEstimatedPositions(path);
  ASSERT_EQ(read.size(), 1u);
  ASSERT_TRUE(read[0].has_covariance);
  EXPECT_EQ(read[0].covariance, result.inventory[0].covariance);  // 17 significant digits
  EXPECT_EQ(read[0].position, result.inventory[0].position);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace yardstick
