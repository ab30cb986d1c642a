// Rendered charts read back: size, background, data where they belong, same bytes for the same
// chart, odd data and bad descriptions (the pure scale math: plot_scale_test.cc).
#include "eval/plot_canvas.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

namespace yardstick {
namespace {

cv::Mat Decode(const std::vector<uint8_t>& png) {
  return cv::imdecode(cv::Mat(1, static_cast<int>(png.size()), CV_8UC1, const_cast<uint8_t*>(png.data())),
                      cv::IMREAD_COLOR);
}

// Pixels close to the series colour (BGR) in a region.
int CountColour(const cv::Mat& image, const cv::Rect& region, const Rgb& c) {
  int n = 0;
  for (int y = region.y; y < region.y + region.height; ++y) {
    for (int x = region.x; x < region.x + region.width; ++x) {
      const cv::Vec3b p = image.at<cv::Vec3b>(y, x);
      if (std::abs(p[0] - c.b) < 30 && std::abs(p[1] - c.g) < 30 && std::abs(p[2] - c.r) < 30) ++n;
    }
  }
  return n;
}

Chart OnePoint(double x, double y, const Rgb& colour) {
  Chart chart;
  chart.title = "one point";
  chart.width = 600;
  chart.height = 400;
  ChartPanel panel;
  panel.x.label = "x (m)";
  panel.y.label = "y (m)";
  panel.x.min = panel.y.min = 0.0;
  panel.x.max = panel.y.max = 1.0;
  ChartSeries s;
  s.colour = colour;
  s.marker = MarkerShape::kSquare;
  s.marker_radius = 12;
  s.x = {x};
  s.y = {y};
  panel.series = {s};
  chart.panels = {panel};
  return chart;
}

TEST(PlotCanvasTest, IsAPngOfTheSizeAskedWithTheDataWhereTheyBelong) {
  const Rgb colour = PaletteColour(1);
  const std::vector<uint8_t> low_left = RenderChartPng(OnePoint(0.15, 0.15, colour));
  const std::vector<uint8_t> high_right = RenderChartPng(OnePoint(0.85, 0.85, colour));
  ASSERT_GT(low_left.size(), 8u);
  EXPECT_EQ(std::vector<uint8_t>(low_left.begin(), low_left.begin() + 4), (std::vector<uint8_t>{0x89, 'P', 'N', 'G'}));
  const cv::Mat a = Decode(low_left), b = Decode(high_right);
  ASSERT_EQ(a.cols, 600);
  ASSERT_EQ(a.rows, 400);
  // White background at the corners.
  EXPECT_EQ(a.at<cv::Vec3b>(0, 0), cv::Vec3b(255, 255, 255));
  EXPECT_EQ(a.at<cv::Vec3b>(399, 599), cv::Vec3b(255, 255, 255));
  const cv::Rect lower_left(0, 200, 300, 200), upper_right(300, 0, 300, 200);
  EXPECT_GT(CountColour(a, lower_left, colour), 200);  // a 24 px square
  EXPECT_EQ(CountColour(a, upper_right, colour), 0);
  EXPECT_GT(CountColour(b, upper_right, colour), 200);
  EXPECT_EQ(CountColour(b, lower_left, colour), 0);
}

TEST(PlotCanvasTest, SameChartSameBytes) {
  Chart chart = OnePoint(0.5, 0.5, PaletteColour(0));
  ChartSeries line;
  line.name = "a line";
  line.line = true;
  line.x = {0.0, 0.5, 1.0};
  line.y = {0.2, 0.9, 0.4};
  line.y_low = {0.1, 0.8, 0.3};
  line.y_high = {0.3, 1.0, 0.5};
  line.opacity = 0.4;
  chart.panels[0].series.push_back(line);
  chart.panels[0].boxes.push_back(BoxOf({0.2, 0.3, 0.5, 0.6}, 0.3, 0.1, PaletteColour(2)));
  chart.panels.push_back(chart.panels[0]);
  chart.panels[1].y.scale = AxisScale::kLog10;
  chart.panels[1].y.min = 0.01;
  EXPECT_EQ(RenderChartPng(chart), RenderChartPng(chart));
}

TEST(PlotCanvasTest, EmptyPanelsAndOddDataNeverCrash) {
  Chart chart;
  chart.panels.resize(3);
  chart.panels[1].y.scale = AxisScale::kLog10;
  ChartSeries s;
  s.x = {0.0, 1.0, NAN, 2.0};
  s.y = {-1.0, 0.0, 1.0, INFINITY};
  s.line = true;
  chart.panels[1].series = {s};
  chart.panels[2].equal_aspect = true;
  chart.panels[2].series = {s};
  const cv::Mat image = Decode(RenderChartPng(chart));
  EXPECT_EQ(image.cols, 1200);
  EXPECT_EQ(image.rows, 800);
}

TEST(PlotCanvasTest, RejectsBadDescriptions) {
  Chart chart = OnePoint(0.5, 0.5, PaletteColour(0));
  chart.panels[0].series[0].y.push_back(1.0);
  EXPECT_THROW(RenderChartPng(chart), std::invalid_argument);
  Chart tiny;
  tiny.width = 20;
  EXPECT_THROW(RenderChartPng(tiny), std::invalid_argument);
}

}  // namespace
}  // namespace yardstick
