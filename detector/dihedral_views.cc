#include "detector/dihedral_views.h"

#include <stdexcept>
#include <string>

#include <opencv2/core.hpp>

namespace yardstick {
namespace {

bool Transposes(int view) { return view == 3 || view >= 5; }

// cv::flip codes: 1 = around the vertical axis (left-right), 0 = around the horizontal axis
// (top-bottom), -1 = both; kNoFlip = none. Applied after the transpose, if any.
constexpr int kNoFlip = 2;
int FlipCode(int view) {
  switch (view) {
    case 1:
    case 5:
      return 1;
    case 2:
    case 6:
      return 0;
    case 4:
    case 7:
      return -1;
    default:
      return kNoFlip;
  }
}

void CheckView(int view) {
  if (view < 0 || view >= kDihedralViews)
    throw std::invalid_argument("dihedral view " + std::to_string(view) + ": expected [0, 8)");
}

}  // namespace

cv::Mat ToDihedralView(const cv::Mat& image, int view) {
  CheckView(view);
  cv::Mat out = image;
  if (Transposes(view)) cv::transpose(image, out);
  if (FlipCode(view) != kNoFlip) {
    cv::Mat flipped;
    cv::flip(out, flipped, FlipCode(view));
    out = flipped;
  }
  return out;
}

cv::Mat FromDihedralView(const cv::Mat& viewed, int view) {
  CheckView(view);
  cv::Mat out = viewed;
  if (FlipCode(view) != kNoFlip) cv::flip(viewed, out, FlipCode(view));  // a flip is its own inverse
  if (Transposes(view)) {
    cv::Mat transposed;
    cv::transpose(out, transposed);
    out = transposed;
  }
  return out;
}

cv::Mat AverageOverDihedralViews(const cv::Mat& image, int views,
                                 const std::function<cv::Mat(const cv::Mat&)>& probability) {
  if (views < 1 || views > kDihedralViews) {
    throw std::invalid_argument("test-time views " + std::to_string(views) + ": expected [1, 8]");
  }
  cv::Mat sum;
  for (int v = 0; v < views; ++v) {
    const cv::Mat p = FromDihedralView(probability(ToDihedralView(image, v)), v);
    if (p.type() != CV_32FC1 || p.size() != image.size()) {
      throw std::invalid_argument("test-time view " + std::to_string(v) +
                                  ": the probability map is not CV_32FC1 at the input's size");
    }
    if (v == 0) {
      sum = p.clone();
    } else {
      cv::add(sum, p, sum);
    }
  }
  if (views > 1) sum.convertTo(sum, CV_32F, 1.0 / views);
  return sum;
}

}  // namespace yardstick
