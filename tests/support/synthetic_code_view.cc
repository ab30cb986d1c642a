#include "tests/support/synthetic_code_view.h"

#include <random>

#include <opencv2/imgproc.hpp>

#include "core/qr_raster.h"
#include "core/qr_symbol.h"

namespace yardstick::testing {

namespace {
constexpr int kRasterPpm = 24;
constexpr int kSupersample = 4;
}  // namespace

CodeView MakeCodeView(const std::string& payload, const std::vector<cv::Point2f>& symbol_corners, double blur_sigma_px,
                      double noise_sigma, uint64_t seed, cv::Size size) {
  const cv::Mat raster = RasterizeQrSymbol(EncodeQrSymbol(payload), kRasterPpm, kQuietZoneModules);
  // Sheet (u, v) is raster pixel (u + 4) * ppm - 0.5.
  const double o = kQuietZoneModules * kRasterPpm - 0.5;
  const cv::Matx33d raster_from_sheet(kRasterPpm, 0, o, 0, kRasterPpm, o, 0, 0, 1);
  const std::vector<cv::Point2f> sheet = {{0, 0}, {29, 0}, {29, 29}, {0, 29}};
  CodeView view;
  view.image_from_sheet = cv::getPerspectiveTransform(sheet, symbol_corners);
  // Image pixel x is the mean of big pixels 4x .. 4x + 3, centred at 4x + 1.5.
  const double k = kSupersample, c = (kSupersample - 1) / 2.0;
  const cv::Matx33d big_from_image(k, 0, c, 0, k, c, 0, 0, 1);
  cv::Mat tone;
  raster.convertTo(tone, CV_8U, 180.0 / 255.0, 30.0);
  cv::Mat big;
  cv::warpPerspective(tone, big, big_from_image * view.image_from_sheet * raster_from_sheet.inv(),
                      cv::Size(size.width * kSupersample, size.height * kSupersample), cv::INTER_LINEAR,
                      cv::BORDER_CONSTANT, cv::Scalar(110));
  cv::Mat f;
  big.convertTo(f, CV_32F);
  cv::resize(f, f, size, 0, 0, cv::INTER_AREA);
  if (blur_sigma_px > 0) cv::GaussianBlur(f, f, cv::Size(0, 0), blur_sigma_px);
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> noise(0.0f, static_cast<float>(noise_sigma));
  for (int r = 0; r < f.rows; ++r) {
    for (int x = 0; x < f.cols; ++x) f.at<float>(r, x) += noise(rng);
  }
  f.convertTo(view.gray, CV_8U);
  return view;
}

Eigen::Vector2d ModuleToImage(const CodeView& view, const Eigen::Vector2d& module) {
  const cv::Vec3d q = view.image_from_sheet * cv::Vec3d(module.x() + 0.5, module.y() + 0.5, 1.0);
  return {q[0] / q[2], q[1] / q[2]};
}

}  // namespace yardstick::testing
