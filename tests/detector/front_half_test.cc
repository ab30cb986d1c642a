// The front half (detector/front_half.h) with the classical segmenter on synthetic frames:
// keypoints, data zone, centre and pattern points against the warp that made the frame.
#include "detector/front_half.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include <opencv2/imgproc.hpp>

#include "core/marker_geometry.h"
#include "core/qr_raster.h"
#include "core/qr_symbol.h"
#include "detector/classical_segmenter.h"

namespace yardstick {
namespace {

// A frame with one code warped by a known homography; the truth is that homography applied
// to the sheet points, computed independently of the detector.
struct SyntheticView {
  Frame frame;
  cv::Matx33d image_from_sheet;
};

SyntheticView MakeView(const std::string& payload, std::vector<cv::Point2f> symbol_corners, int ppm = 10) {
  const cv::Mat raster = RasterizeQrSymbol(EncodeQrSymbol(payload), ppm, 4);
  // Sheet (u, v) is raster pixel (u + 4) * ppm - 0.5.
  const cv::Matx33d raster_from_sheet(ppm, 0, 4 * ppm - 0.5, 0, ppm, 4 * ppm - 0.5, 0, 0, 1);
  const std::vector<cv::Point2f> sheet = {{0, 0}, {29, 0}, {29, 29}, {0, 29}};
  const cv::Matx33d image_from_sheet = cv::getPerspectiveTransform(sheet, symbol_corners);
  cv::Mat background(720, 960, CV_8UC1, cv::Scalar(120));
  cv::Mat warped;
  cv::warpPerspective(raster, warped, image_from_sheet * raster_from_sheet.inv(), background.size(), cv::INTER_AREA,
                      cv::BORDER_CONSTANT, cv::Scalar(120));
  cv::Mat image;
  cv::cvtColor(warped, image, cv::COLOR_GRAY2BGR);
  SyntheticView view;
  view.frame.image = image;
  view.image_from_sheet = image_from_sheet;
  return view;
}

cv::Point2d Apply(const cv::Matx33d& h, double u, double v) {
  const cv::Vec3d q = h * cv::Vec3d(u, v, 1);
  return {q[0] / q[2], q[1] / q[2]};
}

TEST(FrontHalfTest, KeypointOrderAndAccuracyInEveryOrientation) {
  const std::string payload = "YS1:G:0:+0:+0:+0:0:200";
  const ClassicalSegmenter segmenter;
  for (int quarter = 0; quarter < 4; ++quarter) {
    std::vector<cv::Point2f> corners = {{300, 200}, {620, 240}, {600, 540}, {280, 520}};
    std::rotate(corners.begin(), corners.begin() + quarter, corners.end());
    const SyntheticView view = MakeView(payload, corners);
    const FrameDetections detections = DetectCodes(view.frame, segmenter);
    ASSERT_EQ(detections.codes.size(), 1u) << "quarter " << quarter;
    const CodeDetection& code = detections.codes[0];
    EXPECT_EQ(code.payload, payload);
    const auto quad_sheet = QuadCornersInSheet();
    for (int i = 0; i < 4; ++i) {
      // The contour quad's vertices are boundary pixels of the mask (integers), as approxPolyDP
      // fits them in the paper: within a pixel or two of the true corner.
      EXPECT_LT(cv::norm(cv::Point2d(code.quad[i].x(), code.quad[i].y()) -
                         Apply(view.image_from_sheet, quad_sheet[i].x(), quad_sheet[i].y())),
                2.5)
          << "quarter " << quarter << " corner " << i;
    }
    const auto zone_sheet = DataZoneInSheet();
    for (int i = 0; i < 4; ++i) {
      EXPECT_LT(cv::norm(cv::Point2d(code.datazone[i].x(), code.datazone[i].y()) -
                         Apply(view.image_from_sheet, zone_sheet[i].x(), zone_sheet[i].y())),
                0.25)
          << "quarter " << quarter << " data-zone point " << i;
    }
    EXPECT_LT(cv::norm(cv::Point2d(code.centre.x(), code.centre.y()) - Apply(view.image_from_sheet, 14.5, 14.5)), 0.25);
    // Pattern points carry the symbol's own module coordinates whatever the orientation in the
    // image: module (c, r) is sheet (c + 0.5, r + 0.5).
    EXPECT_GE(code.pattern_points.size(), 60u) << "quarter " << quarter;
    for (const PatternPoint& p : code.pattern_points) {
      EXPECT_LT(cv::norm(cv::Point2d(p.pixel.x(), p.pixel.y()) -
                         Apply(view.image_from_sheet, p.module.x() + 0.5, p.module.y() + 0.5)),
                0.3)
          << "quarter " << quarter << " module " << p.module.transpose();
    }
  }
}

TEST(FrontHalfTest, FindsSeveralSmallCodesAndIgnoresClutter) {
  cv::Mat image(900, 1200, CV_8UC1, cv::Scalar(140));
  // Clutter: a checkerboard and text.
  for (int r = 0; r < 8; ++r) {
    for (int c = 0; c < 8; ++c) {
      if ((r + c) % 2) cv::rectangle(image, cv::Rect(900 + 20 * c, 600 + 20 * r, 20, 20), cv::Scalar(20), cv::FILLED);
    }
  }
  cv::putText(image, "SKU 1234 LOT 77", cv::Point(40, 860), cv::FONT_HERSHEY_SIMPLEX, 1.5, cv::Scalar(10), 3);
  std::vector<std::string> payloads;
  for (int i = 0; i < 12; ++i) {
    payloads.push_back("YS1:I:BOX" + std::to_string(i));
    const cv::Mat raster = RasterizeQrSymbol(EncodeQrSymbol(payloads.back()), 3, 4);  // 3 px per module
    const int x = 30 + (i % 6) * 140, y = 30 + (i / 6) * 200;
    raster.copyTo(image(cv::Rect(x, y, raster.cols, raster.rows)));
  }
  Frame frame;
  cv::cvtColor(image, frame.image, cv::COLOR_GRAY2BGR);
  const FrameDetections detections = DetectCodes(frame, ClassicalSegmenter());
  std::set<std::string> found;
  for (const CodeDetection& c : detections.codes) found.insert(c.payload);
  EXPECT_EQ(found.size(), payloads.size());
  for (const std::string& p : payloads) EXPECT_TRUE(found.count(p)) << p;
}

// A light-on-dark code (a negative print, a screen) is found (here the classical search already
// reads this clean one; real photos need the negative's search: realdata_test's qr-inv-*), with
// keypoints as accurate as the same code printed normally; the frame is untouched.
TEST(FrontHalfTest, ALightOnDarkCodeIsFoundInTheNegative) {
  const std::string payload = "YS1:I:NEGATIVE-1";
  const ClassicalSegmenter segmenter;
  const std::vector<cv::Point2f> corners = {{300, 200}, {620, 240}, {600, 540}, {280, 520}};
  const SyntheticView view = MakeView(payload, corners);
  const FrameDetections normal = DetectCodes(view.frame, segmenter);
  ASSERT_EQ(normal.codes.size(), 1u);
  Frame negative = view.frame;
  negative.image = 255 - view.frame.image;
  const cv::Mat before = negative.image.clone();
  const FrameDetections found = DetectCodes(negative, segmenter);
  EXPECT_EQ(cv::norm(before, negative.image, cv::NORM_INF), 0.0);
  ASSERT_EQ(found.codes.size(), 1u);
  EXPECT_EQ(found.codes[0].payload, payload);
  for (int i = 0; i < 4; ++i) {
    EXPECT_LT((found.codes[0].datazone[i] - normal.codes[0].datazone[i]).norm(), 0.1) << i;
    EXPECT_LT((found.codes[0].quad[i] - normal.codes[0].quad[i]).norm(), 2.0) << i;
  }
  EXPECT_FALSE(found.codes[0].mirrored);
  // A frame with no code at all stays empty after both searches.
  Frame blank = view.frame;
  blank.image = cv::Mat(view.frame.image.size(), CV_8UC3, cv::Scalar(120, 120, 120));
  EXPECT_TRUE(DetectCodes(blank, segmenter).codes.empty());
}

// A code seen in a mirror (the frame flipped left-right) is read, flagged mirrored, without
// pattern points; the same code upright is not flagged.
TEST(FrontHalfTest, AMirroredCodeIsReadAndFlagged) {
  const std::string payload = "YS1:I:MIRROR-7";
  const ClassicalSegmenter segmenter;
  const SyntheticView view = MakeView(payload, {{300, 200}, {620, 240}, {600, 540}, {280, 520}});
  const FrameDetections upright = DetectCodes(view.frame, segmenter);
  ASSERT_EQ(upright.codes.size(), 1u);
  EXPECT_FALSE(upright.codes[0].mirrored);
  EXPECT_FALSE(upright.codes[0].pattern_points.empty());
  Frame flipped = view.frame;
  cv::flip(view.frame.image, flipped.image, 1);
  const FrameDetections mirrored = DetectCodes(flipped, segmenter);
  ASSERT_EQ(mirrored.codes.size(), 1u);
  EXPECT_EQ(mirrored.codes[0].payload, payload);
  EXPECT_TRUE(mirrored.codes[0].mirrored);
  EXPECT_TRUE(mirrored.codes[0].pattern_points.empty());
}

}  // namespace
}  // namespace yardstick
