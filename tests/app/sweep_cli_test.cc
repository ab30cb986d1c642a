// `yardstick sweep` end to end: a small sweep run in one process and as two shards through GNU
// parallel must merge to the same bytes; bad sweep files and shard specs are bad input.
#include <gtest/gtest.h>

#include "tests/support/cli_runner.h"

#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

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
    std::ofstream(config_)
        << "name: tiny\nseed: 4\nscene: " << YARDSTICK_SOURCE_DIR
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

// Trials rendered through EGL (held to Mesa's llvmpipe, as on this machine) give OSMesa's rows.
TEST_F(SweepCliTest, EglBackendGivesTheSameRows) {
  const fs::path osmesa = root_ / "osmesa", egl = root_ / "egl";
  ASSERT_EQ(RunYardstick("sweep --quiet --config " + config_.string() + " --out " + osmesa.string()), 0);
  ::setenv("__EGL_VENDOR_LIBRARY_FILENAMES", "/usr/share/glvnd/egl_vendor.d/50_mesa.json", 1);
  ::setenv("LIBGL_ALWAYS_SOFTWARE", "1", 1);
  const int status =
      RunYardstick("sweep --quiet --backend egl --config " + config_.string() + " --out " + egl.string());
  ::unsetenv("__EGL_VENDOR_LIBRARY_FILENAMES");
  ::unsetenv("LIBGL_ALWAYS_SOFTWARE");
  ASSERT_EQ(status, 0);
  const std::string rows = ReadText(osmesa / "shards" / "shard-1-of-1.jsonl");
  EXPECT_FALSE(rows.empty());
  EXPECT_EQ(rows, ReadText(egl / "shards" / "shard-1-of-1.jsonl"));
}

// The paper's method and the best one with the same keypoints and solver: separate rows and
// summary cells keyed by `method`, the best one's with its covariance coverage.
TEST_F(SweepCliTest, TwoMethodsWithTheSameKeypointsAndSolverMerge) {
  const fs::path config = root_ / "methods.yaml", out = root_ / "methods";
  std::ofstream(config) << "name: methods\nseed: 4\nscene: " << YARDSTICK_SOURCE_DIR
                        << "/scenes/test_estimate.yaml\ntrials_per_cell: 2\nscene_overrides:\n  frames: 6\n"
                        << "grid:\n  sensor.noise_sigma: [1]\nestimator:\n  keypoints: [patterns]\n  pnp: [ippe]\n"
                        << "  methods: [paper, best]\n";
  ASSERT_EQ(RunYardstick("sweep --quiet --jobs 1 --config " + config.string() + " --out " + out.string()), 0);
  ASSERT_EQ(RunYardstick("sweep merge " + out.string()), 0);
  std::istringstream results(ReadText(out / "results.jsonl"));
  std::vector<std::string> methods;
  for (std::string line; std::getline(results, line);) {
    const Json row = Json::parse(line);
    EXPECT_EQ(row["keypoints"], "patterns");
    EXPECT_EQ(row["pnp"], "ippe");
    EXPECT_LE(row["inside_95"].get<int>(), row["with_covariance"].get<int>());
    methods.push_back(row["method"].get<std::string>());
  }
  EXPECT_EQ(methods, (std::vector<std::string>{"best", "paper", "best", "paper"}));
  const Json summary = ReadJsonFile(out / "summary.json");
  ASSERT_EQ(summary["cells"].size(), 2u);
  EXPECT_EQ(summary["cells"][0]["method"], "best");
  EXPECT_EQ(summary["cells"][1]["method"], "paper");
  for (const Json& cell : summary["cells"]) {
    EXPECT_EQ(cell["trials"], 2);
    EXPECT_GT(cell["located_fraction"].get<double>(), 0.5);
  }
  // The best method gives every located code a covariance; its coverage is a share of them.
  const Json& best = summary["cells"][0];
  EXPECT_GT(best["with_covariance"].get<int>(), 0);
  EXPECT_GE(best["coverage_95"].get<double>(), 0.0);
  EXPECT_LE(best["coverage_95"].get<double>(), 1.0);
  EXPECT_TRUE(fs::exists(out / "plot_sensor.noise_sigma.png"));
}

