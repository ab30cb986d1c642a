#include "generator/placement.h"

#include <gtest/gtest.h>

#include "core/rng.h"
#include "generator/generator_options.h"

namespace yardstick {
namespace {

Quad Square(double x, double y, double side) {
  return {cv::Point2d(x, y), cv::Point2d(x + side, y), cv::Point2d(x + side, y + side), cv::Point2d(x, y + side)};
}

TEST(PlacementTest, ConvexClockwiseRejectsMirroredAndConcave) {
  const Quad square = Square(0, 0, 10);
  EXPECT_TRUE(IsConvexClockwise(square));
  const Quad mirrored = {square[1], square[0], square[3], square[2]};
  EXPECT_FALSE(IsConvexClockwise(mirrored));
  Quad concave = square;
  concave[2] = cv::Point2d(2, 2);
  EXPECT_FALSE(IsConvexClockwise(concave));
}

TEST(PlacementTest, OverlapAndArea) {
  EXPECT_TRUE(QuadsOverlap(Square(0, 0, 10), Square(5, 5, 10)));
  EXPECT_FALSE(QuadsOverlap(Square(0, 0, 10), Square(20, 0, 10)));
  EXPECT_DOUBLE_EQ(PolygonArea(Square(3, 4, 10)), 100.0);
}

TEST(PlacementTest, LayoutsRespectCountsBoundsOrientationAndNeverOverlap) {
  GeneratorOptions options;
  for (uint64_t seed = 0; seed < 300; ++seed) {
    Rng rng = MakeItemRng(seed, "layout", 0);
    const std::vector<CodePlacement> layout = SampleLayout(rng, options);
    ASSERT_GE(static_cast<int>(layout.size()), options.codes_min);
    ASSERT_LE(static_cast<int>(layout.size()), options.codes_max);
    for (size_t i = 0; i < layout.size(); ++i) {
      const CodePlacement& a = layout[i];
      EXPECT_TRUE(IsConvexClockwise(a.symbol_corners));
      EXPECT_TRUE(IsConvexClockwise(a.outer_corners));
      for (const auto& p : a.outer_corners) {
        EXPECT_GE(p.x, 0.0);
        EXPECT_GE(p.y, 0.0);
        EXPECT_LE(p.x, options.image_size - 1.0);
        EXPECT_LE(p.y, options.image_size - 1.0);
      }
      // The homography maps sheet corners onto the symbol corners.
      EXPECT_LT(cv::norm(ApplyHomography(a.image_from_sheet, {29, 29}) - a.symbol_corners[2]), 1e-3);
      EXPECT_GE(a.side_px, options.min_side_px);
      for (size_t j = i + 1; j < layout.size(); ++j) {
        EXPECT_FALSE(QuadsOverlap(a.outer_corners, layout[j].outer_corners)) << "seed " << seed;
      }
    }
  }
}

}  // namespace
}  // namespace yardstick
