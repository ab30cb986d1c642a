// The chart module's pure part (eval/plot_scale.cc): ticks, ranges, pixel mapping, box
// statistics, palette.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "eval/plot_canvas.h"

namespace yardstick {
namespace {

TEST(PlotScaleTest, NiceStepIsOneTwoOrFiveTimesAPowerOfTen) {
  EXPECT_DOUBLE_EQ(NiceStep(1.0, 5), 0.2);
  EXPECT_DOUBLE_EQ(NiceStep(10.0, 5), 2.0);
  EXPECT_DOUBLE_EQ(NiceStep(0.37, 6), 0.05);
  EXPECT_DOUBLE_EQ(NiceStep(7.0, 7), 1.0);
  EXPECT_DOUBLE_EQ(NiceStep(900.0, 2), 500.0);
  EXPECT_DOUBLE_EQ(NiceStep(0.0, 5), 1.0);  // degenerate span
}

TEST(PlotScaleTest, LinearTicksAreMultiplesOfTheStepInsideTheRange) {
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

TEST(PlotScaleTest, LogTicksChooseMantissasByTheNumberOfDecades) {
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

TEST(PlotScaleTest, FormatTick) {
  EXPECT_EQ(FormatTick(0.05, 0.05), "0.05");
  EXPECT_EQ(FormatTick(2.0, 0.5), "2.0");
  EXPECT_EQ(FormatTick(1500.0, 500.0), "1500");
  EXPECT_EQ(FormatTick(-1e-17, 0.1), "0.0");
  EXPECT_EQ(FormatTick(1e-5, 1e-5), "1e-05");
  EXPECT_EQ(FormatTick(2e7, 1e7), "2e+07");
}

TEST(PlotScaleTest, AutoRangePadsIncludesZeroAndHandlesDegenerateData) {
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

TEST(PlotScaleTest, MapToPixelLinearAndLog) {
  EXPECT_DOUBLE_EQ(MapToPixel(5.0, {0.0, 10.0}, AxisScale::kLinear, 100.0, 300.0), 200.0);
  EXPECT_DOUBLE_EQ(MapToPixel(0.0, {0.0, 10.0}, AxisScale::kLinear, 500.0, 100.0), 500.0);  // y runs up
  EXPECT_NEAR(MapToPixel(0.1, {0.01, 1.0}, AxisScale::kLog10, 0.0, 100.0), 50.0, 1e-9);
  EXPECT_TRUE(std::isnan(MapToPixel(0.0, {0.01, 1.0}, AxisScale::kLog10, 0.0, 100.0)));
}

TEST(PlotScaleTest, BoxOfUsesTukeyWhiskers) {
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

TEST(PlotScaleTest, PaletteCyclesThroughDistinctColours) {
  EXPECT_EQ(PaletteColour(0), (Rgb{0, 114, 178}));
  EXPECT_EQ(PaletteColour(6), PaletteColour(0));
  EXPECT_FALSE(PaletteColour(0) == PaletteColour(1));
}

}  // namespace
}  // namespace yardstick