TEST_F(SweepCliTest, BadInputExitsTwo) {
  const fs::path out = root_ / "out";
  EXPECT_EQ(RunYardstick("sweep --config " + config_.string() + " --out " + out.string() + " --shard 3/2"), 2);
  EXPECT_EQ(RunYardstick("sweep --config " + config_.string() + " --out " + out.string() + " --shard x"), 2);
  const fs::path empty_grid = root_ / "empty.yaml";
  std::ofstream(empty_grid) << "scene: " << YARDSTICK_SOURCE_DIR << "/scenes/test_estimate.yaml\ngrid: {}\n";
  EXPECT_EQ(RunYardstick("sweep --config " + empty_grid.string() + " --out " + out.string()), 2);
  const fs::path unknown = root_ / "unknown.yaml";
  std::ofstream(unknown) << "scene: " << YARDSTICK_SOURCE_DIR
                         << "/scenes/test_estimate.yaml\ngrid:\n  sensor.noise_sigma: [1]\nbogus: 1\n";
  EXPECT_EQ(RunYardstick("sweep --config " + unknown.string() + " --out " + out.string()), 2);
  EXPECT_EQ(RunYardstick("sweep --config " + (root_ / "missing.yaml").string() + " --out " + out.string()), 2);
  // A shard missing at merge time.
  ASSERT_EQ(RunYardstick("sweep --quiet --config " + config_.string() + " --out " + out.string() + " --shard 1/2"), 0);
  EXPECT_EQ(RunYardstick("sweep merge " + out.string()), 2);
  EXPECT_FALSE(fs::exists(out / "results.jsonl"));
  EXPECT_FALSE(fs::exists(out / "plot_sensor.noise_sigma.png"));
}

// --out must be new, empty or a sweep folder, and a shard file a regular file (issue 19): a
// non-empty folder of something else, a file or a FIFO is exit 2 and left as it is.
TEST_F(SweepCliTest, OutputPlacesAreGuarded) {
  const fs::path photos = root_ / "photos";
  fs::create_directories(photos);
  std::ofstream(photos / "a.jpg") << "x";
  const CliResult result =
      RunYardstickOutput("sweep --quiet --config " + config_.string() + " --out " + photos.string());
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find("not a sweep folder"), std::string::npos) << result.output;
  EXPECT_FALSE(fs::exists(photos / "shards"));
  EXPECT_EQ(RunYardstick("sweep --quiet --config " + config_.string() + " --out " + (photos / "a.jpg").string()), 2);
  EXPECT_EQ(ReadText(photos / "a.jpg"), "x");
  const fs::path fifo = root_ / "fifo" / "shards" / "shard-1-of-1.jsonl";
  fs::create_directories(fifo.parent_path());
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  EXPECT_EQ(RunYardstick("sweep --quiet --config " + config_.string() + " --out " + (root_ / "fifo").string()), 2);
  EXPECT_TRUE(fs::is_fifo(fifo));
}

// `sweep --plan`: every shard's estimate from a calibration run; no --out, nothing written.
TEST_F(SweepCliTest, PlanPrintsEachShardAndWritesNothing) {
  const auto entries = [&] {
    std::vector<std::string> names;
    for (const auto& entry : fs::recursive_directory_iterator(root_)) names.push_back(entry.path().string());
    return names;
  };
  const std::vector<std::string> before = entries();
  const CliResult result = RunYardstickOutput("sweep --plan --jobs 1 --shards 3 --config " + config_.string());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("4 trials (2 cells x 2), 2 result rows per trial, 24 frames"), std::string::npos)
      << result.output;
  for (const char* shard : {"1/3", "2/3", "3/3"}) EXPECT_NE(result.output.find(shard), std::string::npos) << shard;
  EXPECT_EQ(entries(), before);
  EXPECT_EQ(RunYardstick("sweep --plan --shards 0 --config " + config_.string()), 2);
}

}  // namespace
}  // namespace yardstick
