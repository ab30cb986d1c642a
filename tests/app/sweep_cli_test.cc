// `yardstick sweep` end to end: a small sweep run in one process and as two shards through GNU
// parallel must merge to the same bytes; bad sweep files and shard specs are bad input.
#include <gtest/gtest.h>

#include "tests/cli_runner.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <opencv2/core.hpp>

#include "core/image_io.h"
#include "core/json_io.h"

namespace fs = std::filesystem;

namespace yardstick {
namespace {

class SweepCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("yardstick_sweep_cli_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
    config_ = root_ / "tiny.yaml";
    std::ofstream(config_) << "name: tiny\nseed: 4\nscene: " << YARDSTICK_SOURCE_DIR
                           << "/scenes/test_estimate.yaml\ntrials_per_cell: 2\nscene_overrides:\n  frames: 6\n"
                           << "grid:\n  sensor.noise_sigma: [1, 6]\nestimator:\n  keypoints: [datazone, quad]\n  pnp: [ippe]\n";
  }
  void TearDown() override { fs::remove_all(root_); }
  fs::path root_, config_;
};

TEST_F(SweepCliTest, TwoShardsThroughGnuParallelMergeToTheOneProcessRun) {
  const fs::path one = root_ / "one", two = root_ / "two";
  ASSERT_EQ(RunYardstick("sweep --quiet --config " + config_.string() + " --out " + one.string()), 0);
  ASSERT_EQ(RunYardstick("sweep merge " + one.string()), 0);
  const std::string command = "parallel -j2 " + std::string(YARDSTICK_BINARY) + " sweep --quiet --jobs 1 --config " +
                              config_.string() + " --out " + two.string() + " --shard {}/2 ::: 1 2 >/dev/null 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0);
  // Merging before every shard is there is refused; re-running a shard is idempotent.
  ASSERT_EQ(RunYardstick("sweep --quiet --config " + config_.string() + " --out " + two.string() + " --shard 2/2"), 0);
  ASSERT_EQ(RunYardstick("sweep merge " + two.string()), 0);
  EXPECT_EQ(ReadText(one / "results.jsonl"), ReadText(two / "results.jsonl"));
  EXPECT_EQ(ReadText(one / "summary.json"), ReadText(two / "summary.json"));
  // The plot of the swept parameter: a PNG, and the same bytes however the trials were sharded.
  const fs::path plot = one / "plot_sensor.noise_sigma.png";
  ASSERT_TRUE(fs::exists(plot));
  const cv::Mat image = ReadImageBgr8(plot);
  EXPECT_EQ(image.cols, 1200);
  EXPECT_EQ(image.rows, 800);
  EXPECT_EQ(ReadText(plot), ReadText(two / "plot_sensor.noise_sigma.png"));
  const Json summary = ReadJsonFile(one / "summary.json");
  EXPECT_EQ(summary["trials"], 4);
  ASSERT_EQ(summary["cells"].size(), 4u);  // 2 cells x 2 keypoint sets
  for (const Json& cell : summary["cells"]) {
    EXPECT_EQ(cell["trials"], 2);
    EXPECT_GT(cell["located_fraction"].get<double>(), 0.5);
  }
}

TEST_F(SweepCliTest, BadInputExitsTwo) {
  const fs::path out = root_ / "out";
  EXPECT_EQ(RunYardstick("sweep --config " + config_.string() + " --out " + out.string() + " --shard 3/2"), 2);
  EXPECT_EQ(RunYardstick("sweep --config " + config_.string() + " --out " + out.string() + " --shard x"), 2);
  const fs::path empty_grid = root_ / "empty.yaml";
  std::ofstream(empty_grid) << "scene: " << YARDSTICK_SOURCE_DIR << "/scenes/test_estimate.yaml\ngrid: {}\n";
  EXPECT_EQ(RunYardstick("sweep --config " + empty_grid.string() + " --out " + out.string()), 2);
  const fs::path unknown = root_ / "unknown.yaml";
  std::ofstream(unknown) << "scene: " << YARDSTICK_SOURCE_DIR << "/scenes/test_estimate.yaml\ngrid:\n  sensor.noise_sigma: [1]\nbogus: 1\n";
  EXPECT_EQ(RunYardstick("sweep --config " + unknown.string() + " --out " + out.string()), 2);
  EXPECT_EQ(RunYardstick("sweep --config " + (root_ / "missing.yaml").string() + " --out " + out.string()), 2);
  // A shard missing at merge time.
  ASSERT_EQ(RunYardstick("sweep --quiet --config " + config_.string() + " --out " + out.string() + " --shard 1/2"), 0);
  EXPECT_EQ(RunYardstick("sweep merge " + out.string()), 2);
  EXPECT_FALSE(fs::exists(out / "results.jsonl"));
  EXPECT_FALSE(fs::exists(out / "plot_sensor.noise_sigma.png"));
}

}  // namespace
}  // namespace yardstick
