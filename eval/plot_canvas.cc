#include "eval/plot_canvas.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "core/image_io.h"
#include "core/statistics.h"

namespace yardstick {

bool operator==(const Rgb& a, const Rgb& b) { return a.r == b.r && a.g == b.g && a.b == b.b; }

Rgb PaletteColour(int index) {
  static constexpr Rgb kPalette[] = {
      {0, 114, 178},    // blue
      {213, 94, 0},     // vermillion
      {0, 158, 115},    // bluish green
      {230, 159, 0},    // orange
      {204, 121, 167},  // reddish purple
      {86, 180, 233},   // sky blue
  };
  constexpr int n = sizeof(kPalette) / sizeof(kPalette[0]);
  return kPalette[((index % n) + n) % n];
}

// ---- Scale and tick math ----

double NiceStep(double span, int target) {
  if (!(span > 0.0) || !std::isfinite(span)) return 1.0;
  const double raw = span / std::max(1, target);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double norm = raw / magnitude;
  const double nice = norm < 1.5 ? 1.0 : norm < 3.5 ? 2.0 : norm < 7.5 ? 5.0 : 10.0;
  return nice * magnitude;
}

std::string FormatTick(double value, double step) {
  char text[64];
  const double a = std::fabs(value), s = std::fabs(step);
  // The step decides (a value within rounding of zero on a 0.1 grid is "0.0"); without one, the value.
  const double scale = s > 0.0 && std::isfinite(s) ? s : a;
  if (value != 0.0 && (a >= 1e6 || scale < 1e-4)) {
    std::snprintf(text, sizeof(text), "%.0e", value);
    if (std::fabs(std::strtod(text, nullptr) - value) > 1e-9 * a) std::snprintf(text, sizeof(text), "%.1e", value);
    return text;
  }
  int decimals = 0;
  if (s > 0.0 && std::isfinite(s)) decimals = std::clamp(static_cast<int>(std::ceil(-std::log10(s) - 1e-9)), 0, 10);
  std::snprintf(text, sizeof(text), "%.*f", decimals, value);
  std::string out = text;
  if (out[0] == '-' && out.find_first_not_of("-0.") == std::string::npos) out.erase(0, 1);
  return out;
}

AxisTicks LinearTicks(double lo, double hi, int target) {
  AxisTicks ticks;
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) return ticks;
  const double step = NiceStep(hi - lo, target);
  const double first = std::ceil(lo / step - 1e-9);
  for (double k = first;; k += 1.0) {
    double v = k * step;
    if (v > hi + 1e-9 * step) break;
    if (std::fabs(v) < 1e-12 * step) v = 0.0;
    ticks.values.push_back(v);
    ticks.labels.push_back(FormatTick(v, step));
    if (ticks.values.size() > 1000) break;
  }
  return ticks;
}

AxisTicks LogTicks(double lo, double hi) {
  AxisTicks ticks;
  if (!(lo > 0.0) || !(hi > lo) || !std::isfinite(hi)) return ticks;
  const double decades = std::log10(hi / lo);
  const int e0 = static_cast<int>(std::floor(std::log10(lo))) - 1;
  const int e1 = static_cast<int>(std::ceil(std::log10(hi))) + 1;
  std::vector<int> mantissas = {1};
  int every = 1;
  if (decades > 8.0) {
    every = static_cast<int>(std::ceil(decades / 6.0));
  } else if (decades < 1.0) {
    mantissas = {1, 2, 3, 4, 5, 6, 7, 8, 9};
  } else if (decades < 2.5) {
    mantissas = {1, 2, 5};
  }
  for (int e = e0; e <= e1; ++e) {
    if (e % every != 0) continue;
    const double power = std::pow(10.0, e);
    for (const int m : mantissas) {
      const double v = m * power;
      if (v < lo * (1 - 1e-9) || v > hi * (1 + 1e-9)) continue;
      ticks.values.push_back(v);
      ticks.labels.push_back(FormatTick(v, power));
    }
  }
  // Under three mantissas inside the range: linear ticks (still placed on the log axis) say more.
  if (ticks.values.size() < 3) return LinearTicks(lo, hi, 4);
  return ticks;
}

