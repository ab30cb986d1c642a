#pragma once

#include <opencv2/core.hpp>

namespace yardstick {

// A printed patch resampled into an image region with anti-aliasing: the homography is
// applied at `supersample` times the output resolution and box-filtered down, so module
// edges are smooth at every scale and coverage at the patch border is fractional.
struct WarpedPatch {
  cv::Rect roi;      // where in the image
  cv::Mat tone;      // 8UC1: 0 = ink, 255 = paper
  cv::Mat coverage;  // 8UC1: share of the pixel covered by the patch
  cv::Mat inner;     // 8UC1: share covered by the patch's inner region (the symbol area)
};

// `patch` is 8UC3: channel 0 the tone, 1 the patch's footprint (255 inside), 2 the inner
// region (255 inside). `image_from_patch` maps patch pixel coordinates to image pixels, both
// in OpenCV's convention (pixel centres at integers).
WarpedPatch WarpPatch(const cv::Mat& patch, const cv::Matx33d& image_from_patch, const cv::Rect& roi, int supersample);

// Region covering the given points plus a margin, clipped to the image.
cv::Rect BoundingRoi(const std::vector<cv::Point2d>& points, cv::Size image_size, int margin = 2);

// Blends ink and paper colours into a BGR image through the patch coverage.
void BlendPatch(cv::Mat& image_bgr, const WarpedPatch& patch, const cv::Vec3f& ink_bgr, const cv::Vec3f& paper_bgr);

// Marks pixels at least half covered by the inner region with `value`.
void StampInnerMask(cv::Mat& mask, const WarpedPatch& patch, uint8_t value);

}  // namespace yardstick
