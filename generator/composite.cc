#include "generator/composite.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace yardstick {

cv::Rect BoundingRoi(const std::vector<cv::Point2d>& points, cv::Size image_size, int margin) {
  double x0 = 1e18, y0 = 1e18, x1 = -1e18, y1 = -1e18;
  for (const auto& p : points) {
    x0 = std::min(x0, p.x);
    y0 = std::min(y0, p.y);
    x1 = std::max(x1, p.x);
    y1 = std::max(y1, p.y);
  }
  const int left = std::max(0, static_cast<int>(std::floor(x0)) - margin);
  const int top = std::max(0, static_cast<int>(std::floor(y0)) - margin);
  const int right = std::min(image_size.width, static_cast<int>(std::ceil(x1)) + margin + 1);
  const int bottom = std::min(image_size.height, static_cast<int>(std::ceil(y1)) + margin + 1);
  return cv::Rect(left, top, std::max(0, right - left), std::max(0, bottom - top));
}

WarpedPatch WarpPatch(const cv::Mat& patch, const cv::Matx33d& image_from_patch, const cv::Rect& roi, int supersample) {
  WarpedPatch out;
  out.roi = roi;
  if (roi.empty()) return out;
  const double s = supersample;
  // Supersampled ROI pixel X has its centre at image x = roi.x + (X + 0.5) / s - 0.5.
  const cv::Matx33d ss_from_image(s, 0, s * (0.5 - roi.x) - 0.5,  //
                                  0, s, s * (0.5 - roi.y) - 0.5,  //
                                  0, 0, 1);
  const cv::Matx33d ss_from_patch = ss_from_image * image_from_patch;
  cv::Mat warped;
  cv::warpPerspective(patch, warped, ss_from_patch, cv::Size(roi.width * supersample, roi.height * supersample),
                      cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(255, 0, 0));
  cv::Mat reduced;
  cv::resize(warped, reduced, roi.size(), 0, 0, cv::INTER_AREA);
  cv::Mat channels[3];
  cv::split(reduced, channels);
  out.tone = channels[0];
  out.coverage = channels[1];
  out.inner = channels[2];
  return out;
}

void BlendPatch(cv::Mat& image_bgr, const WarpedPatch& patch, const cv::Vec3f& ink_bgr, const cv::Vec3f& paper_bgr) {
  if (patch.roi.empty()) return;
  cv::Mat region = image_bgr(patch.roi);
  for (int y = 0; y < region.rows; ++y) {
    auto* pixel = region.ptr<cv::Vec3b>(y);
    const uint8_t* tone = patch.tone.ptr<uint8_t>(y);
    const uint8_t* cover = patch.coverage.ptr<uint8_t>(y);
    for (int x = 0; x < region.cols; ++x) {
      if (cover[x] == 0) continue;
      const float t = tone[x] * (1.0f / 255.0f);
      const float a = cover[x] * (1.0f / 255.0f);
      for (int c = 0; c < 3; ++c) {
        const float printed = ink_bgr[c] + (paper_bgr[c] - ink_bgr[c]) * t;
        const float value = a * printed + (1.0f - a) * pixel[x][c];
        pixel[x][c] = static_cast<uint8_t>(std::clamp(value + 0.5f, 0.0f, 255.0f));
      }
    }
  }
}

void StampInnerMask(cv::Mat& mask, const WarpedPatch& patch, uint8_t value) {
  if (patch.roi.empty()) return;
  cv::Mat region = mask(patch.roi);
  for (int y = 0; y < region.rows; ++y) {
    uint8_t* out = region.ptr<uint8_t>(y);
    const uint8_t* inner = patch.inner.ptr<uint8_t>(y);
    for (int x = 0; x < region.cols; ++x) {
      if (inner[x] >= 128) out[x] = value;
    }
  }
}

}  // namespace yardstick
