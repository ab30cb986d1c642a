// `yardstick eval ablation` end to end on a small rendered run: the tables, the findings and
// the PNG plots are written, the same run gives the same bytes, bad input writes nothing.
#include <gtest/gtest.h>

#include "tests/support/cli_runner.h"

#include <unistd.h>

#include <filesystem>

#include <opencv2/core.hpp>

#include "core/image_io.h"
#include "core/json_io.h"

namespace fs = std::filesystem;

namespace yardstick {
namespace {

class AblationCliTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() / ("yardstick_ablation_cli_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
    run_ = root_ / "run";
    ASSERT_EQ(RunYardstick("render --quiet --scene " + std::string(YARDSTICK_SOURCE_DIR) +
                           "/scenes/test_estimate.yaml --seed 1 --no-video --out " + run_.string()),
              0);
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }
  static fs::path root_, run_;
};
fs::path AblationCliTest::root_, AblationCliTest::run_;

TEST_F(AblationCliTest, WritesTablesAndPlotsDeterministically) {
  const fs::path a = root_ / "a", b = root_ / "b";
  ASSERT_EQ(
      RunYardstick("eval ablation --quiet --jobs 1 --pnp epnp,ippe --run " + run_.string() + " --out " + a.string()),
      0);
  ASSERT_EQ(
      RunYardstick("eval ablation --quiet --jobs 2 --pnp epnp,ippe --run " + run_.string() + " --out " + b.string()),
      0);
  for (const char* name : {"ablation.md", "ablation.csv", "ablation.json", "detections_0.jsonl"}) {
    EXPECT_TRUE(fs::exists(a / name)) << name;
  }
  EXPECT_EQ(ReadJsonFile(a / "ablation.json")["cells"].size(), 16u);  // 4 variants x 2 keypoint sets x 2 solvers
  // The report names the world its run was rendered in (manifest.json's "world").
  EXPECT_NE(ReadText(a / "ablation.md").find("- test_estimate ("), std::string::npos);
  const Json runs = ReadJsonFile(a / "ablation.json")["runs"];
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0]["world"]["seed"], 1);
  EXPECT_EQ(runs[0]["world"]["scene"], "test_estimate");
  for (const char* name : {"errors.png", "pairs_sin_vs_error.png", "trajectory.png"}) {
    const cv::Mat image = ReadImageBgr8(a / name);
    EXPECT_EQ(image.cols, 1200) << name;
    EXPECT_EQ(image.rows, 800) << name;
    EXPECT_EQ(ReadText(a / name), ReadText(b / name)) << name;
  }
}

TEST_F(AblationCliTest, BadInputExitsTwoAndWritesNothing) {
  const fs::path out = root_ / "never";
  EXPECT_EQ(RunYardstick("eval ablation --run " + (root_ / "missing").string() + " --out " + out.string()), 2);
  EXPECT_EQ(RunYardstick("eval ablation --run " + run_.string() + " --pnp nonsense --out " + out.string()), 2);
  // A malformed groundtruth.txt is bad input too (the trajectory plot reads it).
  const fs::path broken = root_ / "broken";
  fs::copy(run_, broken, fs::copy_options::recursive);
  std::ofstream(broken / "groundtruth.txt") << "0 1 2\n";
  EXPECT_EQ(RunYardstick("eval ablation --quiet --run " + broken.string() + " --out " + out.string()), 2);
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace yardstick