AxisRange AutoRange(const std::vector<double>& values, AxisScale scale, bool include_zero, double pad) {
  const bool log = scale == AxisScale::kLog10;
  double mn = std::numeric_limits<double>::infinity(), mx = -mn;
  for (const double v : values) {
    if (!std::isfinite(v) || (log && !(v > 0.0))) continue;
    const double t = log ? std::log10(v) : v;
    mn = std::min(mn, t);
    mx = std::max(mx, t);
  }
  if (!(mn <= mx)) return log ? AxisRange{0.1, 1.0} : AxisRange{0.0, 1.0};
  bool pin_lo = false, pin_hi = false;
  if (include_zero && !log) {
    if (mn >= 0.0) pin_lo = true;
    if (mx <= 0.0) pin_hi = true;
    mn = std::min(mn, 0.0);
    mx = std::max(mx, 0.0);
  }
  if (mx == mn) {
    const double half = log ? 0.25 : (mn != 0.0 ? std::fabs(mn) * 0.1 : 0.5);
    if (!pin_lo) mn -= half;
    if (!pin_hi) mx += half;
    if (pin_lo && pin_hi) mx += half;
  } else {
    const double span = mx - mn;
    if (!pin_lo) mn -= pad * span;
    if (!pin_hi) mx += pad * span;
  }
  return log ? AxisRange{std::pow(10.0, mn), std::pow(10.0, mx)} : AxisRange{mn, mx};
}

double MapToPixel(double value, const AxisRange& range, AxisScale scale, double p0, double p1) {
  double t;
  if (scale == AxisScale::kLog10) {
    if (!(value > 0.0)) return std::numeric_limits<double>::quiet_NaN();
    t = (std::log10(value) - std::log10(range.lo)) / (std::log10(range.hi) - std::log10(range.lo));
  } else {
    t = (value - range.lo) / (range.hi - range.lo);
  }
  return p0 + t * (p1 - p0);
}

ChartBox BoxOf(std::vector<double> values, double x, double width, Rgb colour) {
  ChartBox box;
  box.x = x;
  box.width = width;
  box.colour = colour;
  values.erase(std::remove_if(values.begin(), values.end(), [](double v) { return !std::isfinite(v); }), values.end());
  if (values.empty()) return box;
  std::sort(values.begin(), values.end());
  box.q1 = Quantile(values, 0.25);
  box.median = Quantile(values, 0.5);
  box.q3 = Quantile(values, 0.75);
  const double iqr = box.q3 - box.q1;
  box.whisker_low = box.q1;
  box.whisker_high = box.q3;
  for (const double v : values) {
    if (v >= box.q1 - 1.5 * iqr) {
      box.whisker_low = std::min(v, box.q1);
      break;
    }
  }
  for (auto it = values.rbegin(); it != values.rend(); ++it) {
    if (*it <= box.q3 + 1.5 * iqr) {
      box.whisker_high = std::max(*it, box.q3);
      break;
    }
  }
  return box;
}

// ---- Drawing ----

