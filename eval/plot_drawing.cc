#include "eval/plot_drawing.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include <opencv2/imgproc.hpp>

namespace yardstick::plot {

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

}  // namespace yardstick::plot
