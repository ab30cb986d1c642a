// The pure part of plot_canvas.h: palette, tick and scale math, box statistics.
#include "eval/plot_canvas.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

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

}  // namespace yardstick
