// `yardstick check` as the nightly job runs it: exit 0 on the baseline's own report, 1 when a
// figure is perturbed beyond its tolerance, 2 on a malformed baseline.
#include <gtest/gtest.h>

#include "tests/support/cli_runner.h"

#include <sys/wait.h>

#include <filesystem>
#include <fstream>

#include "core/json_io.h"

namespace fs = std::filesystem;

namespace yardstick {
namespace {

TEST(CheckCliTest, PerturbedFigureFailsTheCheck) {
  const fs::path root = fs::temp_directory_path() / ("yardstick_check_cli_" + std::to_string(::getpid()));
  fs::create_directories(root / "report");
  Json report = {{"cells", Json::array({{{"variant", "proposed"},
                                         {"keypoints", "datazone"},
                                         {"pnp", "ippe"},
                                         {"mean_m", 0.1},
                                         {"sd_m", 0.05},
                                         {"median_m", 0.09},
                                         {"located", 30}}})}};
  WriteJsonAtomic(root / "report" / "ablation.json", report);
  const std::string base = (root / "baseline.json").string();
  ASSERT_EQ(RunYardstick("check --report " + (root / "report").string() + " --baseline " + base + " --update-baseline"),
            0);
  EXPECT_EQ(RunYardstick("check --report " + (root / "report").string() + " --baseline " + base), 0);
  report["cells"][0]["mean_m"] = 0.2;  // tolerance is 10% (no per-code errors): 0.01 m
  WriteJsonAtomic(root / "report" / "ablation.json", report);
  EXPECT_EQ(RunYardstick("check --report " + (root / "report").string() + " --baseline " + base), 1);
  std::ofstream(base) << "{\"figures\": {\"x\": {\"value\": \"a\"}}}";
  EXPECT_EQ(RunYardstick("check --report " + (root / "report").string() + " --baseline " + base), 2);
  EXPECT_EQ(RunYardstick("check --report " + (root / "missing").string() + " --baseline " + base), 2);
  // A baseline without figures checks nothing: refused, not passed.
  std::ofstream(base, std::ios::trunc) << "{\"format\": \"yardstick-baseline\", \"version\": 2, \"figures\": {}}";
  const CliResult empty = RunYardstickOutput("check --report " + (root / "report").string() + " --baseline " + base);
  EXPECT_EQ(empty.exit_code, 2) << empty.output;
  EXPECT_NE(empty.output.find("'figures' is empty"), std::string::npos) << empty.output;
  fs::remove_all(root);
}

}  // namespace
}  // namespace yardstick
