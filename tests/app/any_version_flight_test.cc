// Flights past codes printed at QR versions 2, 4 and 6 (issue #17), end to end: render, the
// front half on the oracle masks, the back half with the detected version's geometry, score.
// The oracle geometry check of the paper's codes (estimate_cli_test) must hold for each:
// `--sensor off`, oracle segmenter, IPPE on the data zone, every error under 1 cm; and the
// version's own pattern points locate every code under 2 mm.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "core/json_io.h"
#include "tests/support/cli_runner.h"

namespace fs = std::filesystem;

namespace yardstick {
namespace {

struct Printed {
  int version;
  const char* ground_level;  // the 22-character ground payload needs 2-Q or better at version 2
  const char* inventory_level;
};

// scenes/test_estimate.yaml at 1440 x 1440 (its codes 105-150 px, 2.6 px per module at
// version 6) with every code printed as `printed` says.
std::string SceneText(const Printed& printed) {
  std::ifstream in(std::string(YARDSTICK_SOURCE_DIR) + "/scenes/test_estimate.yaml");
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string text = buffer.str();
  const auto replace_all = [&](const std::string& from, const std::string& to) {
    for (size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
      text.replace(at, from.size(), to);
  };
  replace_all("  width: 960\n  height: 960\n", "  width: 1440\n  height: 1440\n");
  const std::string v = std::to_string(printed.version);
  replace_all("  - position: [0, 0, 0]\n    side_m: 0.2\n", "  - position: [0, 0, 0]\n    side_m: 0.2\n    version: " +
                                                                v + "\n    ec_level: " + printed.ground_level + "\n");
  replace_all("        side_m: 0.2\n",
              "        side_m: 0.2\n        version: " + v + "\n        ec_level: " + printed.inventory_level + "\n");
  replace_all("  item_prefix: \"GEN-\"\n",
              "  item_prefix: \"GEN-\"\n  version: " + v + "\n  ec_level: " + printed.inventory_level + "\n");
  return text;
}

class AnyVersionFlightTest : public ::testing::TestWithParam<Printed> {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("yardstick_any_version_" + std::to_string(::getpid()) + "_" + std::to_string(GetParam().version));
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }

  // Scores `estimate` against `run`'s truth: all three inventory codes located, each within
  // `max_error_m`.
  void ExpectEveryCodeWithin(const fs::path& run, const fs::path& estimate, double max_error_m) {
    const fs::path score = root_ / (estimate.stem().string() + "_score.json");
    ASSERT_EQ(RunYardstick("eval score --run " + run.string() + " --estimate " + estimate.string() + " --out " +
                           score.string()),
              0);
    const Json scores = ReadJsonFile(score);
    EXPECT_EQ(scores["located"].get<int>(), 3);
    for (const Json& code : scores["per_code"]) {
      ASSERT_EQ(code["status"], "ok") << code["payload"];
      EXPECT_LT(code["error_m"].get<double>(), max_error_m) << code["payload"];
    }
  }

  fs::path root_;
};

TEST_P(AnyVersionFlightTest, OracleGeometryHoldsAtEveryVersion) {
  const Printed printed = GetParam();
  const fs::path scene = root_ / "scene.yaml", run = root_ / "run", estimate = root_ / "estimate.json",
                 detections = root_ / "detections.jsonl";
  std::ofstream(scene) << SceneText(printed);
  const CliResult rendered =
      RunYardstickOutput("render --quiet --scene " + scene.string() + " --sensor off --seed 1 --out " + run.string());
  ASSERT_EQ(rendered.exit_code, 0) << rendered.output;
  const Json markers = ReadJsonFile(run / "markers.json");
  ASSERT_EQ(markers["markers"].size(), 4u);
  for (const Json& m : markers["markers"]) EXPECT_EQ(m["qr"]["version"].get<int>(), printed.version) << m["id"];

  const CliResult estimated = RunYardstickOutput("estimate --quiet --run " + run.string() +
                                                 " --segmenter oracle --keypoints datazone --pnp ippe --out " +
                                                 estimate.string() + " --detections-out " + detections.string());
  ASSERT_EQ(estimated.exit_code, 0) << estimated.output;
  // Every decoded code says the version it was printed at.
  std::ifstream lines(detections);
  std::string line;
  std::getline(lines, line);  // the header
  int decoded = 0;
  while (std::getline(lines, line)) {
    const Json frame = Json::parse(line);
    for (const Json& code : frame["codes"]) {
      EXPECT_EQ(code.value("version", 3), printed.version) << code["payload"];
      EXPECT_GE(code["pattern_points"].size(), 40u) << code["payload"];  // every version has them
      ++decoded;
    }
  }
  EXPECT_GT(decoded, 12);  // the ground code in most of the 12 frames, and inventory codes

  ExpectEveryCodeWithin(run, estimate, 0.01);
  // The pattern points of the version's own layout: a tenth of the data zone's error (measured
  // 0.02-0.17 mm against 0.4-1.2 mm), every code under 2 mm.
  const fs::path patterns = root_ / "patterns.json";
  ASSERT_EQ(RunYardstick("estimate --quiet --from-detections " + detections.string() +
                         " --keypoints patterns --pnp ippe --out " + patterns.string()),
            0);
  ExpectEveryCodeWithin(run, patterns, 0.002);
}

INSTANTIATE_TEST_SUITE_P(Versions, AnyVersionFlightTest,
                         ::testing::Values(Printed{2, "Q", "H"}, Printed{4, "H", "M"}, Printed{6, "H", "Q"}),
                         [](const ::testing::TestParamInfo<Printed>& info) {
                           return "Version" + std::to_string(info.param.version);
                         });

}  // namespace
}  // namespace yardstick
