// An installed copy (`cmake --install BUILD --prefix P`) is relocatable: the binary carries no
// source path, finds its scenes under P/share/yardstick, and renders and estimates from another
// working folder.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "core/json_io.h"
#include "tests/support/cli_runner.h"

namespace fs = std::filesystem;

namespace yardstick {
namespace {

int Shell(const std::string& command) {
  const int status = std::system((command + " >/dev/null 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

class InstallCliTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() / ("yardstick_install_cli_" + std::to_string(::getpid()));
    prefix_ = root_ / "prefix";
    work_ = root_ / "elsewhere";
    fs::create_directories(work_);
    install_rc_ = Shell("cmake --install " + std::string(YARDSTICK_BUILD_DIR) + " --prefix " + prefix_.string());
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }
  // The installed binary run from `work_`, with no YARDSTICK_DATA_DIR to lean on.
  static int Installed(const std::string& args) {
    return Shell("cd " + work_.string() + " && env -u YARDSTICK_DATA_DIR " + (prefix_ / "bin" / "yardstick").string() +
                 " " + args);
  }
  static fs::path root_, prefix_, work_;
  static int install_rc_;
};
fs::path InstallCliTest::root_, InstallCliTest::prefix_, InstallCliTest::work_;
int InstallCliTest::install_rc_ = -1;

TEST_F(InstallCliTest, BinaryCarriesNoSourcePath) {
  ASSERT_EQ(install_rc_, 0);
  const std::string binary = ReadText(prefix_ / "bin" / "yardstick");
  ASSERT_FALSE(binary.empty());
  EXPECT_EQ(binary.find(YARDSTICK_SOURCE_DIR), std::string::npos)
      << "the installed binary contains " << YARDSTICK_SOURCE_DIR;
  EXPECT_TRUE(fs::is_regular_file(prefix_ / "share" / "yardstick" / "scenes" / "paper_yard.yaml"));
  EXPECT_TRUE(fs::is_regular_file(prefix_ / "share" / "yardstick" / "models" / "qr_unet_w8d5.onnx"));
}

TEST_F(InstallCliTest, RendersAndEstimatesFromAnotherFolder) {
  ASSERT_EQ(install_rc_, 0);
  const fs::path scene = prefix_ / "share" / "yardstick" / "scenes" / "test_estimate.yaml";
  ASSERT_EQ(Installed("render --quiet --scene " + scene.string() + " --sensor off --seed 1 --out run"), 0);
  ASSERT_EQ(Installed("estimate --quiet --run run --segmenter oracle --out estimate.json"), 0);
  ASSERT_EQ(Installed("eval score --run run --estimate estimate.json --out score.json"), 0);
  EXPECT_GT(ReadJsonFile(work_ / "score.json")["located"].get<int>(), 0);
}

TEST_F(InstallCliTest, DefaultSceneComesFromTheInstalledData) {
  ASSERT_EQ(install_rc_, 0);
  // No scenes/ in the working folder: the default paper_yard must come from P/share/yardstick.
  ASSERT_EQ(Installed("render --quiet --frames 1 --sensor off --no-video --out default_run"), 0);
  const Json manifest = ReadJsonFile(work_ / "default_run" / "manifest.json");
  const std::string scene = manifest["scene"].get<std::string>();
  EXPECT_EQ(scene.rfind((prefix_ / "share" / "yardstick" / "scenes").string(), 0), 0u) << scene;
}

}  // namespace
}  // namespace yardstick
