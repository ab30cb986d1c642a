#include "core/qr_decode.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/marker_geometry.h"
#include "core/qr_raster.h"
#include "core/qr_symbol.h"

namespace yardstick {
namespace {

TEST(QrDecodeTest, DecodesRasterWithLevelModulesAndCorners) {
  const std::string payload = "YS1:G:0:+0:+0:+0:0:200";
  constexpr int kPpm = 6, kQuiet = 4;
  const cv::Mat raster = RasterizeQrSymbol(EncodeQrSymbol(payload), kPpm, kQuiet);
  const std::vector<DecodedQr> decoded = DecodeQrCodes(raster);
  ASSERT_EQ(decoded.size(), 1u);
  EXPECT_EQ(decoded[0].text, payload);
  EXPECT_EQ(decoded[0].ec_level, "H");
  EXPECT_EQ(decoded[0].modules, 29);
  const auto sheet = QuadCornersInSheet();
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector2d expected = (sheet[i] + Eigen::Vector2d(kQuiet, kQuiet)) * kPpm - Eigen::Vector2d(0.5, 0.5);
    EXPECT_LT((decoded[0].corners[i] - expected).norm(), 1.5 * kPpm) << "corner " << i;
  }
}

}  // namespace
}  // namespace yardstick
