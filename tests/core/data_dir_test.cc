// DataDir (core/data_dir.h): $YARDSTICK_DATA_DIR first; a folder without scenes/ is refused
// naming where it looked.
#include "core/data_dir.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <optional>
#include <string>

#include "core/error.h"

namespace fs = std::filesystem;

namespace yardstick {
namespace {

// Sets YARDSTICK_DATA_DIR for one test and restores what the process had (ctest sets it).
class DataDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (const char* old = std::getenv("YARDSTICK_DATA_DIR")) saved_ = old;
    root_ = fs::temp_directory_path() / ("yardstick_data_dir_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override {
    if (saved_) {
      setenv("YARDSTICK_DATA_DIR", saved_->c_str(), 1);
    } else {
      unsetenv("YARDSTICK_DATA_DIR");
    }
    fs::remove_all(root_);
  }
  std::optional<std::string> saved_;
  fs::path root_;
};

TEST_F(DataDirTest, HonoursTheEnvironmentVariable) {
  const fs::path data = root_ / "share" / "yardstick";
  fs::create_directories(data / "scenes");
  setenv("YARDSTICK_DATA_DIR", (root_ / "share" / "." / "yardstick").c_str(), 1);
  EXPECT_EQ(DataDir(), data);  // lexically normal
}

TEST_F(DataDirTest, AFolderWithoutScenesIsAnInputErrorNamingIt) {
  const fs::path data = root_ / "no_scenes";
  fs::create_directories(data / "models");
  setenv("YARDSTICK_DATA_DIR", data.c_str(), 1);
  try {
    DataDir();
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(data.string()), std::string::npos) << message;
    EXPECT_NE(message.find("YARDSTICK_DATA_DIR"), std::string::npos) << message;
  }
}

TEST_F(DataDirTest, WithoutTheVariableItLooksBesideTheExecutable) {
  unsetenv("YARDSTICK_DATA_DIR");
  const fs::path exe_dir = fs::read_symlink("/proc/self/exe").parent_path();
  std::error_code ec;
  const bool beside = fs::is_directory(exe_dir / "share" / "yardstick" / "scenes", ec) ||
                      fs::is_directory(exe_dir.parent_path() / "share" / "yardstick" / "scenes", ec);
  if (beside) {
    EXPECT_TRUE(fs::is_directory(DataDir() / "scenes"));
    return;
  }
  try {
    DataDir();
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find((exe_dir / "share" / "yardstick").string()), std::string::npos) << message;
    EXPECT_NE(message.find((exe_dir.parent_path() / "share" / "yardstick").string()), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace yardstick
