// Flags whose values CLI11 would convert silently: a seed of -1 (2^64-1 after wrapping) or 1e23
// (saturated), a frame rate of 0, nan or -30; and a scene given as a folder. Each is exit 2
// naming the flag, and nothing is written.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "tests/support/cli_runner.h"

namespace fs = std::filesystem;

namespace yardstick {
namespace {

class FlagChecksCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("yardstick_flag_checks_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }
  fs::path root_;
};

TEST_F(FlagChecksCliTest, SeedsOutsideZeroTo2To64AreRefused) {
  const std::string scene = std::string(YARDSTICK_SOURCE_DIR) + "/scenes/test_small.yaml";
  for (const char* seed : {"-1", "1e23", "18446744073709551616", "3.5"}) {
    const fs::path out = root_ / "run";
    const CliResult render =
        RunYardstickOutput("render --scene " + scene + " --frames 1 --quiet --out " + out.string() + " --seed " + seed);
    EXPECT_EQ(render.exit_code, 2) << seed << ": " << render.output;
    EXPECT_NE(render.output.find("--seed"), std::string::npos) << render.output;
    EXPECT_FALSE(fs::exists(out)) << seed;
    const CliResult generate =
        RunYardstickOutput("generate --count 3 --out " + (root_ / "set").string() + " --seed " + seed);
    EXPECT_EQ(generate.exit_code, 2) << seed << ": " << generate.output;
    EXPECT_NE(generate.output.find("--seed"), std::string::npos) << generate.output;
    EXPECT_FALSE(fs::exists(root_ / "set")) << seed;
  }
}

TEST_F(FlagChecksCliTest, FrameRatesMustBeFiniteAndPositive) {
  for (const char* fps : {"0", "nan", "-30", "inf"}) {
    const CliResult estimate =
        RunYardstickOutput("estimate --images " + root_.string() + " --camera " + (root_ / "camera.yaml").string() +
                           " --out " + (root_ / "e.json").string() + " --fps " + fps);
    EXPECT_EQ(estimate.exit_code, 2) << fps << ": " << estimate.output;
    EXPECT_NE(estimate.output.find("--fps"), std::string::npos) << fps << ": " << estimate.output;
    EXPECT_NE(estimate.output.find("finite number above 0"), std::string::npos) << estimate.output;
  }
}

TEST_F(FlagChecksCliTest, ASceneFolderIsNamedAsAFolder) {
  const CliResult render =
      RunYardstickOutput("render --scene " + root_.string() + " --frames 1 --quiet --out " + (root_ / "run").string());
  EXPECT_EQ(render.exit_code, 2) << render.output;
  EXPECT_NE(render.output.find("is a folder"), std::string::npos) << render.output;
}

}  // namespace
}  // namespace yardstick
