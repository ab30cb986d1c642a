#include "core/marker_geometry.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include <opencv2/core.hpp>

#include "core/qr_raster.h"
#include "core/qr_symbol.h"

namespace yardstick {
namespace {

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

// Every version's data zone lies on its raster: the three finder centres and the bottom-right
// alignment pattern's centre are dark with a light ring around (version 1's fourth point is
// the symbol's corner); the version-3 defaults are the 29-module case exactly.
TEST(MarkerGeometryTest, AnyVersionsDataZoneSitsOnItsPatterns) {
  EXPECT_EQ(DataZoneInSheet(), DataZoneInSheet(29));
  EXPECT_EQ(QuadCornersInMarker(0.2)[1], QuadCornersInMarker(0.2, 29)[1]);
  constexpr int kPpm = 10, kQuiet = 4;
  for (const int version : {1, 2, 4, 6, 7, 10, 25}) {
    SCOPED_TRACE(version);
    const QrSymbol symbol = EncodeQrSymbol("YS1:I:ANY", QrSpec{version, QrEcLevel::kL});
    const int n = QrModulesOfVersion(version);
    ASSERT_EQ(symbol.modules, n);
    const cv::Mat raster = RasterizeQrSymbol(symbol, kPpm, kQuiet);
    const auto pixel = [&](double u, double v) {
      return raster.at<uint8_t>(static_cast<int>(std::lround((v + kQuiet) * kPpm - 0.5)),
                                static_cast<int>(std::lround((u + kQuiet) * kPpm - 0.5)));
    };
    const auto zone = DataZoneInSheet(n);
    for (int i = 0; i < (version == 1 ? 3 : 4); ++i) {
      EXPECT_EQ(pixel(zone[i].x(), zone[i].y()), 0) << i;
      EXPECT_EQ(pixel(zone[i].x() + (i < 3 ? 2 : 1), zone[i].y()), 255) << i;  // the light ring
    }
    if (version == 1) EXPECT_EQ(zone[3], Eigen::Vector2d(n, n));
    // The marker frame: the symbol spans side_m whatever its modules, centred on the origin.
    const auto quad = QuadCornersInMarker(0.3, n);
    EXPECT_TRUE(quad[0].isApprox(Eigen::Vector3d(-0.15, 0.15, 0)));
    EXPECT_TRUE(quad[2].isApprox(Eigen::Vector3d(0.15, -0.15, 0)));
    EXPECT_TRUE(ModuleCentreInMarker(0.3, (n - 1) / 2.0, (n - 1) / 2.0, n).isZero(1e-15));
    EXPECT_TRUE(DataZoneInMarker(0.3, n)[1].isApprox(ModuleCentreInMarker(0.3, n - 4, 3, n)));
  }
}

}  // namespace
}  // namespace yardstick
