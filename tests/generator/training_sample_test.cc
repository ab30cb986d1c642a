#include "generator/training_sample.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <set>

#include <opencv2/imgcodecs.hpp>

#include "core/error.h"
#include "core/image_io.h"
#include "core/qr_decode.h"
#include "core/qr_rectify.h"
#include "core/qr_symbol.h"
#include "core/rng.h"
#include "generator/background_library.h"
#include "generator/generator_options.h"

namespace fs = std::filesystem;

namespace yardstick {
namespace {

// Pixel-centre rasterisation of a clockwise convex quad, independent of the generator's
// supersampled coverage.
cv::Mat RasterisePolygon(const Quad& quad, cv::Size size) {
  cv::Mat mask(size, CV_8UC1, cv::Scalar(0));
  for (int y = 0; y < size.height; ++y) {
    for (int x = 0; x < size.width; ++x) {
      bool inside = true;
      for (int i = 0; i < 4 && inside; ++i) {
        const cv::Point2d a = quad[i], b = quad[(i + 1) % 4];
        inside = (b.x - a.x) * (y - a.y) - (b.y - a.y) * (x - a.x) >= 0.0;
      }
      if (inside) mask.at<uint8_t>(y, x) = 255;
    }
  }
  return mask;
}

double IoU(const cv::Mat& a, const cv::Mat& b) {
  const double inter = cv::countNonZero(a & b);
  const double uni = cv::countNonZero(a | b);
  return uni == 0 ? 1.0 : inter / uni;
}

std::shared_ptr<BackgroundLibrary> TestBackgrounds() {
  // A folder of two procedural images keeps the test independent of installed wallpapers. One
  // folder per test process: ctest runs the tests of this file in parallel processes.
  const fs::path folder =
      fs::temp_directory_path() / ("yardstick_test_backgrounds_" + std::to_string(::getpid()) + "_" +
                                   ::testing::UnitTest::GetInstance()->current_test_info()->name());
  fs::create_directories(folder);
  for (int i = 0; i < 2; ++i) {
    Rng rng(100 + i);
    WriteImageAtomic(folder / ("bg" + std::to_string(i) + ".png"), ProceduralBackground(rng, 700));
  }
  return BackgroundLibrary::FromFolder(folder);
}

TEST(TrainingSampleTest, SameStreamSameImage) {
  const auto backgrounds = TestBackgrounds();
  GeneratorOptions options;
  Rng a = MakeItemRng(3, "train", 5), b = MakeItemRng(3, "train", 5), c = MakeItemRng(3, "train", 6);
  const TrainingSample sa = GenerateTrainingSample(a, options, *backgrounds);
  const TrainingSample sb = GenerateTrainingSample(b, options, *backgrounds);
  const TrainingSample sc = GenerateTrainingSample(c, options, *backgrounds);
  EXPECT_EQ(EncodePng(sa.image), EncodePng(sb.image));
  EXPECT_EQ(EncodePng(sa.mask), EncodePng(sb.mask));
  EXPECT_NE(EncodePng(sa.image), EncodePng(sc.image));
}

// Every annotated code decodes after unwarping its annotated corners, at level H with 29
// modules, and the mask agrees with the annotated polygons.
TEST(TrainingSampleTest, CodesDecodeAndMasksMatchPolygons) {
  const auto backgrounds = TestBackgrounds();
  GeneratorOptions options;
  int codes = 0, decoded_ok = 0;
  double worst_iou = 1.0;
  for (int i = 0; i < 24; ++i) {
    Rng rng = MakeItemRng(11, "test", static_cast<uint64_t>(i));
    const TrainingSample sample = GenerateTrainingSample(rng, options, *backgrounds);
    ASSERT_GE(sample.codes.size(), 2u);
    ASSERT_LE(sample.codes.size(), 5u);
    cv::Mat polygons(sample.mask.size(), CV_8UC1, cv::Scalar(0));
    for (const CodeAnnotation& code : sample.codes) {
      ++codes;
      polygons |= RasterisePolygon(code.corners, sample.mask.size());
      std::array<Eigen::Vector2d, 4> corners;
      for (int k = 0; k < 4; ++k) corners[k] = Eigen::Vector2d(code.corners[k].x, code.corners[k].y);
      const std::vector<DecodedQr> decoded = DecodeQrCodes(RectifySymbol(sample.image, corners));
      if (decoded.size() == 1 && decoded[0].text == code.payload && decoded[0].ec_level == "H" &&
          decoded[0].modules == 29) {
        ++decoded_ok;
      }
    }
    worst_iou = std::min(worst_iou, IoU(sample.mask > 0, polygons));
  }
  EXPECT_GE(decoded_ok, codes - 1) << decoded_ok << " of " << codes << " decoded";
  EXPECT_GE(worst_iou, 0.95);
}

// With several versions and levels each code is printed at the pair it is annotated with: it
// decodes to its payload at that level and module count, and its sides keep the module size.
TEST(TrainingSampleTest, EachCodeIsPrintedAtItsAnnotatedVersionAndLevel) {
  const auto backgrounds = TestBackgrounds();
  GeneratorOptions options;
  options.specs = ParseQrSpecs("--versions", "1,2,6,10", "--ec-levels", "L,M,Q,H");
  int codes = 0, decoded_ok = 0;
  std::set<int> versions;
  std::set<QrEcLevel> levels;
  for (int i = 0; i < 16; ++i) {
    Rng rng = MakeItemRng(12, "test", static_cast<uint64_t>(i));
    const TrainingSample sample = GenerateTrainingSample(rng, options, *backgrounds);
    for (const CodeAnnotation& code : sample.codes) {
      ++codes;
      versions.insert(code.spec.version);
      levels.insert(code.spec.ec_level);
      EXPECT_LE(static_cast<int>(code.payload.size()), QrAlphanumericCapacity(code.spec)) << code.payload;
      for (int k = 0; k < 4; ++k) {
        EXPECT_GE(cv::norm(code.corners[(k + 1) % 4] - code.corners[k]), options.MinSidePx(code.spec) - 1e-6);
      }
      std::array<Eigen::Vector2d, 4> corners;
      for (int k = 0; k < 4; ++k) corners[k] = Eigen::Vector2d(code.corners[k].x, code.corners[k].y);
      const std::vector<DecodedQr> decoded = DecodeQrCodes(RectifySymbol(sample.image, corners, 12));
      if (decoded.size() == 1 && decoded[0].text == code.payload &&
          decoded[0].ec_level == QrEcLevelName(code.spec.ec_level) &&
          (decoded[0].modules == 0 || decoded[0].modules == code.spec.modules())) {
        ++decoded_ok;
      }
    }
  }
  EXPECT_GE(decoded_ok, codes - 1) << decoded_ok << " of " << codes << " decoded";
  EXPECT_EQ(versions, (std::set<int>{1, 2, 6, 10}));
  EXPECT_EQ(levels.size(), 4u);
}

TEST(TrainingSampleTest, OcclusionCutsTheMaskOnly) {
  const auto backgrounds = TestBackgrounds();
  GeneratorOptions options;
  options.occlusion_rate = 1.0;
  Rng rng = MakeItemRng(1, "train", 0);
  const TrainingSample sample = GenerateTrainingSample(rng, options, *backgrounds);
  cv::Mat polygons(sample.mask.size(), CV_8UC1, cv::Scalar(0));
  for (const CodeAnnotation& code : sample.codes) {
    EXPECT_TRUE(code.occluded);
    polygons |= RasterisePolygon(code.corners, sample.mask.size());
  }
  EXPECT_LT(cv::countNonZero(sample.mask), cv::countNonZero(polygons) * 0.97);
}

}  // namespace
}  // namespace yardstick
