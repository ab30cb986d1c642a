#include "core/qr_rectify.h"

#include <vector>

#include <opencv2/imgproc.hpp>

#include "core/qr_symbol.h"

namespace yardstick {

cv::Mat RectifySymbol(const cv::Mat& image, const std::array<Eigen::Vector2d, 4>& corners, int ppm, int quiet) {
  const float lo = quiet * ppm - 0.5f;
  const float hi = (quiet + kQrModules) * ppm - 0.5f;
  const std::vector<cv::Point2f> crop_pts = {{lo, lo}, {hi, lo}, {hi, hi}, {lo, hi}};
  std::vector<cv::Point2f> image_pts;
  for (const auto& c : corners) image_pts.emplace_back(static_cast<float>(c.x()), static_cast<float>(c.y()));
  const cv::Mat crop_from_image = cv::getPerspectiveTransform(image_pts, crop_pts);
  const int side = (kQrModules + 2 * quiet) * ppm;
  cv::Mat crop;
  cv::warpPerspective(image, crop, crop_from_image, cv::Size(side, side), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  return crop;
}

}  // namespace yardstick
