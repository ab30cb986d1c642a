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

// Fraction of the finder row and both timing patterns that match a symbol of n modules.
double TimingScore(const cv::Mat& gray, const cv::Matx33d& sheet_to_image, int n) {
  const auto sample = [&](double u, double v) {
    const cv::Vec3d p = sheet_to_image * cv::Vec3d(u, v, 1.0);
    return SampleBilinear(gray, p[0] / p[2], p[1] / p[2]);
  };
  const double dark = sample(3.5, 3.5);
  const double light = sample(1.5, 3.5);
  if (dark < 0 || light < 0 || light - dark < 20) return 0.0;
  const double threshold = 0.5 * (dark + light);
  int matches = 0;
  int total = 0;
  for (int i = 8; i <= n - 9; ++i) {
    const bool expect_dark = i % 2 == 0;
    for (const double value : {sample(i + 0.5, 6.5), sample(6.5, i + 0.5)}) {
      if (value < 0) return 0.0;
      matches += (value < threshold) == expect_dark;
      ++total;
    }
  }
  return total == 0 ? 0.0 : static_cast<double>(matches) / total;
}

}  // namespace

int CountQrModules(const cv::Mat& gray, const std::array<Eigen::Vector2d, 4>& corners) {
  std::vector<cv::Point2f> image_pts;
  for (const auto& c : corners) image_pts.emplace_back(static_cast<float>(c.x()), static_cast<float>(c.y()));
  int best_n = 0;
  double best_score = 0.9;  // a wrong size scores about 0.5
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
  const ZXing::ImageView view(gray.data, gray.cols, gray.rows, ZXing::ImageFormat::Lum,
                              static_cast<int>(gray.step[0]));
  std::vector<DecodedQr> decoded;
  for (const ZXing::Result& result : ZXing::ReadBarcodes(view, hints)) {
    if (!result.isValid()) continue;
    DecodedQr qr;
    qr.text = result.text();
    qr.ec_level = result.ecLevel();
    const ZXing::Position& pos = result.position();
    for (int i = 0; i < 4; ++i) qr.corners[i] = Eigen::Vector2d(pos[i].x, pos[i].y);
    qr.modules = CountQrModules(gray, qr.corners);
    decoded.push_back(std::move(qr));
  }
  return decoded;
}

}  // namespace yardstick
