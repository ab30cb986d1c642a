#include "core/qr_rectify.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "core/qr_decode.h"
#include "core/qr_raster.h"
#include "core/qr_symbol.h"

namespace yardstick {
namespace {

TEST(QrRectifyTest, WarpedCodeDecodesInEveryOrientation) {
  const std::string payload = "YS1:I:ROTATION TEST";
  const cv::Mat raster = RasterizeQrSymbol(EncodeQrSymbol(payload), 8, 4);
  for (int quarter = 0; quarter < 4; ++quarter) {
    // Warp the symbol into a perspective view rotated by quarter * 90 degrees.
    std::vector<cv::Point2f> src = {{31.5f, 31.5f}, {263.5f, 31.5f}, {263.5f, 263.5f}, {31.5f, 263.5f}};
    std::vector<cv::Point2f> dst = {{120, 100}, {300, 130}, {280, 290}, {110, 270}};
    std::rotate(dst.begin(), dst.begin() + quarter, dst.end());
    const cv::Mat h = cv::getPerspectiveTransform(src, dst);
    cv::Mat view;
    cv::warpPerspective(raster, view, h, cv::Size(420, 400), cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(255));
    std::array<Eigen::Vector2d, 4> corners;
    // Symbol corners of the raster are at pixel -0.5 + 32 and 264 (quiet zone 4 modules x 8 px).
    const std::vector<cv::Point2f> sym = {{31.5f, 31.5f}, {263.5f, 31.5f}, {263.5f, 263.5f}, {31.5f, 263.5f}};
    std::vector<cv::Point2f> projected;
    cv::perspectiveTransform(sym, projected, h);
    for (int i = 0; i < 4; ++i) corners[i] = Eigen::Vector2d(projected[i].x, projected[i].y);
    const std::vector<DecodedQr> decoded = DecodeQrCodes(RectifySymbol(view, corners));
    ASSERT_EQ(decoded.size(), 1u) << "quarter " << quarter;
    EXPECT_EQ(decoded[0].text, payload);
    EXPECT_EQ(decoded[0].modules, 29);
  }
}

}  // namespace
}  // namespace yardstick
