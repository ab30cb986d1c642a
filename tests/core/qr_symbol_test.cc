#include "core/qr_symbol.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "core/marker_geometry.h"
#include "core/qr_decode.h"
#include "core/qr_raster.h"
#include "core/qr_rectify.h"

namespace yardstick {
namespace {

// Finder pattern: dark 7x7 ring, light 5x5 ring, dark 3x3 centre.
void ExpectFinderAt(const QrSymbol& s, int col, int row) {
  for (int r = 0; r < 7; ++r) {
    for (int c = 0; c < 7; ++c) {
      const int ring = std::max(std::abs(r - 3), std::abs(c - 3));
      EXPECT_EQ(s.IsDark(col + c, row + r), ring != 2)
          << "finder at (" << col << "," << row << ") module " << c << "," << r;
    }
  }
}

TEST(QrSymbolTest, Version3LevelHLayout) {
  const QrSymbol s = EncodeQrSymbol("YS1:G:0:+0:+0:+0:0:200");
  ASSERT_EQ(s.modules, 29);
  ExpectFinderAt(s, 0, 0);
  ExpectFinderAt(s, 22, 0);
  ExpectFinderAt(s, 0, 22);
  // Alignment pattern centred on module (22, 22): dark centre, light ring, dark ring.
  for (int r = -2; r <= 2; ++r) {
    for (int c = -2; c <= 2; ++c) {
      const int ring = std::max(std::abs(r), std::abs(c));
      EXPECT_EQ(s.IsDark(22 + c, 22 + r), ring != 1);
    }
  }
  // Timing patterns alternate along row 6 and column 6.
  for (int i = 8; i <= 20; ++i) {
    EXPECT_EQ(s.IsDark(i, 6), i % 2 == 0);
    EXPECT_EQ(s.IsDark(6, i), i % 2 == 0);
  }
}

TEST(QrSymbolTest, RefusesPayloadsBeyondVersion3H) {
  EXPECT_NO_THROW(EncodeQrSymbol(std::string(35, 'A')));
  EXPECT_THROW(EncodeQrSymbol(std::string(36, 'A')), InputError);
  EXPECT_NO_THROW(EncodeQrSymbol(std::string(24, 'a')));  // byte mode holds 24 at 3-H
  EXPECT_THROW(EncodeQrSymbol(std::string(25, 'a')), InputError);
  EXPECT_THROW(EncodeQrSymbol(""), InputError);
}

TEST(MarkerGeometryTest, FrameConventions) {
  const double side = 0.2, s = side / 29;
  EXPECT_TRUE(ModuleCentreInMarker(side, 14, 14).isZero(1e-15));
  EXPECT_TRUE(ModuleCentreInMarker(side, 0, 0).isApprox(Eigen::Vector3d(-14 * s, 14 * s, 0)));
  const auto quad = QuadCornersInMarker(side);
  EXPECT_TRUE(quad[0].isApprox(Eigen::Vector3d(-0.1, 0.1, 0)));   // top-left
  EXPECT_TRUE(quad[1].isApprox(Eigen::Vector3d(0.1, 0.1, 0)));    // top-right
  EXPECT_TRUE(quad[2].isApprox(Eigen::Vector3d(0.1, -0.1, 0)));   // bottom-right
  EXPECT_TRUE(quad[3].isApprox(Eigen::Vector3d(-0.1, -0.1, 0)));  // bottom-left
  const auto zone = DataZoneInMarker(side);
  EXPECT_TRUE(zone[0].isApprox(ModuleCentreInMarker(side, 3, 3)));
  EXPECT_TRUE(zone[1].isApprox(ModuleCentreInMarker(side, 25, 3)));
  EXPECT_TRUE(zone[2].isApprox(ModuleCentreInMarker(side, 3, 25)));
  EXPECT_TRUE(zone[3].isApprox(ModuleCentreInMarker(side, 22, 22)));
}

// The geometry's sheet coordinates agree with the raster: data-zone points sit on the dark
// centres of finders and alignment pattern, and a point just outside the symbol is quiet zone.
TEST(MarkerGeometryTest, SheetPointsMatchRasterModules) {
  const QrSymbol s = EncodeQrSymbol("YS1:I:GEOMETRY");
  constexpr int kPpm = 10, kQuiet = 4;
  const cv::Mat raster = RasterizeQrSymbol(s, kPpm, kQuiet);
  const auto pixel = [&](double u, double v) {
    return raster.at<uint8_t>(static_cast<int>(std::lround((v + kQuiet) * kPpm - 0.5)),
                              static_cast<int>(std::lround((u + kQuiet) * kPpm - 0.5)));
  };
  for (const Eigen::Vector2d& p : DataZoneInSheet()) EXPECT_EQ(pixel(p.x(), p.y()), 0);
  // One module towards the pattern's light ring.
  EXPECT_EQ(pixel(3.5 + 2, 3.5), 255);
  EXPECT_EQ(pixel(22.5 + 1, 22.5), 255);
  EXPECT_EQ(pixel(-0.5, -0.5), 255);
  EXPECT_EQ(pixel(0.5, 0.5), 0);  // the finder's outer ring starts at the corner
}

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

TEST(QrDecodeTest, RectifiedWarpedCodeDecodesInEveryOrientation) {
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
