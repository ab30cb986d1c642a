// Where the coarse-to-fine segmenter looks: blob boxes of a reduced probability map, mapped to
// the frame, grown by the margin, clipped, merged until disjoint, in a fixed order.
#include <gtest/gtest.h>

#include <algorithm>

#include <opencv2/core.hpp>

#include "detector/coarse_regions.h"

namespace yardstick {
namespace {

TEST(CoarseRegionsTest, ABlobMapsToItsFrameBoxGrownByTheMargin) {
  cv::Mat probability(100, 100, CV_32F, cv::Scalar(0));
  probability(cv::Rect(10, 20, 5, 4)).setTo(0.9);
  const auto regions = CoarseRegions(probability, 0.25, cv::Size(400, 400), {.threshold = 0.3, .margin_px = 8});
  ASSERT_EQ(regions.size(), 1u);
  // Coarse x in [10, 15) covers frame x in [40, 60); y [20, 24) -> [80, 96); 8 px on each side.
  EXPECT_EQ(regions[0], cv::Rect(32, 72, 36, 32));
}

TEST(CoarseRegionsTest, BelowThresholdAndSpeckleAreIgnoredAndBoxesAreClipped) {
  cv::Mat probability(50, 80, CV_32F, cv::Scalar(0));
  probability(cv::Rect(0, 0, 6, 6)).setTo(0.8);    // at the corner: clipped to the frame
  probability(cv::Rect(30, 30, 6, 6)).setTo(0.2);  // under the threshold
  probability.at<float>(45, 70) = 0.9;             // one pixel: speckle
  const auto regions =
      CoarseRegions(probability, 0.5, cv::Size(160, 100), {.threshold = 0.3, .margin_px = 10, .min_blob_px = 4});
  ASSERT_EQ(regions.size(), 1u);
  EXPECT_EQ(regions[0], cv::Rect(0, 0, 22, 22));
}

TEST(CoarseRegionsTest, OverlappingAndTouchingBoxesMergeToDisjointOnes) {
  const std::vector<cv::Rect> boxes = {cv::Rect(0, 0, 10, 10), cv::Rect(10, 0, 10, 10),     // touching
                                       cv::Rect(50, 50, 10, 10), cv::Rect(55, 55, 10, 10),  // overlapping
                                       cv::Rect(100, 0, 5, 5)};
  const auto merged = MergeOverlapping(boxes);
  ASSERT_EQ(merged.size(), 3u);
  EXPECT_EQ(merged[0], cv::Rect(0, 0, 20, 10));
  EXPECT_EQ(merged[1], cv::Rect(100, 0, 5, 5));
  EXPECT_EQ(merged[2], cv::Rect(50, 50, 15, 15));
  for (size_t i = 0; i < merged.size(); ++i)
    for (size_t j = i + 1; j < merged.size(); ++j) EXPECT_TRUE((merged[i] & merged[j]).empty());
}

TEST(CoarseRegionsTest, MergingIsAFixedPointWhateverTheOrder) {
  // A chain: A touches B only after B has grown by C.
  std::vector<cv::Rect> boxes = {cv::Rect(0, 0, 10, 10), cv::Rect(40, 0, 10, 10), cv::Rect(8, 0, 34, 4),
                                 cv::Rect(200, 200, 3, 3)};
  const auto expected = MergeOverlapping(boxes);
  ASSERT_EQ(expected.size(), 2u);
  EXPECT_EQ(expected[0], cv::Rect(0, 0, 50, 10));
  std::sort(boxes.begin(), boxes.end(), [](const cv::Rect& a, const cv::Rect& b) { return a.x > b.x; });
  do {
    EXPECT_EQ(MergeOverlapping(boxes), expected);
  } while (std::next_permutation(boxes.begin(), boxes.end(),
                                 [](const cv::Rect& a, const cv::Rect& b) { return a.x > b.x; }));
}

TEST(CoarseRegionsTest, ASpeckledMapOfThousandsOfBlobsMergesToTheirBoundingBoxes) {
  // A checkerboard of 2 x 2 blobs 1 px apart: 2,500 blobs whose boxes (margin 1) all touch.
  cv::Mat probability(150, 150, CV_32F, cv::Scalar(0));
  for (int y = 0; y < 150; y += 3)
    for (int x = 0; x < 150; x += 3) probability(cv::Rect(x, y, 2, 2)).setTo(0.9);
  const auto regions = CoarseRegions(probability, 1.0, cv::Size(150, 150), {.margin_px = 1, .min_blob_px = 4});
  ASSERT_EQ(regions.size(), 1u);
  EXPECT_EQ(regions[0], cv::Rect(0, 0, 150, 150));
}

TEST(CoarseRegionsTest, CropsGrowToTheNetsMultipleInsideTheFrame) {
  // Full resolution: 50 x 70 -> 64 x 96, about the region's centre.
  EXPECT_EQ(CropWithContext(cv::Rect(100, 100, 50, 70), cv::Size(640, 480), 32, 1.0), cv::Rect(93, 87, 64, 96));
  // At half resolution the crop's sides are multiples of 32 once halved: 50 x 70 -> 64 x 128.
  EXPECT_EQ(CropWithContext(cv::Rect(100, 100, 50, 70), cv::Size(640, 480), 32, 0.5), cv::Rect(93, 71, 64, 128));
  // At an edge it shifts inward; a frame narrower than the multiple bounds it.
  EXPECT_EQ(CropWithContext(cv::Rect(0, 470, 10, 10), cv::Size(640, 480), 32, 1.0), cv::Rect(0, 448, 32, 32));
  EXPECT_EQ(CropWithContext(cv::Rect(2, 2, 10, 10), cv::Size(20, 20), 32, 1.0), cv::Rect(0, 0, 20, 20));
  // Already a multiple: unchanged.
  EXPECT_EQ(CropWithContext(cv::Rect(5, 6, 64, 32), cv::Size(640, 480), 32, 1.0), cv::Rect(5, 6, 64, 32));
}

}  // namespace
}  // namespace yardstick
