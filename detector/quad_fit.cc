#include "detector/quad_fit.h"

#include <opencv2/imgproc.hpp>

#include "core/geometry.h"

namespace yardstick {

QuadFitResult FitQuads(const cv::Mat& mask, double min_area_px, double epsilon_fraction) {
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  QuadFitResult result;
  for (const auto& contour : contours) {
    if (cv::contourArea(contour) < min_area_px) {
      ++result.rejected_small;
      continue;
    }
    std::vector<cv::Point> approx;
    cv::approxPolyDP(contour, approx, epsilon_fraction * cv::arcLength(contour, true), true);
    if (approx.size() != 4 || !cv::isContourConvex(approx)) {
      // A dent or a bump (a neighbour touching the mask, a notch at a corner) leaves the paper's
      // fit with 5+ vertices: the convex hull, simplified with growing eps, still finds the quad.
      std::vector<cv::Point> hull;
      cv::convexHull(contour, hull);
      approx.clear();
      for (double eps = epsilon_fraction; eps <= 2.0 * epsilon_fraction + 1e-12 && approx.size() != 4;
           eps += epsilon_fraction) {
        cv::approxPolyDP(hull, approx, eps * cv::arcLength(hull, true), true);
      }
      if (approx.size() != 4 || !cv::isContourConvex(approx)) {
        ++result.rejected_not_quad;
        continue;
      }
      ++result.recovered_from_hull;
    }
    ImageQuad quad;
    for (int i = 0; i < 4; ++i) quad[i] = cv::Point2d(approx[i]);
    // Clockwise on screen (y down) means a positive shoelace sum.
    if (SignedPolygonArea(quad) < 0) std::swap(quad[1], quad[3]);
    result.quads.push_back(quad);
  }
  return result;
}

}  // namespace yardstick
