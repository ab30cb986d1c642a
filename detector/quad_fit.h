#pragma once

#include <array>
#include <vector>

#include <opencv2/core.hpp>

namespace yardstick {

using ImageQuad = std::array<cv::Point2d, 4>;

struct QuadFitResult {
  std::vector<ImageQuad> quads;  // clockwise in the image (y down), first vertex arbitrary
  int rejected_not_quad = 0;     // neither the contour nor its convex hull simplifies to a convex quad
  int recovered_from_hull = 0;   // quads the paper's fit missed, found on the convex hull
  int rejected_small = 0;        // area below the minimum
};

// The paper's quad fit: external contours of the mask, cv::approxPolyDP with
// eps = 2% of the contour length, convex quadrilaterals kept. When that gives another vertex
// count, the contour's convex hull is simplified with eps = 2%, then 4%, until it is a quad (a
// disc needs more than 4% to look like one).
QuadFitResult FitQuads(const cv::Mat& mask, double min_area_px = 100.0, double epsilon_fraction = 0.02);

}  // namespace yardstick
