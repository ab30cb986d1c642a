#pragma once

// A small chart renderer for the report plots: a chart description in, PNG bytes out. Drawn
// with OpenCV's primitives (anti-aliased lines, circles, Hershey text) into an in-memory image
// and encoded by core/image_io.h, so a plot needs no display, no subprocess and no extra
// dependency, and the same description gives the same bytes (plots are part of the
// byte-identical report). The tick and scale math is exposed as pure functions for tests.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace yardstick {

struct Rgb {
  uint8_t r = 0, g = 0, b = 0;
};
bool operator==(const Rgb& a, const Rgb& b);

// Okabe & Ito's colour-blind-safe palette, without its yellow and black (too light and too
// like the text): blue, vermillion, bluish green, orange, reddish purple, sky blue; cycles.
Rgb PaletteColour(int index);
inline constexpr Rgb kBlack{0, 0, 0};
inline constexpr Rgb kGrey{120, 120, 120};

enum class AxisScale { kLinear, kLog10 };

// ---- Scale and tick math (pure) ----

// A step of 1, 2 or 5 x 10^k giving about `target` intervals over `span` (> 0).
double NiceStep(double span, int target);

struct AxisTicks {
  std::vector<double> values;  // inside [lo, hi], increasing
  std::vector<std::string> labels;
};
// Multiples of NiceStep(hi - lo, target) inside [lo, hi].
AxisTicks LinearTicks(double lo, double hi, int target = 6);
// For 0 < lo < hi: powers of ten; with 2 and 5 x 10^k when the range spans under ~2.5 decades,
// every mantissa 1-9 under one decade; every n-th decade over ~8 decades; LinearTicks when
// fewer than three of those fall inside.
AxisTicks LogTicks(double lo, double hi);
// Tick text with as many decimals as `step` needs: 0.05 -> "0.05", 1e-5 -> "1e-05", never "-0".
std::string FormatTick(double value, double step);

struct AxisRange {
  double lo = 0.0, hi = 1.0;
};
// The drawn range of data [min, max]: padded by `pad` of the span on each side (in log10 space
// for kLog10, where non-positive values are ignored), widened to include zero when asked,
// and made non-empty for a single value. An empty or non-finite input gives [0, 1] ([0.1, 1] log).
AxisRange AutoRange(const std::vector<double>& values, AxisScale scale, bool include_zero = false, double pad = 0.05);

// Position of `value` on an axis drawn from pixel p0 (at lo) to p1 (at hi).
double MapToPixel(double value, const AxisRange& range, AxisScale scale, double p0, double p1);

// ---- Chart description ----

struct ChartAxis {
  std::string label;  // with its unit, e.g. "error (m)"
  AxisScale scale = AxisScale::kLinear;
  std::optional<double> min, max;  // automatic (AutoRange over the panel's data) when unset
  bool include_zero = false;
  // When not empty: these ticks instead of automatic ones (categorical axes, grid values).
  // A label may hold '\n' for a second line.
  std::vector<double> tick_values;
  std::vector<std::string> tick_labels;
};

enum class MarkerShape { kNone, kCircle, kSquare, kDiamond, kTriangle };

struct ChartSeries {
  std::string name;  // legend entry; empty: not in the legend
  Rgb colour = {0, 114, 178};
  std::vector<double> x, y;
  std::vector<double> y_low, y_high;  // error bars: empty, or one per point
  bool line = false;                  // join the points in order
  double line_width = 2.0;            // pixels
  MarkerShape marker = MarkerShape::kCircle;
  double marker_radius = 4.0;  // pixels
  bool filled = true;
  double opacity = 1.0;  // < 1 blends each marker (dense scatters show density)
  // Points outside the axis range are drawn on the frame's edge, hollow, instead of clipped.
  bool clamp_to_frame = false;
};

// A box and whiskers at x: the box spans q1-q3 with a line at the median.
struct ChartBox {
  double x = 0.0;
  double width = 0.6;  // data units
  double q1 = 0.0, median = 0.0, q3 = 0.0, whisker_low = 0.0, whisker_high = 0.0;
  Rgb colour = {0, 114, 178};
};

// kBest: the corner where the legend covers the fewest drawn data (ties in the order listed).
enum class LegendCorner { kBest, kTopRight, kTopLeft, kBottomRight, kBottomLeft, kNone };

struct ChartPanel {
  std::string title;
  ChartAxis x, y;
  bool equal_aspect = false;        // the same metres per pixel on both axes (maps, top views)
  std::vector<ChartBox> boxes;      // under the series
  std::vector<ChartSeries> series;  // in order, later on top
  LegendCorner legend = LegendCorner::kBest;
  std::string note;  // small grey text under the panel title
};

struct Chart {
  std::string title;
  std::string subtitle;  // one line, grey
  int width = 1200, height = 800;
  int columns = 0;  // panels per row; 0 = all in one row
  // One legend row under the titles for the named series of all panels (each name once)
  // instead of a legend inside each panel: for panels that show the same series.
  bool shared_legend = false;
  std::vector<ChartPanel> panels;
};

// The chart as an 8-bit RGB PNG of width x height. Throws std::invalid_argument for a size
// under 200 x 150 or series whose arrays disagree in length.
std::vector<uint8_t> RenderChartPng(const Chart& chart);

// Box statistics of `values` (Tukey: whiskers at the furthest values within 1.5 IQR of the box;
// quartiles by linear interpolation). Empty values give an all-zero box.
ChartBox BoxOf(std::vector<double> values, double x, double width, Rgb colour);

}  // namespace yardstick
