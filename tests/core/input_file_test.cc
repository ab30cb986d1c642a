// Inputs that could exhaust memory or block: devices, FIFOs and files over a kind's cap are
// refused by name before anything is read (core/input_file.h), by every reader that uses it.
#include "core/input_file.h"

#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <fstream>
#include <functional>

#include "core/camera.h"
#include "core/error.h"
#include "core/json_io.h"
#include "core/yaml_reader.h"
#include "tests/support/input_error_message.h"

namespace fs = std::filesystem;

namespace yardstick {
namespace {

class InputFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("yardstick_input_file_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    fifo_ = dir_ / "fifo";
    ASSERT_EQ(::mkfifo(fifo_.c_str(), 0600), 0);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path Write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name, std::ios::binary) << text;
    return dir_ / name;
  }

  fs::path dir_;
  fs::path fifo_;
};

TEST_F(InputFileTest, RefusesDevicesFifosFoldersAndMissingFilesByName) {
  EXPECT_NE(InputErrorMessage([] {
              CheckInputFile("/dev/zero", InputKind::kJson);
            }).find("'/dev/zero' is a character device"),
            std::string::npos);
  // Never opened: a FIFO with no writer would block open() forever.
  const std::string fifo = InputErrorMessage([&] { ReadInputFile(fifo_, InputKind::kYaml); });
  EXPECT_NE(fifo.find("'" + fifo_.string() + "' is a FIFO, not a regular file"), std::string::npos) << fifo;
  EXPECT_NE(InputErrorMessage([&] { CheckInputFile(dir_, InputKind::kJson); }).find("is a folder"), std::string::npos);
  EXPECT_NE(InputErrorMessage([&] { CheckInputFile(dir_ / "none.json", InputKind::kJson); }).find("does not exist"),
            std::string::npos);
}

TEST_F(InputFileTest, RefusesAFileOverTheCapNamingSizeAndCap) {
  const fs::path path = Write("big.json", std::string(1001, ' '));
  EXPECT_NO_THROW(CheckInputFile(path, 1001, "estimate file"));
  const std::string message = InputErrorMessage([&] { CheckInputFile(path, 1000, "estimate file"); });
  EXPECT_NE(message.find("estimate file '" + path.string() + "' is 1001 bytes, over the cap of 1000 bytes"),
            std::string::npos)
      << message;
}

TEST_F(InputFileTest, ReadsAFileWhole) {
  std::string text;
  for (int i = 0; i < 100000; ++i) text += static_cast<char>(i % 251);
  EXPECT_EQ(ReadInputFile(Write("bytes.bin", text), InputKind::kJson), text);
  EXPECT_EQ(ReadInputFile(Write("empty.yaml", ""), InputKind::kYaml), "");
}

TEST_F(InputFileTest, CapsAdmitWhatTheProjectWrites) {
  EXPECT_EQ(MaxInputBytes(InputKind::kYaml), 16 * kMiB);
  EXPECT_EQ(MaxInputBytes(InputKind::kCameraYaml), 1 * kMiB);
  EXPECT_EQ(MaxInputBytes(InputKind::kJson), 64 * kMiB);
  // 5,000 frames of 50 codes with pattern points (4.7 KB a code) are 1.2 GB.
  EXPECT_GT(MaxInputBytes(InputKind::kJsonLines), uint64_t{5000} * 50 * 4700 * 3);
}

TEST_F(InputFileTest, JsonYamlAndCameraReadersRefuseDevicesAndFifos) {
  for (const fs::path& bad : {fs::path("/dev/zero"), fifo_}) {
    EXPECT_NE(InputErrorMessage([&] { ReadJsonFile(bad); }).find(bad.string()), std::string::npos);
    EXPECT_NE(InputErrorMessage([&] { LoadYamlFile(bad); }).find("not a regular file"), std::string::npos);
    EXPECT_NE(InputErrorMessage([&] { ReadCameraYaml(bad); }).find("camera file '" + bad.string() + "' is a"),
              std::string::npos);
  }
}

TEST_F(InputFileTest, CameraFileOverItsCapIsRefused) {
  const fs::path path = Write("camera.yaml", "%YAML:1.0\n---\n" + std::string(kMaxCameraYamlBytes, '#'));
  EXPECT_NE(InputErrorMessage([&] { ReadCameraYaml(path); }).find("over the cap of 1048576 bytes"), std::string::npos);
}

}  // namespace
}  // namespace yardstick
