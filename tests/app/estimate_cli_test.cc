// `yardstick estimate` and `eval score` end to end on a small rendered run.
#include <gtest/gtest.h>

#include "tests/support/cli_runner.h"

#include <sys/wait.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/json_io.h"

namespace fs = std::filesystem;

namespace yardstick {
namespace {

Json WithoutTimings(Json json) {
  json.erase("timings");
  return json;
}

class EstimateCliTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() / ("yardstick_estimate_cli_" + std::to_string(::getpid()));
    fs::create_directories(root_);
    run_ = root_ / "run";
    ASSERT_EQ(RunYardstick("render --quiet --scene " + std::string(YARDSTICK_SOURCE_DIR) +
                           "/scenes/test_estimate.yaml --sensor off --seed 1 --out " + run_.string()),
              0);
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }
  static fs::path root_, run_;
};
fs::path EstimateCliTest::root_, EstimateCliTest::run_;

TEST_F(EstimateCliTest, OracleGeometryAndDetectionsRoundTrip) {
  const fs::path e1 = root_ / "e1.json", e2 = root_ / "e2.json", det = root_ / "det.jsonl",
                 score = root_ / "score.json";
  ASSERT_EQ(
      RunYardstick("estimate --quiet --run " + run_.string() + " --segmenter oracle --keypoints datazone --pnp ippe " +
                   "--out " + e1.string() + " --detections-out " + det.string()),
      0);
  ASSERT_EQ(RunYardstick("estimate --quiet --from-detections " + det.string() +
                         " --keypoints datazone --pnp ippe --out " + e2.string()),
            0);
  EXPECT_EQ(WithoutTimings(ReadJsonFile(e1)), WithoutTimings(ReadJsonFile(e2)));
  // Same bytes up to the timings object, which comes last.
  const std::string t1 = ReadText(e1), t2 = ReadText(e2);
  EXPECT_EQ(t1.substr(0, t1.find("\"timings\"")), t2.substr(0, t2.find("\"timings\"")));
  ASSERT_EQ(
      RunYardstick("eval score --run " + run_.string() + " --estimate " + e1.string() + " --out " + score.string()), 0);
  const Json scores = ReadJsonFile(score);
  EXPECT_EQ(scores["located"].get<int>(), 3);
  for (const Json& code : scores["per_code"]) {
    if (code["status"] == "ok") EXPECT_LT(code["error_m"].get<double>(), 0.01) << code["payload"];
  }
  EXPECT_EQ(ReadText(e1).find("NaN"), std::string::npos);
}

TEST_F(EstimateCliTest, ClassicalRunsAndSameInputsGiveSameBytes) {
  const fs::path a = root_ / "a.json", b = root_ / "b.json";
  ASSERT_EQ(RunYardstick("estimate --quiet --jobs 1 --run " + run_.string() + " --out " + a.string()), 0);
  ASSERT_EQ(RunYardstick("estimate --quiet --jobs 2 --run " + run_.string() + " --out " + b.string()), 0);
  EXPECT_EQ(WithoutTimings(ReadJsonFile(a)), WithoutTimings(ReadJsonFile(b)));
}

TEST_F(EstimateCliTest, BadInputExitsTwoAndWritesNothing) {
  const fs::path out = root_ / "never.json";
  // A run folder without camera.yaml.
  const fs::path no_camera = root_ / "no_camera";
  fs::create_directories(no_camera);
  fs::copy(run_ / "frames", no_camera / "frames", fs::copy_options::recursive);
  EXPECT_EQ(RunYardstick("estimate --run " + no_camera.string() + " --out " + out.string()), 2);
  // A malformed camera matrix.
  const fs::path bad_camera = root_ / "bad_camera.yaml";
  std::ofstream(bad_camera) << "%YAML:1.0\n---\nimage_width: 320\nimage_height: 320\ncamera_matrix: [1, 2]\n";
  EXPECT_EQ(RunYardstick("estimate --images " + (run_ / "frames").string() + " --camera " + bad_camera.string() +
                         " --out " + out.string()),
            2);
  // Not a video, and a missing one.
  EXPECT_EQ(RunYardstick("estimate --video " + bad_camera.string() + " --camera " + (run_ / "camera.yaml").string() +
                         " --out " + out.string()),
            2);
  EXPECT_EQ(RunYardstick("estimate --video " + (root_ / "none.mp4").string() + " --camera " +
                         (run_ / "camera.yaml").string() + " --out " + out.string()),
            2);
  EXPECT_EQ(RunYardstick("estimate --run " + run_.string() + " --pnp nonsense --out " + out.string()), 2);
  EXPECT_EQ(RunYardstick("estimate --run " + run_.string() + " --video x.mp4 --out " + out.string()), 2);
  // A truncated detections file.
  const fs::path det = root_ / "trunc.jsonl";
  std::ofstream(det) << "{\"format\": \"yardstick-detections\", \"version\": 1, \"camera\": {";
  EXPECT_EQ(RunYardstick("estimate --from-detections " + det.string() + " --out " + out.string()), 2);
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(EstimateCliTest, TruncatedVideoNeverCrashes) {
  const std::string video = ReadText(run_ / "video.mp4");
  const fs::path truncated = root_ / "truncated.mp4";
  std::ofstream(truncated, std::ios::binary) << video.substr(0, video.size() / 3);
  const fs::path out = root_ / "truncated.json";
  const int code = RunYardstick("estimate --video " + truncated.string() + " --camera " +
                                (run_ / "camera.yaml").string() + " --out " + out.string());
  EXPECT_TRUE(code == 0 || code == 2) << code;
  if (code == 0) EXPECT_NO_THROW(ReadJsonFile(out));
  if (code == 2) EXPECT_FALSE(fs::exists(out));
}

TEST_F(EstimateCliTest, FramesWithoutGroundCodeGiveStatusesNotErrors) {
  const fs::path det = root_ / "det_all.jsonl", det_no_ground = root_ / "det_no_ground.jsonl", out = root_ / "ng.json";
  ASSERT_EQ(RunYardstick("estimate --quiet --run " + run_.string() + " --segmenter oracle --out " +
                         (root_ / "x.json").string() + " --detections-out " + det.string()),
            0);
  std::ifstream in(det);
  std::ofstream filtered(det_no_ground);
  std::string line;
  bool header = true;
  while (std::getline(in, line)) {
    Json json = Json::parse(line);
    if (!header) {
      Json kept = Json::array();
      for (const Json& code : json["codes"]) {
        if (code["payload"].get<std::string>().rfind("YS1:G:", 0) != 0) kept.push_back(code);
      }
      json["codes"] = kept;
    }
    header = false;
    filtered << json.dump() << "\n";
  }
  filtered.close();
  ASSERT_EQ(RunYardstick("estimate --from-detections " + det_no_ground.string() + " --out " + out.string()), 0);
  const Json estimate = ReadJsonFile(out);
  ASSERT_FALSE(estimate["inventory"].empty());
  for (const Json& code : estimate["inventory"]) EXPECT_EQ(code["status"], "no_ground_frames");
}

}  // namespace
}  // namespace yardstick
