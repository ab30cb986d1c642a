#include "core/output_guard.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <fstream>
#include <string>

#include "core/error.h"

namespace fs = std::filesystem;

namespace yardstick {
namespace {

class OutputGuardTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("yardstick_output_guard_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_ / "run" / "frames");
    std::ofstream(root_ / "detections.jsonl") << "{}\n";
  }
  void TearDown() override { fs::remove_all(root_); }
  fs::path root_;
};

// The message of the refusal, empty when the outputs were accepted.
std::string Refusal(const std::vector<FlagPath>& outputs, const std::vector<FlagPath>& inputs) {
  try {
    CheckOutputsApart(outputs, inputs);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST_F(OutputGuardTest, RefusesAnOutputThatIsAnInput) {
  const fs::path d = root_ / "detections.jsonl";
  const std::string message = Refusal({{"--out", d}}, {{"--from-detections", d}});
  EXPECT_NE(message.find("--out"), std::string::npos) << message;
  EXPECT_NE(message.find("--from-detections"), std::string::npos) << message;
  // Spelled differently, the same file: "..", "./", a symlink, a trailing slash on a folder.
  EXPECT_NE(Refusal({{"--out", root_ / "run" / ".." / "detections.jsonl"}}, {{"--from-detections", d}}), "");
  fs::create_symlink("detections.jsonl", root_ / "link.jsonl");
  EXPECT_NE(Refusal({{"--out", root_ / "link.jsonl"}}, {{"--from-detections", d}}), "");
  EXPECT_NE(Refusal({{"--out", root_.string() + "/run/"}}, {{"--run", root_ / "run"}}), "");
}

TEST_F(OutputGuardTest, RefusesAnOutputFolderThatContainsAnInput) {
  EXPECT_NE(Refusal({{"--out", root_}}, {{"--run", root_ / "run"}}), "");
  EXPECT_NE(Refusal({{"--out", root_ / "run"}}, {{"--scene", root_ / "run" / "scene.yaml"}}), "");
}

TEST_F(OutputGuardTest, RefusesTwoOutputsOnOnePath) {
  const fs::path e = root_ / "estimate.json";
  EXPECT_NE(Refusal({{"--out", e}, {"--detections-out", e}}, {}), "");
  EXPECT_NE(Refusal({{"--out", root_ / "a" / "b.json"}, {"--detections-out", root_ / "a"}}, {}), "");
}

TEST_F(OutputGuardTest, AllowsOutputsBesideOrInsideInputFolders) {
  const fs::path run = root_ / "run";
  EXPECT_EQ(
      Refusal({{"--out", run / "estimate.json"}, {"--detections-out", run / "detections.jsonl"}}, {{"--run", run}}),
      "");
  EXPECT_EQ(Refusal({{"--out", root_ / "report"}}, {{"--run", run}}), "");
  EXPECT_EQ(Refusal({{"--out", root_ / "runs"}}, {{"--run", run}}), "");  // a name prefix is not a folder
  EXPECT_EQ(Refusal({{"--out", ""}, {"--detections-out", ""}}, {{"--run", ""}}), "");
}

}  // namespace
}  // namespace yardstick