namespace {

constexpr int kShift = 4;  // sub-pixel bits for OpenCV's drawing functions
constexpr double kOne = 1 << kShift;
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
const cv::Scalar kWhite(255, 255, 255);
const cv::Scalar kGridColour(228, 228, 228);
const cv::Scalar kMinorGridColour(242, 242, 242);
const cv::Scalar kFrameColour(150, 150, 150);
const cv::Scalar kTickText(70, 70, 70);
const cv::Scalar kLabelText(30, 30, 30);
const cv::Scalar kNoteText(110, 110, 110);

struct TextStyle {
  double scale = 0.5;
  int thickness = 1;
  cv::Scalar colour = kTickText;
};
const TextStyle kTitleStyle{0.85, 2, cv::Scalar(20, 20, 20)};
const TextStyle kSubtitleStyle{0.52, 1, kNoteText};
const TextStyle kPanelTitleStyle{0.62, 2, cv::Scalar(30, 30, 30)};
const TextStyle kNoteStyle{0.46, 1, kNoteText};
const TextStyle kTickStyle{0.48, 1, kTickText};
const TextStyle kAxisLabelStyle{0.56, 1, kLabelText};
const TextStyle kLegendStyle{0.48, 1, kLabelText};

cv::Scalar Bgr(const Rgb& c) { return cv::Scalar(c.b, c.g, c.r); }
cv::Scalar Tint(const Rgb& c, double amount) {  // towards white
  return cv::Scalar(c.b + (255 - c.b) * amount, c.g + (255 - c.g) * amount, c.r + (255 - c.r) * amount);
}
cv::Point Fixed(double x, double y) {
  return cv::Point(static_cast<int>(std::lround(x * kOne)), static_cast<int>(std::lround(y * kOne)));
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::stringstream in(text);
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  if (lines.empty()) lines.push_back("");
  return lines;
}

int LineHeight(const TextStyle& s) {
  int baseline = 0;
  const cv::Size size = cv::getTextSize("Ag", kFont, s.scale, s.thickness, &baseline);
  return size.height + baseline + 4;
}

cv::Size TextSize(const std::string& text, const TextStyle& s) {
  int width = 0;
  const std::vector<std::string> lines = Lines(text);
  for (const std::string& line : lines) {
    int baseline = 0;
    width = std::max(width, cv::getTextSize(line, kFont, s.scale, s.thickness, &baseline).width);
  }
  return cv::Size(width, LineHeight(s) * static_cast<int>(lines.size()));
}

// Breaks `text` at spaces into lines no wider than `max_width` pixels (a longer word stays whole).
std::string WrapText(const std::string& text, const TextStyle& s, double max_width) {
  std::string out, line;
  std::stringstream words(text);
  std::string word;
  while (words >> word) {
    const std::string candidate = line.empty() ? word : line + " " + word;
    if (!line.empty() && TextSize(candidate, s).width > max_width) {
      out += (out.empty() ? "" : "\n") + line;
      line = word;
    } else {
      line = candidate;
    }
  }
  if (!line.empty()) out += (out.empty() ? "" : "\n") + line;
  return out;
}

enum class HAlign { kLeft, kCentre, kRight };
enum class VAlign { kTop, kMiddle, kBottom };

// Text (possibly several lines) anchored at (x, y).
void DrawText(cv::Mat& image, const std::string& text, double x, double y, const TextStyle& s, HAlign h, VAlign v) {
  const std::vector<std::string> lines = Lines(text);
  const int line_height = LineHeight(s);
  const int total = line_height * static_cast<int>(lines.size());
  double top = v == VAlign::kTop ? y : v == VAlign::kMiddle ? y - total / 2.0 : y - total;
  for (const std::string& line : lines) {
    int baseline = 0;
    const cv::Size size = cv::getTextSize(line, kFont, s.scale, s.thickness, &baseline);
    const double left = h == HAlign::kLeft ? x : h == HAlign::kCentre ? x - size.width / 2.0 : x - size.width;
    cv::putText(image, line,
                cv::Point(static_cast<int>(std::lround(left)), static_cast<int>(std::lround(top + size.height + 2))),
                kFont, s.scale, s.colour, s.thickness, cv::LINE_AA);
    top += line_height;
  }
}

// Text turned 90 degrees counter-clockwise (reads bottom to top), centred at (x, y); drawn
// upright on a white tile, rotated, then copied onto the white margin.
void DrawTextVertical(cv::Mat& image, const std::string& text, double x, double y, const TextStyle& s) {
  const cv::Size size = TextSize(text, s);
  if (size.width <= 0) return;
  cv::Mat tile(size.height + 4, size.width + 4, CV_8UC3, kWhite);
  DrawText(tile, text, tile.cols / 2.0, tile.rows / 2.0, s, HAlign::kCentre, VAlign::kMiddle);
  cv::Mat turned;
  cv::rotate(tile, turned, cv::ROTATE_90_COUNTERCLOCKWISE);
  cv::Rect at(static_cast<int>(std::lround(x - turned.cols / 2.0)),
              static_cast<int>(std::lround(y - turned.rows / 2.0)), turned.cols, turned.rows);
  const cv::Rect clipped = at & cv::Rect(0, 0, image.cols, image.rows);
  if (clipped.empty()) return;
  turned(cv::Rect(clipped.x - at.x, clipped.y - at.y, clipped.width, clipped.height)).copyTo(image(clipped));
}

void DrawMarker(cv::Mat& image, MarkerShape shape, double x, double y, double r, const cv::Scalar& colour,
                bool filled) {
  const int thickness = filled ? cv::FILLED : 2;
  switch (shape) {
    case MarkerShape::kNone:
      return;
    case MarkerShape::kCircle:
      cv::circle(image, Fixed(x, y), static_cast<int>(std::lround(r * kOne)), colour, thickness, cv::LINE_AA, kShift);
      return;
    case MarkerShape::kSquare:
    case MarkerShape::kDiamond:
    case MarkerShape::kTriangle: {
      std::vector<cv::Point> pts;
      if (shape == MarkerShape::kSquare) {
        const double h = r * 0.85;
        pts = {Fixed(x - h, y - h), Fixed(x + h, y - h), Fixed(x + h, y + h), Fixed(x - h, y + h)};
      } else if (shape == MarkerShape::kDiamond) {
        const double h = r * 1.2;
        pts = {Fixed(x, y - h), Fixed(x + h, y), Fixed(x, y + h), Fixed(x - h, y)};
      } else {
        const double h = r * 1.15;
        pts = {Fixed(x, y - h), Fixed(x + h, y + h * 0.75), Fixed(x - h, y + h * 0.75)};
      }
      if (filled) {
        cv::fillConvexPoly(image, pts, colour, cv::LINE_AA, kShift);
      } else {
        cv::polylines(image, pts, true, colour, 2, cv::LINE_AA, kShift);
      }
      return;
    }
  }
}

// A marker blended at `opacity` over what is already drawn.
void DrawMarkerBlended(cv::Mat& image, MarkerShape shape, double x, double y, double r, const cv::Scalar& colour,
                       bool filled, double opacity) {
  if (opacity >= 1.0) {
    DrawMarker(image, shape, x, y, r, colour, filled);
    return;
  }
  const int reach = static_cast<int>(std::ceil(r * 1.3)) + 3;
  const cv::Rect box = cv::Rect(static_cast<int>(std::floor(x)) - reach, static_cast<int>(std::floor(y)) - reach,
                                2 * reach + 2, 2 * reach + 2) &
                       cv::Rect(0, 0, image.cols, image.rows);
  if (box.empty()) return;
  cv::Mat roi = image(box);
  cv::Mat drawn = roi.clone();
  DrawMarker(drawn, shape, x - box.x, y - box.y, r, colour, filled);
  cv::addWeighted(drawn, opacity, roi, 1.0 - opacity, 0.0, roi);
}

struct Rect2 {
  double left = 0, top = 0, right = 0, bottom = 0;
  double width() const { return right - left; }
  double height() const { return bottom - top; }
};

struct ResolvedAxis {
  AxisRange range;
  AxisScale scale = AxisScale::kLinear;
  AxisTicks ticks;
  bool minor_log_grid = false;  // decades only: faint lines at 2..9
};

void CollectData(const ChartPanel& panel, std::vector<double>& xs, std::vector<double>& ys) {
  for (const ChartSeries& s : panel.series) {
    xs.insert(xs.end(), s.x.begin(), s.x.end());
    ys.insert(ys.end(), s.y.begin(), s.y.end());
    ys.insert(ys.end(), s.y_low.begin(), s.y_low.end());
    ys.insert(ys.end(), s.y_high.begin(), s.y_high.end());
  }
  for (const ChartBox& b : panel.boxes) {
    xs.push_back(b.x - b.width / 2);
    xs.push_back(b.x + b.width / 2);
    ys.push_back(b.whisker_low);
    ys.push_back(b.whisker_high);
  }
}

AxisRange RangeOf(const ChartAxis& axis, std::vector<double> data) {
  data.insert(data.end(), axis.tick_values.begin(), axis.tick_values.end());
  AxisRange range = AutoRange(data, axis.scale, axis.include_zero);
  if (axis.min) range.lo = *axis.min;
  if (axis.max) range.hi = *axis.max;
  if (!(range.hi > range.lo)) range.hi = range.lo + (axis.scale == AxisScale::kLog10 ? range.lo * 9 : 1.0);
  return range;
}

void ResolveTicks(const ChartAxis& axis, ResolvedAxis& out, double length_px, double px_per_tick) {
  out.scale = axis.scale;
  out.ticks = {};
  out.minor_log_grid = false;
  if (!axis.tick_values.empty()) {
    for (size_t i = 0; i < axis.tick_values.size(); ++i) {
      const double v = axis.tick_values[i];
      if (v < out.range.lo || v > out.range.hi) continue;
      out.ticks.values.push_back(v);
      out.ticks.labels.push_back(i < axis.tick_labels.size() ? axis.tick_labels[i] : FormatTick(v, v));
    }
    return;
  }
  if (axis.scale == AxisScale::kLog10) {
    out.ticks = LogTicks(out.range.lo, out.range.hi);
    const double decades = std::log10(out.range.hi / out.range.lo);
    out.minor_log_grid = decades >= 2.5 && decades <= 8.0;
  } else {
    out.ticks = LinearTicks(out.range.lo, out.range.hi, std::max(4, static_cast<int>(length_px / px_per_tick)));
  }
}

// Widens the range of the axis with more room so both map the same data units per pixel.
void EqualAspect(ResolvedAxis& x, ResolvedAxis& y, const Rect2& plot) {
  if (x.scale != AxisScale::kLinear || y.scale != AxisScale::kLinear) return;
  const double ux = (x.range.hi - x.range.lo) / plot.width();
  const double uy = (y.range.hi - y.range.lo) / plot.height();
  const double u = std::max(ux, uy);
  const auto widen = [u](AxisRange& r, double px) {
    const double centre = (r.lo + r.hi) / 2, half = u * px / 2;
    r = {centre - half, centre + half};
  };
  widen(x.range, plot.width());
  widen(y.range, plot.height());
}

// The sample (line, error bar, marker) and the name of a series, starting at x, centred on cy.
void DrawLegendEntry(cv::Mat& image, const ChartSeries& s, double sx, double cy) {
  const int sample = 30, pad = 8;
  if (s.line)
    cv::line(image, Fixed(sx, cy), Fixed(sx + sample, cy), Bgr(s.colour),
             std::max(1, static_cast<int>(std::lround(s.line_width))), cv::LINE_AA, kShift);
  if (!s.y_low.empty()) {
    cv::line(image, Fixed(sx + sample / 2.0, cy - 7), Fixed(sx + sample / 2.0, cy + 7), Bgr(s.colour), 1, cv::LINE_AA,
             kShift);
  }
  DrawMarkerBlended(image, s.marker, sx + sample / 2.0, cy, std::clamp(s.marker_radius, 3.0, 6.0), Bgr(s.colour),
                    s.filled, std::max(s.opacity, 0.6));
  DrawText(image, s.name, sx + sample + pad, cy, kLegendStyle, HAlign::kLeft, VAlign::kMiddle);
}

// `occupied`: image pixels where data were drawn, to place a kBest legend.
void DrawLegend(cv::Mat& image, const ChartPanel& panel, const Rect2& plot, const std::vector<cv::Point2d>& occupied) {
  if (panel.legend == LegendCorner::kNone) return;
  std::vector<const ChartSeries*> entries;
  for (const ChartSeries& s : panel.series) {
    if (!s.name.empty()) entries.push_back(&s);
  }
  if (entries.empty()) return;
  const int row = LineHeight(kLegendStyle) + 4, sample = 30, pad = 8;
  int text_width = 0;
  for (const ChartSeries* s : entries) text_width = std::max(text_width, TextSize(s->name, kLegendStyle).width);
  const double w = pad * 3 + sample + text_width, h = pad * 2 + row * static_cast<double>(entries.size()) - 4;
  const auto place = [&](LegendCorner corner) {
    const bool right = corner == LegendCorner::kTopRight || corner == LegendCorner::kBottomRight;
    const bool top = corner == LegendCorner::kTopRight || corner == LegendCorner::kTopLeft;
    return cv::Rect2d(right ? plot.right - 10 - w : plot.left + 10, top ? plot.top + 10 : plot.bottom - 10 - h, w, h);
  };
  LegendCorner corner = panel.legend;
  if (corner == LegendCorner::kBest) {
    size_t fewest = std::numeric_limits<size_t>::max();
    for (const LegendCorner c :
         {LegendCorner::kTopRight, LegendCorner::kTopLeft, LegendCorner::kBottomRight, LegendCorner::kBottomLeft}) {
      const cv::Rect2d r = place(c);
      const size_t covered = static_cast<size_t>(
          std::count_if(occupied.begin(), occupied.end(), [&](const cv::Point2d& p) { return r.contains(p); }));
      if (covered < fewest) {
        fewest = covered;
        corner = c;
      }
    }
  }
  const cv::Rect2d at = place(corner);
  const double left = at.x, y0 = at.y;
  const cv::Rect box(static_cast<int>(left), static_cast<int>(y0), static_cast<int>(w), static_cast<int>(h));
  cv::Mat roi = image(box & cv::Rect(0, 0, image.cols, image.rows));
  // Mostly opaque: the data under the legend stay faintly visible.
  cv::addWeighted(roi, 0.12, cv::Mat(roi.size(), roi.type(), kWhite), 0.88, 0.0, roi);
  cv::rectangle(image, box, kFrameColour, 1, cv::LINE_8);
  for (size_t i = 0; i < entries.size(); ++i) {
    DrawLegendEntry(image, *entries[i], left + pad, y0 + pad + row * (i + 0.5) - 2);
  }
}

// Width of a legend entry drawn by DrawLegendEntry.
double LegendEntryWidth(const ChartSeries& s) { return 30 + 8 + TextSize(s.name, kLegendStyle).width; }

void DrawPanel(cv::Mat& image, const ChartPanel& panel, const Rect2& cell, bool own_legend) {
  for (const ChartSeries& s : panel.series) {
    if (s.x.size() != s.y.size() || (!s.y_low.empty() && s.y_low.size() != s.x.size()) ||
        (!s.y_high.empty() && s.y_high.size() != s.x.size()) || s.y_low.size() != s.y_high.size()) {
      throw std::invalid_argument("chart series '" + s.name + "': x, y and error bars differ in length");
    }
  }
  std::vector<double> xs, ys;
  CollectData(panel, xs, ys);
  ResolvedAxis x, y;
  x.range = RangeOf(panel.x, xs);
  y.range = RangeOf(panel.y, ys);

  // Layout: title and note on top, y ticks and label at the left, x ticks and label below.
  const int title_h = panel.title.empty() ? 4 : LineHeight(kPanelTitleStyle) + 4;
  const std::string note = WrapText(panel.note, kNoteStyle, cell.right - cell.left - 20);
  const int note_h = note.empty() ? 0 : TextSize(note, kNoteStyle).height;
  int x_tick_lines = 1;
  for (const std::string& label : panel.x.tick_labels)
    x_tick_lines = std::max(x_tick_lines, static_cast<int>(Lines(label).size()));
  const int x_label_h = panel.x.label.empty() ? 0 : LineHeight(kAxisLabelStyle) + 4;
  const int y_label_w = panel.y.label.empty() ? 0 : LineHeight(kAxisLabelStyle) + 6;
  Rect2 plot;
  plot.top = cell.top + title_h + note_h + 8;
  plot.bottom = cell.bottom - (LineHeight(kTickStyle) * x_tick_lines + 8 + x_label_h + 4);
  plot.right = cell.right - 18;
  // The y tick labels decide the left margin; they depend on the range only (and equal aspect).
  plot.left = cell.left + y_label_w + 60;
  for (int pass = 0; pass < 2; ++pass) {
    if (panel.equal_aspect) {
      x.range = RangeOf(panel.x, xs);
      y.range = RangeOf(panel.y, ys);
      EqualAspect(x, y, plot);
    }
    ResolveTicks(panel.y, y, plot.height(), 60.0);
    int tick_w = 0;
    for (const std::string& label : y.ticks.labels) tick_w = std::max(tick_w, TextSize(label, kTickStyle).width);
    plot.left = cell.left + y_label_w + tick_w + 12;
  }
  ResolveTicks(panel.x, x, plot.width(), 100.0);
  if (plot.width() < 20 || plot.height() < 20) return;

  const auto px = [&](double v) { return MapToPixel(v, x.range, x.scale, plot.left, plot.right); };
  const auto py = [&](double v) { return MapToPixel(v, y.range, y.scale, plot.bottom, plot.top); };

  // Titles.
  if (!panel.title.empty())
    DrawText(image, panel.title, (plot.left + plot.right) / 2, cell.top + 2, kPanelTitleStyle, HAlign::kCentre,
             VAlign::kTop);
  if (!note.empty())
    DrawText(image, note, (plot.left + plot.right) / 2, cell.top + title_h + 2, kNoteStyle, HAlign::kCentre,
             VAlign::kTop);

  // Grid.
  const auto minor_log = [&](const ResolvedAxis& axis, auto draw) {
    if (!axis.minor_log_grid) return;
    const int e0 = static_cast<int>(std::floor(std::log10(axis.range.lo)));
    const int e1 = static_cast<int>(std::ceil(std::log10(axis.range.hi)));
    for (int e = e0; e <= e1; ++e) {
      for (int m = 2; m <= 9; ++m) {
        const double v = m * std::pow(10.0, e);
        if (v > axis.range.lo && v < axis.range.hi) draw(v);
      }
    }
  };
  minor_log(y, [&](double v) {
    cv::line(image, Fixed(plot.left, py(v)), Fixed(plot.right, py(v)), kMinorGridColour, 1, cv::LINE_AA, kShift);
  });
  minor_log(x, [&](double v) {
    cv::line(image, Fixed(px(v), plot.top), Fixed(px(v), plot.bottom), kMinorGridColour, 1, cv::LINE_AA, kShift);
  });
  for (const double v : y.ticks.values)
    cv::line(image, Fixed(plot.left, py(v)), Fixed(plot.right, py(v)), kGridColour, 1, cv::LINE_AA, kShift);
  for (const double v : x.ticks.values)
    cv::line(image, Fixed(px(v), plot.top), Fixed(px(v), plot.bottom), kGridColour, 1, cv::LINE_AA, kShift);

  // Data, clipped to the plot area by drawing into its sub-image.
  const cv::Rect plot_rect(static_cast<int>(std::floor(plot.left)), static_cast<int>(std::floor(plot.top)),
                           static_cast<int>(std::ceil(plot.right)) - static_cast<int>(std::floor(plot.left)) + 1,
                           static_cast<int>(std::ceil(plot.bottom)) - static_cast<int>(std::floor(plot.top)) + 1);
  cv::Mat area = image(plot_rect & cv::Rect(0, 0, image.cols, image.rows));
  const double ox = plot_rect.x, oy = plot_rect.y;
  std::vector<cv::Point2d> occupied;  // image pixels with data, for the legend's placement
  const auto occupy_segment = [&](double x0, double y0, double x1, double y1) {
    const int steps = std::clamp(static_cast<int>(std::hypot(x1 - x0, y1 - y0) / 4.0), 1, 2000);
    for (int k = 0; k <= steps; ++k)
      occupied.emplace_back(ox + x0 + (x1 - x0) * k / steps, oy + y0 + (y1 - y0) * k / steps);
  };
  for (const ChartBox& b : panel.boxes) {
    const double l = px(b.x - b.width / 2) - ox, r = px(b.x + b.width / 2) - ox, c = px(b.x) - ox;
    const double q1 = py(b.q1) - oy, q3 = py(b.q3) - oy, med = py(b.median) - oy;
    const double wl = py(b.whisker_low) - oy, wh = py(b.whisker_high) - oy;
    if (!std::isfinite(q1) || !std::isfinite(q3)) continue;
    const cv::Scalar colour = Bgr(b.colour);
    cv::line(area, Fixed(c, q1), Fixed(c, wl), colour, 1, cv::LINE_AA, kShift);
    cv::line(area, Fixed(c, q3), Fixed(c, wh), colour, 1, cv::LINE_AA, kShift);
    const double cap = (r - l) / 4;
    cv::line(area, Fixed(c - cap, wl), Fixed(c + cap, wl), colour, 1, cv::LINE_AA, kShift);
    cv::line(area, Fixed(c - cap, wh), Fixed(c + cap, wh), colour, 1, cv::LINE_AA, kShift);
    cv::rectangle(area, Fixed(l, q3), Fixed(r, q1), Tint(b.colour, 0.8), cv::FILLED, cv::LINE_AA, kShift);
    cv::rectangle(area, Fixed(l, q3), Fixed(r, q1), colour, 1, cv::LINE_AA, kShift);
    cv::line(area, Fixed(l, med), Fixed(r, med), colour, 3, cv::LINE_AA, kShift);
    occupy_segment(c, wl, c, wh);
    occupy_segment(l, q1, r, q3);
  }
  for (const ChartSeries& s : panel.series) {
    const cv::Scalar colour = Bgr(s.colour);
    const int width = std::max(1, static_cast<int>(std::lround(s.line_width)));
    if (s.line) {
      bool have = false;
      double lx = 0, ly = 0;
      for (size_t i = 0; i < s.x.size(); ++i) {
        const double qx = px(s.x[i]) - ox, qy = py(s.y[i]) - oy;
        if (!std::isfinite(qx) || !std::isfinite(qy)) {
          have = false;
          continue;
        }
        if (have) {
          cv::line(area, Fixed(lx, ly), Fixed(qx, qy), colour, width, cv::LINE_AA, kShift);
          occupy_segment(lx, ly, qx, qy);
        }
        lx = qx;
        ly = qy;
        have = true;
      }
    }
    for (size_t i = 0; i < s.y_low.size(); ++i) {
      const double qx = px(s.x[i]) - ox, lo = py(s.y_low[i]) - oy, hi = py(s.y_high[i]) - oy;
      if (!std::isfinite(qx) || !std::isfinite(lo) || !std::isfinite(hi)) continue;
      cv::line(area, Fixed(qx, lo), Fixed(qx, hi), colour, 2, cv::LINE_AA, kShift);
      occupy_segment(qx, lo, qx, hi);
      cv::line(area, Fixed(qx - 6, lo), Fixed(qx + 6, lo), colour, 2, cv::LINE_AA, kShift);
      cv::line(area, Fixed(qx - 6, hi), Fixed(qx + 6, hi), colour, 2, cv::LINE_AA, kShift);
    }
    if (s.marker == MarkerShape::kNone) continue;
    for (size_t i = 0; i < s.x.size(); ++i) {
      double qx = px(s.x[i]) - ox, qy = py(s.y[i]) - oy;
      if (!std::isfinite(qx) || !std::isfinite(qy)) continue;
      bool filled = s.filled;
      if (s.clamp_to_frame) {
        const double cx = std::clamp(qx, 0.0, area.cols - 1.0), cy = std::clamp(qy, 0.0, area.rows - 1.0);
        if (cx != qx || cy != qy) filled = false;
        qx = cx;
        qy = cy;
      }
      DrawMarkerBlended(area, s.marker, qx, qy, s.marker_radius, colour, filled, s.opacity);
      occupied.emplace_back(ox + qx, oy + qy);
    }
  }

  // Frame, ticks, labels.
  cv::rectangle(image, Fixed(plot.left, plot.top), Fixed(plot.right, plot.bottom), kFrameColour, 1, cv::LINE_AA,
                kShift);
  for (size_t i = 0; i < y.ticks.values.size(); ++i) {
    const double v = py(y.ticks.values[i]);
    cv::line(image, Fixed(plot.left - 4, v), Fixed(plot.left, v), kFrameColour, 1, cv::LINE_AA, kShift);
    DrawText(image, y.ticks.labels[i], plot.left - 7, v, kTickStyle, HAlign::kRight, VAlign::kMiddle);
  }
  for (size_t i = 0; i < x.ticks.values.size(); ++i) {
    const double v = px(x.ticks.values[i]);
    cv::line(image, Fixed(v, plot.bottom), Fixed(v, plot.bottom + 4), kFrameColour, 1, cv::LINE_AA, kShift);
    DrawText(image, x.ticks.labels[i], v, plot.bottom + 6, kTickStyle, HAlign::kCentre, VAlign::kTop);
  }
  if (!panel.x.label.empty()) {
    DrawText(image, panel.x.label, (plot.left + plot.right) / 2, cell.bottom - 4, kAxisLabelStyle, HAlign::kCentre,
             VAlign::kBottom);
  }
  if (!panel.y.label.empty()) {
    DrawTextVertical(image, panel.y.label, cell.left + y_label_w / 2.0, (plot.top + plot.bottom) / 2, kAxisLabelStyle);
  }
  if (own_legend) DrawLegend(image, panel, plot, occupied);
}

}  // namespace

