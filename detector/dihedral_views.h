#pragma once

#include <functional>

#include <opencv2/core/mat.hpp>

namespace yardstick {

// Test-time augmentation over the symmetries of the square. A QR code mirrored or turned is
// still a code, so a segmenter's probability map should be equivariant under these views;
// averaging the views cancels much of the error that is not (texture read one way only).
// View k in [0, kDihedralViews): 0 identity, 1 mirrored left-right, 2 mirrored top-bottom,
// 3 transposed, 4 turned 180 degrees, 5 transposed then mirrored left-right (turned 90 degrees
// clockwise), 6 transposed then mirrored top-bottom (counter-clockwise), 7 anti-transposed.
// The first four are the cheapest useful subset.
inline constexpr int kDihedralViews = 8;

// The image as seen in view `view` (a transposed view swaps width and height).
cv::Mat ToDihedralView(const cv::Mat& image, int view);

// Undoes ToDihedralView: FromDihedralView(ToDihedralView(m, v), v) == m.
cv::Mat FromDihedralView(const cv::Mat& viewed, int view);

// Mean over views 0..views-1 of FromDihedralView(probability(ToDihedralView(image, v)), v),
// accumulated in view order (deterministic). `probability` returns a CV_32FC1 map of its
// input's size. views must be in [1, kDihedralViews].
cv::Mat AverageOverDihedralViews(const cv::Mat& image, int views,
                                 const std::function<cv::Mat(const cv::Mat&)>& probability);

}  // namespace yardstick
