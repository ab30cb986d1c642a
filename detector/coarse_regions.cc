#include "detector/coarse_regions.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include <opencv2/imgproc.hpp>

namespace yardstick {

std::vector<cv::Rect> MergeOverlapping(std::vector<cv::Rect> boxes) {
  // Two boxes touch when one grown by a pixel meets the other: crops that abut would otherwise
  // leave a seam of padding through a code lying across both.
  const auto touch = [](const cv::Rect& a, const cv::Rect& b) {
    return a.x <= b.x + b.width && b.x <= a.x + a.width && a.y <= b.y + b.height && b.y <= a.y + a.height;
  };
  // Passes of O(n^2) until one merges nothing (a box that grew may reach one it had passed):
  // a speckled coarse map of a thousand blobs stays milliseconds.
  bool merged = true;
  while (merged) {
    merged = false;
    std::vector<cv::Rect> kept;
    for (cv::Rect box : boxes) {
      for (size_t k = 0; k < kept.size();) {
        if (touch(kept[k], box)) {
          box |= kept[k];
          kept.erase(kept.begin() + static_cast<std::ptrdiff_t>(k));
          merged = true;
        } else {
          ++k;
        }
      }
      kept.push_back(box);
    }
    boxes.swap(kept);
  }
  std::sort(boxes.begin(), boxes.end(),
            [](const cv::Rect& a, const cv::Rect& b) { return a.y != b.y ? a.y < b.y : a.x < b.x; });
  return boxes;
}

namespace {

// [start, start + length) of one axis of CropWithContext.
std::pair<int, int> GrowAxis(int start, int length, int frame_length, int multiple, double scale) {
  const int fine = static_cast<int>(std::ceil(length * scale / multiple)) * multiple;
  const int grown = std::min(frame_length, std::max(length, static_cast<int>(std::lround(fine / scale))));
  const int begin = std::clamp(start - (grown - length) / 2, 0, frame_length - grown);
  return {begin, grown};
}

}  // namespace

cv::Rect CropWithContext(const cv::Rect& region, cv::Size frame, int multiple, double scale) {
  const auto [x, width] = GrowAxis(region.x, region.width, frame.width, multiple, scale);
  const auto [y, height] = GrowAxis(region.y, region.height, frame.height, multiple, scale);
  return cv::Rect(x, y, width, height);
}

std::vector<cv::Rect> CoarseRegions(const cv::Mat& probability, double scale, cv::Size full_size,
                                    const CoarseRegionOptions& options) {
  cv::Mat candidates;
  cv::compare(probability, options.threshold, candidates, cv::CMP_GT);
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(candidates, labels, stats, centroids, 8, CV_32S);
  const cv::Rect frame(0, 0, full_size.width, full_size.height);
  std::vector<cv::Rect> boxes;
  for (int i = 1; i < n; ++i) {
    if (stats.at<int>(i, cv::CC_STAT_AREA) < options.min_blob_px) continue;
    const double x0 = stats.at<int>(i, cv::CC_STAT_LEFT), y0 = stats.at<int>(i, cv::CC_STAT_TOP);
    const double x1 = x0 + stats.at<int>(i, cv::CC_STAT_WIDTH), y1 = y0 + stats.at<int>(i, cv::CC_STAT_HEIGHT);
    // A coarse pixel covers [x, x + 1) / scale of the frame: the box's edges map outward.
    const int left = static_cast<int>(std::floor(x0 / scale)) - options.margin_px;
    const int top = static_cast<int>(std::floor(y0 / scale)) - options.margin_px;
    const int right = static_cast<int>(std::ceil(x1 / scale)) + options.margin_px;
    const int bottom = static_cast<int>(std::ceil(y1 / scale)) + options.margin_px;
    const cv::Rect box = cv::Rect(left, top, right - left, bottom - top) & frame;
    if (!box.empty()) boxes.push_back(box);
  }
  return MergeOverlapping(std::move(boxes));
}

}  // namespace yardstick
