// The chart renderer of plot_canvas.h: each panel's ranges, ticks, grid, data, frame and legend,
// and the chart's titles, shared legend and grid of panels. The drawing primitives are in
// plot_drawing.h, the pure scale math in plot_scale.cc.
#include "eval/plot_canvas.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "core/image_io.h"
#include "eval/plot_drawing.h"

namespace yardstick {
namespace plot {
namespace {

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

// The chart before encoding.
cv::Mat DrawChart(const Chart& chart) {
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
  return image;
}

}  // namespace
}  // namespace plot

std::vector<uint8_t> RenderChartPng(const Chart& chart) { return EncodePng(plot::DrawChart(chart), 6); }

}  // namespace yardstick
