#include "core/qr_decode.h"

#define ZX_USE_UTF8 1
#include <ZXing/ReadBarcode.h>

#include <algorithm>
#include <cmath>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace yardstick {
namespace {

double SampleBilinear(const cv::Mat& gray, double x, double y) {
  const int x0 = static_cast<int>(std::floor(x));
  const int y0 = static_cast<int>(std::floor(y));
  if (x0 < 0 || y0 < 0 || x0 + 1 >= gray.cols || y0 + 1 >= gray.rows) return -1.0;
  const double fx = x - x0;
  const double fy = y - y0;
  const auto at = [&](int yy, int xx) { return static_cast<double>(gray.at<uint8_t>(yy, xx)); };
  return (1 - fy) * ((1 - fx) * at(y0, x0) + fx * at(y0, x0 + 1)) +
         fy * ((1 - fx) * at(y0 + 1, x0) + fx * at(y0 + 1, x0 + 1));
}

// How strongly the timing patterns support a symbol of n modules, as a z-score against
// chance: a wrong n matches about half of its modules, and a smaller n has fewer modules to
// match, so the raw fraction would favour it. A module counts as dark when it is darker than
// the mean of its two neighbours, which holds under blur and uneven lighting where a global
// threshold fails.
double TimingScore(const cv::Mat& gray, const cv::Matx33d& sheet_to_image, int n) {
  const auto sample = [&](double u, double v) {
    const cv::Vec3d p = sheet_to_image * cv::Vec3d(u, v, 1.0);
    return SampleBilinear(gray, p[0] / p[2], p[1] / p[2]);
  };
  int matches = 0;
  int total = 0;
  for (int axis = 0; axis < 2; ++axis) {
    std::vector<double> values;
    for (int i = 7; i <= n - 8; ++i) {
      const double value = axis == 0 ? sample(i + 0.5, 6.5) : sample(6.5, i + 0.5);
      if (value < 0) return 0.0;
      values.push_back(value);
    }
    for (size_t k = 1; k + 1 < values.size(); ++k) {
      const int module = 7 + static_cast<int>(k);
      const bool expect_dark = module % 2 == 0;
      const bool darker = values[k] < 0.5 * (values[k - 1] + values[k + 1]);
      matches += darker == expect_dark;
      ++total;
    }
  }
  return total == 0 ? 0.0 : (matches - 0.5 * total) / std::sqrt(0.25 * total);
}

}  // namespace

double QrTimingScore(const cv::Mat& gray, const Eigen::Matrix3d& image_from_sheet, int modules) {
  cv::Matx33d h;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) h(r, c) = image_from_sheet(r, c);
  }
  return TimingScore(gray, h, modules);
}

int CountQrModules(const cv::Mat& gray, const std::array<Eigen::Vector2d, 4>& corners) {
  std::vector<cv::Point2f> image_pts;
  for (const auto& c : corners) image_pts.emplace_back(static_cast<float>(c.x()), static_cast<float>(c.y()));
  int best_n = 0;
  double best_score = 3.0;  // a wrong size scores about 0
  for (int n = 21; n <= 57; n += 4) {
    const std::vector<cv::Point2f> sheet_pts = {{0.f, 0.f}, {float(n), 0.f}, {float(n), float(n)}, {0.f, float(n)}};
    const cv::Matx33d h = cv::getPerspectiveTransform(sheet_pts, image_pts);
    const double score = TimingScore(gray, h, n);
    if (score > best_score) {
      best_score = score;
      best_n = n;
    }
  }
  return best_n;
}

std::vector<DecodedQr> DecodeQrCodes(const cv::Mat& image, const QrDecodeOptions& options) {
  cv::Mat gray;
  if (image.channels() == 3) {
    cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  } else if (image.channels() == 4) {
    cv::cvtColor(image, gray, cv::COLOR_BGRA2GRAY);
  } else {
    gray = image;
  }
  if (!gray.isContinuous()) gray = gray.clone();
  ZXing::DecodeHints hints;
  hints.setFormats(ZXing::BarcodeFormat::QRCode);
  hints.setTryHarder(options.try_harder);
  hints.setTryRotate(options.try_rotate);
  hints.setIsPure(options.pure);
  hints.setMaxNumberOfSymbols(static_cast<uint8_t>(std::clamp(options.max_symbols, 0, 255)));
  const auto read = [&](const cv::Mat& lum, ZXing::Binarizer binarizer) {
    hints.setBinarizer(binarizer);
    return ZXing::ReadBarcodes(
        ZXing::ImageView(lum.data, lum.cols, lum.rows, ZXing::ImageFormat::Lum, static_cast<int>(lum.step[0])), hints);
  };
  ZXing::Results results = read(gray, ZXing::Binarizer::LocalAverage);
  if (results.empty() && options.retry_binarizers) results = read(gray, ZXing::Binarizer::GlobalHistogram);
  if (results.empty() && options.retry_binarizers) {
    cv::Mat stretched;
    cv::normalize(gray, stretched, 0, 255, cv::NORM_MINMAX);
    results = read(stretched, ZXing::Binarizer::LocalAverage);
  }
  std::vector<DecodedQr> decoded;
  for (const ZXing::Result& result : results) {
    if (!result.isValid()) continue;
    DecodedQr qr;
    qr.text = result.text();
    qr.ec_level = result.ecLevel();
    const ZXing::Position& pos = result.position();
    for (int i = 0; i < 4; ++i) qr.corners[i] = Eigen::Vector2d(pos[i].x, pos[i].y);
    qr.modules = CountQrModules(gray, qr.corners);
    qr.mirrored = result.isMirrored();
    decoded.push_back(std::move(qr));
  }
  return decoded;
}

}  // namespace yardstick
