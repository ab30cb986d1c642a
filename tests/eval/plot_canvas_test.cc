// The chart module: tick and scale math as pure functions, and rendered charts read back.
#include "eval/plot_canvas.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

namespace yardstick {
namespace {

TEST(PlotTicks, NiceStepIsOneTwoOrFiveTimesAPowerOfTen) {
  EXPECT_DOUBLE_EQ(NiceStep(1.0, 5), 0.2);
  EXPECT_DOUBLE_EQ(NiceStep(10.0, 5), 2.0);
  EXPECT_DOUBLE_EQ(NiceStep(0.37, 6), 0.05);
  EXPECT_DOUBLE_EQ(NiceStep(7.0, 7), 1.0);
  EXPECT_DOUBLE_EQ(NiceStep(900.0, 2), 500.0);
  EXPECT_DOUBLE_EQ(NiceStep(0.0, 5), 1.0);  // degenerate span
}

TEST(PlotTicks, LinearTicksAreMultiplesOfTheStepInsideTheRange) {
  const AxisTicks t = LinearTicks(0.0, 1.0, 5);
  ASSERT_EQ(t.values.size(), 6u);
  for (size_t i = 0; i < t.values.size(); ++i) EXPECT_NEAR(t.values[i], 0.2 * i, 1e-12);
  EXPECT_EQ(t.labels.front(), "0.0");
  EXPECT_EQ(t.labels[1], "0.2");
  EXPECT_EQ(t.labels.back(), "1.0");

  const AxisTicks s = LinearTicks(-0.03, 0.07, 5);
  ASSERT_EQ(s.values.size(), 5u);  // -0.02 .. 0.06 by 0.02
  EXPECT_NEAR(s.values.front(), -0.02, 1e-12);
  EXPECT_EQ(s.labels[1], "0.00");  // never "-0.00"
  EXPECT_EQ(s.labels.back(), "0.06");

  const AxisTicks big = LinearTicks(0.0, 300.0, 6);
  EXPECT_EQ(big.labels[1], "50");
  EXPECT_TRUE(LinearTicks(1.0, 1.0, 5).values.empty());
}

TEST(PlotTicks, LogTicksChooseMantissasByTheNumberOfDecades) {
  const AxisTicks decades = LogTicks(0.001, 10.0);
  ASSERT_EQ(decades.values.size(), 5u);
  EXPECT_EQ(decades.labels, (std::vector<std::string>{"0.001", "0.01", "0.1", "1", "10"}));

  const AxisTicks some = LogTicks(0.003, 0.08);  // 1.4 decades: 1, 2, 5
  EXPECT_EQ(some.labels, (std::vector<std::string>{"0.005", "0.01", "0.02", "0.05"}));

  const AxisTicks all = LogTicks(0.15, 0.95);  // under a decade: every mantissa
  EXPECT_EQ(all.labels, (std::vector<std::string>{"0.2", "0.3", "0.4", "0.5", "0.6", "0.7", "0.8", "0.9"}));

  const AxisTicks narrow = LogTicks(0.0031, 0.0038);  // no two mantissas inside: linear ticks
  EXPECT_GE(narrow.values.size(), 2u);
  for (double v : narrow.values) EXPECT_TRUE(v >= 0.0031 && v <= 0.0038) << v;

  const AxisTicks wide = LogTicks(1e-12, 1e3);  // 15 decades: every third
  for (double v : wide.values) EXPECT_EQ(static_cast<int>(std::lround(std::log10(v))) % 3, 0) << v;
  EXPECT_LE(wide.values.size(), 7u);

  EXPECT_TRUE(LogTicks(0.0, 1.0).values.empty());
}

TEST(PlotTicks, FormatTick) {
  EXPECT_EQ(FormatTick(0.05, 0.05), "0.05");
  EXPECT_EQ(FormatTick(2.0, 0.5), "2.0");
  EXPECT_EQ(FormatTick(1500.0, 500.0), "1500");
  EXPECT_EQ(FormatTick(-1e-17, 0.1), "0.0");
  EXPECT_EQ(FormatTick(1e-5, 1e-5), "1e-05");
  EXPECT_EQ(FormatTick(2e7, 1e7), "2e+07");
}

TEST(PlotScale, AutoRangePadsIncludesZeroAndHandlesDegenerateData) {
  AxisRange r = AutoRange({1.0, 3.0}, AxisScale::kLinear);
  EXPECT_NEAR(r.lo, 0.9, 1e-12);
  EXPECT_NEAR(r.hi, 3.1, 1e-12);
  r = AutoRange({1.0, 3.0}, AxisScale::kLinear, true);
  EXPECT_EQ(r.lo, 0.0);  // pinned at zero, no padding below
  EXPECT_NEAR(r.hi, 3.15, 1e-12);
  r = AutoRange({2.0}, AxisScale::kLinear);
  EXPECT_NEAR(r.lo, 1.8, 1e-12);
  EXPECT_NEAR(r.hi, 2.2, 1e-12);
  r = AutoRange({0.01, 1.0, -5.0, 0.0}, AxisScale::kLog10);  // non-positive values ignored
  EXPECT_NEAR(std::log10(r.lo), -2.1, 1e-12);
  EXPECT_NEAR(std::log10(r.hi), 0.1, 1e-12);
  r = AutoRange({}, AxisScale::kLinear);
  EXPECT_EQ(r.lo, 0.0);
  EXPECT_EQ(r.hi, 1.0);
  r = AutoRange({NAN, INFINITY}, AxisScale::kLog10);
  EXPECT_DOUBLE_EQ(r.lo, 0.1);
  EXPECT_DOUBLE_EQ(r.hi, 1.0);
}

TEST(PlotScale, MapToPixelLinearAndLog) {
  EXPECT_DOUBLE_EQ(MapToPixel(5.0, {0.0, 10.0}, AxisScale::kLinear, 100.0, 300.0), 200.0);
  EXPECT_DOUBLE_EQ(MapToPixel(0.0, {0.0, 10.0}, AxisScale::kLinear, 500.0, 100.0), 500.0);  // y runs up
  EXPECT_NEAR(MapToPixel(0.1, {0.01, 1.0}, AxisScale::kLog10, 0.0, 100.0), 50.0, 1e-9);
  EXPECT_TRUE(std::isnan(MapToPixel(0.0, {0.01, 1.0}, AxisScale::kLog10, 0.0, 100.0)));
}

TEST(PlotScale, BoxOfUsesTukeyWhiskers) {
  const ChartBox box = BoxOf({9, 1, 2, 3, 4, 5, 6, 7, 8, 100}, 2.0, 0.5, PaletteColour(0));
  EXPECT_DOUBLE_EQ(box.q1, 3.25);
  EXPECT_DOUBLE_EQ(box.median, 5.5);
  EXPECT_DOUBLE_EQ(box.q3, 7.75);
  EXPECT_DOUBLE_EQ(box.whisker_low, 1.0);
  EXPECT_DOUBLE_EQ(box.whisker_high, 9.0);  // 100 is beyond q3 + 1.5 IQR = 14.5
  EXPECT_DOUBLE_EQ(box.x, 2.0);
  const ChartBox empty = BoxOf({}, 0.0, 0.5, PaletteColour(0));
  EXPECT_EQ(empty.median, 0.0);
}

TEST(PlotPalette, CyclesThroughDistinctColours) {
  EXPECT_EQ(PaletteColour(0), (Rgb{0, 114, 178}));
  EXPECT_EQ(PaletteColour(6), PaletteColour(0));
  EXPECT_FALSE(PaletteColour(0) == PaletteColour(1));
}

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

TEST(RenderChart, IsAPngOfTheSizeAskedWithTheDataWhereTheyBelong) {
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

TEST(RenderChart, SameChartSameBytes) {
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

TEST(RenderChart, EmptyPanelsAndOddDataNeverCrash) {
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

TEST(RenderChart, RejectsBadDescriptions) {
  Chart chart = OnePoint(0.5, 0.5, PaletteColour(0));
  chart.panels[0].series[0].y.push_back(1.0);
  EXPECT_THROW(RenderChartPng(chart), std::invalid_argument);
  Chart tiny;
  tiny.width = 20;
  EXPECT_THROW(RenderChartPng(tiny), std::invalid_argument);
}

}  // namespace
}  // namespace yardstick
