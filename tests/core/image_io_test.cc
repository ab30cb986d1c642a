#include "core/image_io.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "core/rng.h"

namespace yardstick {
namespace {

cv::Mat RandomImage(int type, uint64_t seed) {
  cv::Mat image(37, 53, type);
  cv::RNG rng(seed);
  rng.fill(image, cv::RNG::UNIFORM, 0, type == CV_16UC1 ? 65536 : 256);
  return image;
}

// Our libdeflate PNG writer must produce files any PNG reader decodes bit-exactly.
TEST(ImageIoTest, PngRoundTripsThroughLibpng) {
  for (const int type : {CV_8UC1, CV_8UC3, CV_8UC4, CV_16UC1}) {
    const cv::Mat image = RandomImage(type, 5 + type);
    const std::vector<uint8_t> png = EncodePng(image);
    const cv::Mat decoded = cv::imdecode(png, cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(decoded.empty()) << "type " << type;
    ASSERT_EQ(decoded.type(), type);
    EXPECT_EQ(cv::norm(decoded, image, cv::NORM_INF), 0.0) << "type " << type;
  }
}

TEST(ImageIoTest, PngIsDeterministicAndCompresses) {
  cv::Mat flat(200, 300, CV_8UC3, cv::Scalar(10, 200, 30));
  const std::vector<uint8_t> a = EncodePng(flat);
  EXPECT_EQ(a, EncodePng(flat));
  EXPECT_LT(a.size(), flat.total() * 3 / 20);
}

TEST(ImageIoTest, ImageFileNames) {
  EXPECT_TRUE(IsImageFileName("a/b.PNG"));
  EXPECT_TRUE(IsImageFileName("x.jpeg"));
  EXPECT_FALSE(IsImageFileName("notes.txt"));
}

}  // namespace
}  // namespace yardstick
