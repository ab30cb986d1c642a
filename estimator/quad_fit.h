#pragma once

#include <array>
#include <vector>

#include <opencv2/core.hpp>

namespace yardstick {

using ImageQuad = std::array<cv::Point2d, 4>;

struct QuadFitResult {
  std::vector<ImageQuad> quads;  // clockwise in the image (y down), first vertex arbitrary
  int rejected_not_quad = 0;     // approxPolyDP gave another vertex count or a concave shape
  int rejected_small = 0;        // area below the minimum
};

// The paper's quad fit: external contours of the mask, cv::approxPolyDP with
// eps = 2% of the contour length, convex quadrilaterals kept.
QuadFitResult FitQuads(const cv::Mat& mask, double min_area_px = 100.0, double epsilon_fraction = 0.02);

}  // namespace yardstick
