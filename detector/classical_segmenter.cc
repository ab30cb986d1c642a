#include "detector/classical_segmenter.h"

#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "detector/finder_patterns.h"

namespace yardstick {

void ClassicalSegmenterOptions::Check() const {
  if (block_size < 3 || block_size % 2 == 0) {
    throw InputError("classical segmenter: block_size = " + std::to_string(block_size) + " must be odd and >= 3");
  }
}

ClassicalSegmenter::ClassicalSegmenter(ClassicalSegmenterOptions options) : options_(options) { options_.Check(); }

cv::Mat ClassicalSegmenter::Segment(const Frame& frame) const {
  cv::Mat gray;
  if (frame.image.channels() == 3) {
    cv::cvtColor(frame.image, gray, cv::COLOR_BGR2GRAY);
  } else {
    gray = frame.image;
  }
  cv::Mat dark;
  cv::adaptiveThreshold(gray, dark, 255, cv::ADAPTIVE_THRESH_MEAN_C, cv::THRESH_BINARY_INV, options_.block_size,
                        options_.offset);
  const std::vector<FinderPattern> finders = FindFinderPatterns(dark);
  cv::Mat mask(gray.size(), CV_8UC1, cv::Scalar(0));
  for (const auto& symbol : AssembleSymbols(finders, gray)) {
    std::vector<cv::Point> polygon;
    constexpr int kShift = 4;  // sub-pixel vertices: 1/16 px
    for (const auto& p : symbol) polygon.emplace_back(cvRound(p.x * (1 << kShift)), cvRound(p.y * (1 << kShift)));
    cv::fillConvexPoly(mask, polygon, cv::Scalar(255), cv::LINE_8, kShift);
  }
  return mask;
}

}  // namespace yardstick
