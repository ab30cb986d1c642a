#pragma once

#include <optional>

#include <opencv2/core.hpp>

#include "detector/pattern_points.h"
#include "detector/quad_fit.h"
#include "estimator/detection.h"

namespace yardstick {

// Rectifies the quad by homography, decodes it with ZXing-cpp, orients the quad from the
// decoded symbol (TL, TR, BR, BL), and locates the data-zone points (three finder centres and
// the alignment centre) to sub-pixel accuracy: predicted through the module grid, refined by
// template matching in a locally rectified patch, then re-predicted through the homography
// of the refined points. The centre is the symbol centre through that homography.
// With `locate_pattern_points`, that homography also predicts the corners of the function
// patterns, which LocatePatternPoints refines (estimator/pattern_points.h).
// Any version 1-40 (docs/design/estimator.md "Front half"): the quad is read as the paper's
// 29-module symbol first, else at the size its timing patterns give; version 1 has no alignment
// pattern, so its fourth data-zone point is the quad's bottom-right corner. Pattern points are
// located on the decoded version's own layout (none for a mirrored code). Returns nothing when
// the quad does not decode.
struct CodeReaderOptions {
  bool locate_pattern_points = true;
  PatternPointOptions pattern_points;
  void Check() const;
};
std::optional<CodeDetection> ReadCode(const cv::Mat& gray, const ImageQuad& quad,
                                      const CodeReaderOptions& options = {});

}  // namespace yardstick