std::vector<uint8_t> RenderChartPng(const Chart& chart) {
  if (chart.width < 200 || chart.height < 150 || chart.width > 8000 || chart.height > 8000) {
    throw std::invalid_argument("chart size " + std::to_string(chart.width) + " x " + std::to_string(chart.height) +
                                " is outside 200 x 150 .. 8000 x 8000");
  }
  cv::Mat image(chart.height, chart.width, CV_8UC3, kWhite);
  double top = 10;
  if (!chart.title.empty()) {
    DrawText(image, chart.title, chart.width / 2.0, top, kTitleStyle, HAlign::kCentre, VAlign::kTop);
    top += LineHeight(kTitleStyle) + 2;
  }
  if (!chart.subtitle.empty()) {
    const std::string subtitle = WrapText(chart.subtitle, kSubtitleStyle, chart.width - 40);
    DrawText(image, subtitle, chart.width / 2.0, top, kSubtitleStyle, HAlign::kCentre, VAlign::kTop);
    top += TextSize(subtitle, kSubtitleStyle).height;
  }
  if (chart.shared_legend) {
    // Rows of entries, each row centred; a name seen in an earlier panel is not repeated.
    std::vector<const ChartSeries*> entries;
    std::vector<std::string> names;
    for (const ChartPanel& panel : chart.panels) {
      for (const ChartSeries& s : panel.series) {
        if (s.name.empty() || std::find(names.begin(), names.end(), s.name) != names.end()) continue;
        names.push_back(s.name);
        entries.push_back(&s);
      }
    }
    const double gap = 28, row_h = LineHeight(kLegendStyle) + 8;
    size_t i = 0;
    while (i < entries.size()) {
      size_t j = i;
      double width = 0;
      while (j < entries.size() && (j == i || width + gap + LegendEntryWidth(*entries[j]) <= chart.width - 40)) {
        width += (j == i ? 0 : gap) + LegendEntryWidth(*entries[j]);
        ++j;
      }
      double x = (chart.width - width) / 2;
      for (size_t k = i; k < j; ++k) {
        DrawLegendEntry(image, *entries[k], x, top + row_h / 2);
        x += LegendEntryWidth(*entries[k]) + gap;
      }
      top += row_h;
      i = j;
    }
  }
  top += 8;
  const int n = static_cast<int>(chart.panels.size());
  if (n > 0) {
    const int columns = chart.columns > 0 ? std::min(chart.columns, n) : n;
    const int rows = (n + columns - 1) / columns;
    const double margin = 10;
    const double cell_w = (chart.width - 2 * margin) / columns;
    const double cell_h = (chart.height - top - margin) / rows;
    for (int i = 0; i < n; ++i) {
      Rect2 cell;
      cell.left = margin + (i % columns) * cell_w;
      cell.right = cell.left + cell_w;
      cell.top = top + (i / columns) * cell_h;
      cell.bottom = cell.top + cell_h - 6;
      DrawPanel(image, chart.panels[i], cell, !chart.shared_legend);
    }
  }
  return EncodePng(image, 6);
}

}  // namespace yardstick
