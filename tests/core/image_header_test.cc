// Frames and masks whose header lies: a PNG claiming 100000 x 100000 pixels is refused before
// a decoder allocates 30 GB (OpenCV asserted, exit 3); a frame that is a link loop is named.
#include <gtest/gtest.h>

#include <unistd.h>

#include <opencv2/core.hpp>

#include <fstream>
#include <functional>

#include "core/error.h"
#include "core/image_io.h"
#include "core/image_list.h"
#include "tests/support/input_error_message.h"

namespace fs = std::filesystem;

namespace yardstick {
namespace {

// A real PNG of `width` x `height` grey pixels with its IHDR's size overwritten (and the CRC
// left stale: the size check must come before any decoder looks at it).
std::string ForgedPng(uint32_t claimed_width, uint32_t claimed_height) {
  const std::vector<uint8_t> real = EncodePng(cv::Mat(4, 4, CV_8UC1, cv::Scalar(7)));
  std::string bytes(real.begin(), real.end());
  for (int i = 0; i < 4; ++i) {
    bytes[16 + i] = static_cast<char>(claimed_width >> (24 - 8 * i));
    bytes[20 + i] = static_cast<char>(claimed_height >> (24 - 8 * i));
  }
  return bytes;
}

class ImageHeaderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("yardstick_image_header_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path Write(const std::string& name, const std::string& bytes) {
    std::ofstream(dir_ / name, std::ios::binary) << bytes;
    return dir_ / name;
  }
  fs::path dir_;
};

TEST_F(ImageHeaderTest, APngClaimingTenGigapixelsIsRefusedBeforeDecoding) {
  const fs::path path = Write("000000.png", ForgedPng(100000, 100000));
  const std::string message = InputErrorMessage([&] { CheckImageFile(path); });
  EXPECT_NE(message.find("image '" + path.string() + "' claims 100000 x 100000 pixels"), std::string::npos) << message;
  EXPECT_NE(InputErrorMessage([&] { ReadImageBgr8(path); }).find("claims 100000 x 100000"), std::string::npos);
}

TEST_F(ImageHeaderTest, TheLargestCameraStillPasses) {
  EXPECT_NO_THROW(CheckImageFile(Write("max.png", ForgedPng(16384, 16384))));
  EXPECT_NE(InputErrorMessage([&] { CheckImageFile(Write("over.png", ForgedPng(16385, 16384))); }).find("claims"),
            std::string::npos);
  const fs::path real = Write("real.png", ForgedPng(4, 4));
  EXPECT_NO_THROW(CheckImageFile(real));
  EXPECT_EQ(ReadImageBgr8(real).cols, 4);
}

TEST_F(ImageHeaderTest, DevicesAreNotImages) {
  EXPECT_NE(InputErrorMessage([] { CheckImageFile("/dev/zero"); }).find("character device"), std::string::npos);
}

TEST_F(ImageHeaderTest, AFrameThatIsALinkLoopIsNamedNotSkipped) {
  Write("000000.png", ForgedPng(4, 4));
  fs::create_symlink("000001.png", dir_ / "000001.png");
  const std::string message = InputErrorMessage([&] { ListImageFiles(dir_); });
  EXPECT_NE(message.find("folder '" + dir_.string() + "': '000001.png' is a symbolic link loop"), std::string::npos)
      << message;
  fs::remove(dir_ / "000001.png");
  fs::create_symlink("elsewhere", dir_ / "loop_a");  // not named like an image: ignored
  EXPECT_EQ(ListImageFiles(dir_).size(), 1u);
}

}  // namespace
}  // namespace yardstick
