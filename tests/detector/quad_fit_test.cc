#include "detector/quad_fit.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace yardstick {
namespace {

// The paper's fit (approxPolyDP, eps 2%) and its fallback on the convex hull when a mask has a
// bump or a notch, as a network's masks do next to a touching neighbour.
TEST(QuadFitTest, ConvexHullRecoversAQuadWithABumpAndRejectsNonQuads) {
  cv::Mat mask = cv::Mat::zeros(400, 400, CV_8U);
  const std::vector<cv::Point> square = {{100, 100}, {220, 100}, {220, 220}, {100, 220}};
  cv::fillConvexPoly(mask, square, cv::Scalar(255));
  QuadFitResult plain = FitQuads(mask);
  ASSERT_EQ(plain.quads.size(), 1u);
  EXPECT_EQ(plain.recovered_from_hull, 0);
  // A notch in one side: the contour is no longer a quad; its hull still is.
  cv::rectangle(mask, cv::Point(150, 100), cv::Point(170, 112), cv::Scalar(0), cv::FILLED);
  const QuadFitResult notched = FitQuads(mask);
  ASSERT_EQ(notched.quads.size(), 1u);
  EXPECT_EQ(notched.recovered_from_hull, 1);
  for (const cv::Point& corner : square) {
    double nearest = 1e9;
    for (const cv::Point2d& q : notched.quads[0]) nearest = std::min(nearest, cv::norm(q - cv::Point2d(corner)));
    EXPECT_LT(nearest, 2.0);
  }
  // A disc and a triangle are not quads, hull or not.
  mask.setTo(0);
  cv::circle(mask, cv::Point(200, 200), 80, cv::Scalar(255), cv::FILLED);
  EXPECT_TRUE(FitQuads(mask).quads.empty());
  mask.setTo(0);
  const std::vector<cv::Point> triangle = {{100, 300}, {300, 300}, {200, 100}};
  cv::fillConvexPoly(mask, triangle, cv::Scalar(255));
  const QuadFitResult tri = FitQuads(mask);
  EXPECT_TRUE(tri.quads.empty());
  EXPECT_EQ(tri.rejected_not_quad, 1);
}

}  // namespace
}  // namespace yardstick
