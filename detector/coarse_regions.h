#pragma once

#include <vector>

#include <opencv2/core/mat.hpp>
#include <opencv2/core/types.hpp>

namespace yardstick {

// Where a coarse-to-fine segmenter looks at full resolution: the net's probability map of a
// reduced frame gives candidate blobs; each blob's bounding box, mapped back to the frame and
// grown by a margin (so the net sees a code's surroundings, as it did in training, and its
// zero padding stays away from the code), becomes a crop. Overlapping or touching crops are
// merged, so no pixel is segmented twice and every crop's result is pasted as it is.
struct CoarseRegionOptions {
  double threshold = 0.3;  // on the coarse probability: below the mask's, a faint code still counts
  int margin_px = 32;      // full-resolution pixels added on each side of a blob's box
  int min_blob_px = 4;     // coarse pixels: smaller blobs are speckle, not a code
};

// `probability` is CV_32FC1 at the reduced size; `scale` = reduced / full (in (0, 1]); the
// rectangles are in full-resolution pixels, inside `full_size`, disjoint, sorted by (y, x).
std::vector<cv::Rect> CoarseRegions(const cv::Mat& probability, double scale, cv::Size full_size,
                                    const CoarseRegionOptions& options);

// The crop the net runs on for `region`: grown about it so that at `scale` (fine / full) its
// sides are multiples of `multiple`, kept inside the frame (shifted inward at an edge), never
// smaller than `region` unless the frame is. The net then needs no zero padding inside a
// frame, which it would read as dark context beside a code near the crop's edge.
cv::Rect CropWithContext(const cv::Rect& region, cv::Size frame, int multiple, double scale);

// Merges rectangles until none overlap or touch (a union-of-boxes fixed point); the result is
// sorted by (y, x) and does not depend on the input's order.
std::vector<cv::Rect> MergeOverlapping(std::vector<cv::Rect> boxes);

}  // namespace yardstick
