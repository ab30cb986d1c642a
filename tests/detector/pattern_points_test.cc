#include "detector/pattern_points.h"

#include <gtest/gtest.h>

#include <map>
#include <random>

#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "core/qr_symbol.h"
#include "detector/classical_segmenter.h"
#include "detector/front_half.h"
#include "tests/support/synthetic_code_view.h"

namespace yardstick {
namespace {

using testing::CodeView;
using View = CodeView;

View MakeView(const std::string& payload, const std::vector<cv::Point2f>& corners, double blur, double noise,
              uint64_t seed) {
  return testing::MakeCodeView(payload, corners, blur, noise, seed);
}

Eigen::Matrix3d ToEigen(const cv::Matx33d& m) {
  Eigen::Matrix3d e;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) e(r, c) = m(r, c);
  }
  return e;
}

Eigen::Vector2d Truth(const View& view, const Eigen::Vector2d& module) { return testing::ModuleToImage(view, module); }

// A homography off by a fraction of a module, as the reader's data-zone homography may be.
Eigen::Matrix3d Perturbed(const cv::Matx33d& image_from_sheet, double shift_px) {
  const cv::Matx33d shift(1, 0, shift_px, 0, 1, -0.6 * shift_px, 0, 0, 1);
  return ToEigen(shift * image_from_sheet);
}

struct Stats {
  size_t found = 0;
  double max_error = 0.0;
  std::string worst;
};

Stats Measure(const View& view, const std::vector<PatternPoint>& points) {
  Stats s;
  s.found = points.size();
  for (const PatternPoint& p : points) {
    const double e = (p.pixel - Truth(view, p.module)).norm();
    if (e > s.max_error) {
      s.max_error = e;
      s.worst = "module (" + std::to_string(p.module.x()) + ", " + std::to_string(p.module.y()) + ")";
    }
  }
  return s;
}

const std::string kPayload = "YS1:I:PALLET-0042";

TEST(PatternPointsTest, SitesAreCornersOfTheFunctionPatterns) {
  const auto& sites = PatternPointSites();
  EXPECT_EQ(sites.size(), 3u * 12 + 12 + 2 * 2 * 14 + 1);
  std::map<PatternPointKind, int> count;
  for (const PatternPointSite& s : sites) {
    ++count[s.kind];
    // Corners lie at half-integer module coordinates.
    EXPECT_DOUBLE_EQ(s.module.x() - std::floor(s.module.x()), 0.5);
    EXPECT_DOUBLE_EQ(s.module.y() - std::floor(s.module.y()), 0.5);
    ASSERT_TRUE(PatternPointKindOf(s.module).has_value());
    EXPECT_EQ(*PatternPointKindOf(s.module), s.kind);
  }
  EXPECT_EQ(count[PatternPointKind::kFinderOuter], 12);
  EXPECT_EQ(count[PatternPointKind::kFinderLight], 12);
  EXPECT_EQ(count[PatternPointKind::kFinderCentre], 12);
  EXPECT_EQ(count[PatternPointKind::kAlignmentCentre], 4);
  EXPECT_FALSE(PatternPointKindOf(Eigen::Vector2d(14, 14)).has_value());
  // The top-left finder's outer corner is the symbol's corner: module (-0.5, -0.5).
  EXPECT_EQ(*PatternPointKindOf(Eigen::Vector2d(-0.5, -0.5)), PatternPointKind::kFinderOuter);
  EXPECT_STREQ(PatternPointKindName(PatternPointKind::kTiming), "timing");
}

TEST(PatternPointsTest, AccurateUnderPerspectiveBlurAndNoise) {
  struct Case {
    std::vector<cv::Point2f> corners;
    double blur, noise;
  };
  const std::vector<Case> cases = {
      {{{200, 120}, {380, 140}, {370, 310}, {190, 300}}, 0.8, 2.0},  // ~6 px per module
      {{{300, 200}, {392, 214}, {380, 300}, {296, 290}}, 0.7, 2.0},  // ~3 px per module
      {{{100, 100}, {240, 150}, {210, 270}, {90, 230}}, 1.0, 3.0},   // oblique, rotated
  };
  for (size_t i = 0; i < cases.size(); ++i) {
    const View view = MakeView(kPayload, cases[i].corners, cases[i].blur, cases[i].noise, 7 + i);
    const std::vector<PatternPoint> points = LocatePatternPoints(view.gray, Perturbed(view.image_from_sheet, 0.4));
    const Stats s = Measure(view, points);
    EXPECT_GE(s.found, 60u) << "case " << i;
    EXPECT_LT(s.max_error, 0.3) << "case " << i << ": worst " << s.worst;
  }
}

