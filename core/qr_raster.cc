#include "core/qr_raster.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "core/qr_symbol.h"

namespace yardstick {

cv::Mat RasterizeQrSymbol(const QrSymbol& symbol, int pixels_per_module, int quiet_zone_modules) {
  const int n = symbol.modules + 2 * quiet_zone_modules;
  cv::Mat modules(n, n, CV_8UC1, cv::Scalar(255));
  for (int r = 0; r < symbol.modules; ++r) {
    for (int c = 0; c < symbol.modules; ++c) {
      if (symbol.IsDark(c, r)) modules.at<uint8_t>(r + quiet_zone_modules, c + quiet_zone_modules) = 0;
    }
  }
  cv::Mat image;
  cv::resize(modules, image, cv::Size(n * pixels_per_module, n * pixels_per_module), 0, 0, cv::INTER_NEAREST);
  return image;
}

}  // namespace yardstick
