// The front half on symbols of other versions than the paper's 3 (issue 17): the classical
// segmenter assembles them, the reader decodes them, records their version and EC level, and
// puts the data-zone points where the warp that made the frame puts them.
#include <gtest/gtest.h>
#include <qrencode.h>

#include <cmath>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>

#include <opencv2/imgproc.hpp>

#include "detector/classical_segmenter.h"
#include "detector/front_half.h"
#include "detector/pattern_points.h"
#include "detector/symbol_layout.h"

namespace yardstick {
namespace {

struct Case {
  int version;
  QRecLevel level;
  const char* level_name;
};

// libqrencode's symbol, `ppm` pixels per module with a 4-module quiet zone; its width in modules.
cv::Mat Raster(const std::string& payload, const Case& c, int ppm, int* modules) {
  std::unique_ptr<QRcode, decltype(&QRcode_free)> code(
      QRcode_encodeString(payload.c_str(), c.version, c.level, QR_MODE_8, 1), &QRcode_free);
  if (!code) return {};
  *modules = code->width;
  const int side = code->width + 8;
  cv::Mat grid(side, side, CV_8UC1, cv::Scalar(255));
  for (int r = 0; r < code->width; ++r) {
    for (int k = 0; k < code->width; ++k) {
      if (code->data[r * code->width + k] & 1) grid.at<uint8_t>(r + 4, k + 4) = 0;
    }
  }
  cv::Mat raster;
  cv::resize(grid, raster, cv::Size(), ppm, ppm, cv::INTER_NEAREST);
  return raster;
}

cv::Point2d Apply(const cv::Matx33d& h, double u, double v) {
  const cv::Vec3d q = h * cv::Vec3d(u, v, 1);
  return {q[0] / q[2], q[1] / q[2]};
}

TEST(AnyVersionTest, DecodesVersionAndLevelWithDataZoneOnTheWarp) {
  const ClassicalSegmenter segmenter;
  for (const Case& c : {Case{1, QR_ECLEVEL_L, "L"}, Case{2, QR_ECLEVEL_M, "M"}, Case{4, QR_ECLEVEL_Q, "Q"},
                        Case{6, QR_ECLEVEL_H, "H"}, Case{7, QR_ECLEVEL_M, "M"}, Case{10, QR_ECLEVEL_L, "L"}}) {
    const std::string payload = "YS1:I:" + std::to_string(c.version) + ":" + c.level_name;
    const int ppm = 8;
    int n = 0;
    const cv::Mat raster = Raster(payload, c, ppm, &n);
    ASSERT_FALSE(raster.empty()) << "version " << c.version;
    ASSERT_EQ(n, 17 + 4 * c.version);
    // A mild perspective, the symbol about 6 px per module in a 1280 x 1024 frame.
    const double side = 6.0 * n;
    const std::vector<cv::Point2f> image = {{200.f, 150.f},
                                            {static_cast<float>(200 + side), 170.f},
                                            {static_cast<float>(210 + side), static_cast<float>(160 + side)},
                                            {190.f, static_cast<float>(140 + side)}};
    const std::vector<cv::Point2f> sheet = {{0.f, 0.f}, {float(n), 0.f}, {float(n), float(n)}, {0.f, float(n)}};
    const cv::Matx33d image_from_sheet = cv::getPerspectiveTransform(sheet, image);
    const cv::Matx33d raster_from_sheet(ppm, 0, 4 * ppm - 0.5, 0, ppm, 4 * ppm - 0.5, 0, 0, 1);
    cv::Mat warped;
    cv::warpPerspective(raster, warped, image_from_sheet * raster_from_sheet.inv(), cv::Size(1280, 1024),
                        cv::INTER_AREA, cv::BORDER_CONSTANT, cv::Scalar(255));
    Frame frame;
    cv::cvtColor(warped, frame.image, cv::COLOR_GRAY2BGR);
    const FrameDetections detections = DetectCodes(frame, segmenter);
    ASSERT_EQ(detections.codes.size(), 1u) << "version " << c.version;
    const CodeDetection& code = detections.codes[0];
    EXPECT_EQ(code.payload, payload);
    EXPECT_EQ(code.version, c.version);
    EXPECT_EQ(code.ec_level, c.level_name) << "version " << c.version;
    // Finder centres, then the bottom-right alignment centre (version 1: the symbol corner).
    const double fourth = c.version == 1 ? n : n - 6.5;
    const cv::Point2d truth[4] = {Apply(image_from_sheet, 3.5, 3.5), Apply(image_from_sheet, n - 3.5, 3.5),
                                  Apply(image_from_sheet, 3.5, n - 3.5), Apply(image_from_sheet, fourth, fourth)};
    for (int i = 0; i < 4; ++i) {
      // The version-1 corner is the contour quad's, a pixel or so off; the refined points a
      // fraction of one.
      const double tolerance = c.version == 1 && i == 3 ? 2.0 : 0.5;
      EXPECT_NEAR(code.datazone[i].x(), truth[i].x, tolerance) << "version " << c.version << " point " << i;
      EXPECT_NEAR(code.datazone[i].y(), truth[i].y, tolerance) << "version " << c.version << " point " << i;
    }
    const cv::Point2d centre = Apply(image_from_sheet, n / 2.0, n / 2.0);
    EXPECT_NEAR(code.centre.x(), centre.x, 1.0) << "version " << c.version;
    EXPECT_NEAR(code.centre.y(), centre.y, 1.0) << "version " << c.version;
    // Pattern points of any version: most of its sites, each where the warp puts its corner
    // (module coordinates (c, r) centred on the module: sheet (c + 0.5, r + 0.5)), at every site
    // kind the version has (alignment patterns from version 2, several from 7).
    const std::vector<PatternPointSite>& sites = PatternPointSites(n);
    EXPECT_GT(code.pattern_points.size(), sites.size() * 6 / 10) << "version " << c.version;
    std::set<PatternPointKind> kinds;
    for (const PatternPoint& p : code.pattern_points) {
      const cv::Point2d truth_px = Apply(image_from_sheet, p.module.x() + 0.5, p.module.y() + 0.5);
      EXPECT_LT(std::hypot(p.pixel.x() - truth_px.x, p.pixel.y() - truth_px.y), 0.25)
          << "version " << c.version << " module " << p.module.transpose();
      const std::optional<PatternPointKind> kind = PatternPointKindOf(p.module, n);
      ASSERT_TRUE(kind.has_value()) << p.module.transpose();
      kinds.insert(*kind);
    }
    EXPECT_EQ(kinds.count(PatternPointKind::kAlignmentCentre), c.version == 1 ? 0u : 1u) << "version " << c.version;
    EXPECT_EQ(kinds.count(PatternPointKind::kFinderCentre), 1u) << "version " << c.version;
    EXPECT_EQ(kinds.count(PatternPointKind::kTiming), 1u) << "version " << c.version;
  }
}

// Alignment pattern centres as ISO/IEC 18004 Annex E tabulates them.
TEST(AnyVersionTest, AlignmentCoordinatesAreTheStandardsTable) {
  EXPECT_TRUE(AlignmentCoordinates(1).empty());
  EXPECT_EQ(AlignmentCoordinates(2), (std::vector<int>{6, 18}));
  EXPECT_EQ(AlignmentCoordinates(3), (std::vector<int>{6, 22}));
  EXPECT_EQ(AlignmentCoordinates(6), (std::vector<int>{6, 34}));
  EXPECT_EQ(AlignmentCoordinates(7), (std::vector<int>{6, 22, 38}));
  EXPECT_EQ(AlignmentCoordinates(14), (std::vector<int>{6, 26, 46, 66}));
  EXPECT_EQ(AlignmentCoordinates(32), (std::vector<int>{6, 34, 60, 86, 112, 138}));
  EXPECT_EQ(AlignmentCoordinates(36), (std::vector<int>{6, 24, 50, 76, 102, 128, 154}));
  EXPECT_EQ(AlignmentCoordinates(40), (std::vector<int>{6, 30, 58, 86, 114, 142, 170}));
  EXPECT_EQ(SymbolLayout(29).alignments, (std::vector<std::array<int, 2>>{{22, 22}}));
  EXPECT_EQ(SymbolLayout(45).alignments.size(), 6u);  // 3 x 3 less the three under finders
}

// The sites follow ISO/IEC 18004's layout: version 3 keeps its sites in the order it always had
// (the paper's codes' pattern points are unchanged); version 7 has six alignment patterns (two on
// the timing lines, whose centre squares' corners are timing corners too, counted once),
// version 1 none.
TEST(AnyVersionTest, PatternPointSitesFollowTheVersionsLayout) {
  const auto count = [](int modules, PatternPointKind kind) {
    int k = 0;
    for (const PatternPointSite& s : PatternPointSites(modules)) k += s.kind == kind;
    return k;
  };
  EXPECT_EQ(&PatternPointSites(), &PatternPointSites(29));
  EXPECT_EQ(count(21, PatternPointKind::kAlignmentCentre), 0);
  EXPECT_EQ(count(29, PatternPointKind::kAlignmentCentre), 4);
  EXPECT_EQ(PatternPointSites(29)[36].module, Eigen::Vector2d(19.5, 19.5));  // alignment 5x5, top-left
  EXPECT_EQ(count(45, PatternPointKind::kAlignmentCentre), 6 * 4);
  EXPECT_EQ(count(29, PatternPointKind::kTiming), 2 * 2 * (29 - 15));
  // Version 7 (45 modules): alignments at 6, 22, 38; (22, 6) and (6, 22) sit on the timing lines.
  EXPECT_EQ(count(45, PatternPointKind::kTiming), 2 * 2 * (45 - 15) - 2 * 4);
  std::set<std::pair<double, double>> unique;
  for (const PatternPointSite& s : PatternPointSites(45)) unique.insert({s.module.x(), s.module.y()});
  EXPECT_EQ(unique.size(), PatternPointSites(45).size());
  EXPECT_THROW(PatternPointSites(30), std::invalid_argument);
}

// A screenshot of a code cropped at its edge: no quiet zone, the symbol filling the image, a
// few pixels per module (realdata's 10.png and the like). The reader gives the rectified crop the
// light quiet zone the image lacks.
TEST(AnyVersionTest, CodeWithoutQuietZoneAtTheImageEdge) {
  const ClassicalSegmenter segmenter;
  for (const Case& c : {Case{2, QR_ECLEVEL_M, "M"}, Case{3, QR_ECLEVEL_H, "H"}, Case{4, QR_ECLEVEL_L, "L"}}) {
    const std::string payload = "EDGE" + std::to_string(c.version);
    const int ppm = 3;
    int n = 0;
    const cv::Mat raster = Raster(payload, c, ppm, &n);
    ASSERT_FALSE(raster.empty());
    Frame frame;
    cv::cvtColor(raster(cv::Rect(4 * ppm, 4 * ppm, n * ppm, n * ppm)), frame.image, cv::COLOR_GRAY2BGR);
    const FrameDetections detections = DetectCodes(frame, segmenter);
    ASSERT_EQ(detections.codes.size(), 1u) << "version " << c.version;
    EXPECT_EQ(detections.codes[0].payload, payload);
    EXPECT_EQ(detections.codes[0].version, c.version);
    EXPECT_EQ(detections.codes[0].ec_level, c.level_name);
  }
}

}  // namespace
}  // namespace yardstick