TEST(PatternPointsTest, TheReEncodedSymbolHelpsOnlyWhenItIsTheOneInTheImage) {
  const View view = MakeView(kPayload, {{300, 200}, {392, 214}, {380, 300}, {296, 290}}, 0.7, 2.0, 21);
  const Eigen::Matrix3d h = Perturbed(view.image_from_sheet, 0.3);
  const std::vector<PatternPoint> sampled = LocatePatternPoints(view.gray, h);
  const QrSymbol right = EncodeQrSymbol(kPayload);
  const std::vector<PatternPoint> encoded = LocatePatternPoints(view.gray, h, {}, &right);
  // The encoded symbol knows every data module, so no timing corner is lost to a module of
  // unsure colour.
  EXPECT_GE(encoded.size(), sampled.size());
  EXPECT_LT(Measure(view, encoded).max_error, 0.3) << Measure(view, encoded).worst;
  // Another payload's symbol contradicts the image and is ignored: the same points as without.
  const QrSymbol wrong = EncodeQrSymbol("YS1:I:SOMETHING-ELSE");
  const std::vector<PatternPoint> ignored = LocatePatternPoints(view.gray, h, {}, &wrong);
  ASSERT_EQ(ignored.size(), sampled.size());
  for (size_t i = 0; i < sampled.size(); ++i) {
    EXPECT_EQ(ignored[i].module, sampled[i].module);
    EXPECT_EQ(ignored[i].pixel, sampled[i].pixel);
  }
}

TEST(PatternPointsTest, NothingOutsideTheImage) {
  // The code hangs over the left and top edges: points whose support leaves the image are
  // dropped, the rest are still found and accurate.
  const View view = MakeView(kPayload, {{-40, -30}, {130, -20}, {120, 150}, {-50, 140}}, 0.8, 2.0, 3);
  const std::vector<PatternPoint> points = LocatePatternPoints(view.gray, ToEigen(view.image_from_sheet));
  const Stats s = Measure(view, points);
  EXPECT_GT(s.found, 10u);
  EXPECT_LT(s.max_error, 0.3) << s.worst;
  for (const PatternPoint& p : points) {
    EXPECT_GE(p.pixel.x(), 0.0);
    EXPECT_GE(p.pixel.y(), 0.0);
    EXPECT_LE(p.pixel.x(), view.gray.cols - 1.0);
    EXPECT_LE(p.pixel.y(), view.gray.rows - 1.0);
  }
}

TEST(PatternPointsTest, NoPointsWithoutASymbol) {
  // A flat image, and a homography pointing at clutter: no contrast or the fixed modules
  // contradicted, so nothing rather than wrong points.
  cv::Mat flat(480, 640, CV_8UC1, cv::Scalar(128));
  const View view = MakeView(kPayload, {{200, 120}, {380, 140}, {370, 310}, {190, 300}}, 0.8, 2.0, 5);
  EXPECT_TRUE(LocatePatternPoints(flat, ToEigen(view.image_from_sheet)).empty());
  cv::Mat clutter(480, 640, CV_8UC1);
  cv::randu(clutter, 0, 255);
  EXPECT_TRUE(LocatePatternPoints(clutter, ToEigen(view.image_from_sheet)).empty());
  // Off by a whole module: the fixed modules no longer read as what they are.
  EXPECT_LT(LocatePatternPoints(view.gray, Perturbed(view.image_from_sheet, 6.0)).size(), 10u);
}

TEST(PatternPointsTest, OptionsAreChecked) {
  PatternPointOptions options;
  EXPECT_NO_THROW(options.Check());
  options.pixels_per_module = 2;
  EXPECT_THROW(options.Check(), InputError);
  options = {};
  options.max_shift_modules = 0.0;
  EXPECT_THROW(options.Check(), InputError);
}

TEST(PatternPointsTest, DetectorReportsThemThroughTheFrontHalf) {
  const View view = MakeView(kPayload, {{200, 120}, {380, 140}, {370, 310}, {190, 300}}, 0.8, 2.0, 11);
  Frame frame;
  cv::cvtColor(view.gray, frame.image, cv::COLOR_GRAY2BGR);
  const FrameDetections detections = DetectCodes(frame, ClassicalSegmenter());
  ASSERT_EQ(detections.codes.size(), 1u);
  const Stats s = Measure(view, detections.codes[0].pattern_points);
  EXPECT_GE(s.found, 60u);
  EXPECT_LT(s.max_error, 0.3) << s.worst;
}

}  // namespace
}  // namespace yardstick
