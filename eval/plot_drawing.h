#pragma once

// Drawing primitives of the chart renderer (plot_canvas.cc): colours and text styles, text,
// markers and legends on an OpenCV BGR image. Internal to eval/: plot_canvas.h is the interface.

#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "eval/plot_canvas.h"

namespace yardstick::plot {

inline constexpr int kShift = 4;  // sub-pixel bits for OpenCV's drawing functions
inline constexpr double kOne = 1 << kShift;
inline constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
inline const cv::Scalar kWhite(255, 255, 255);
inline const cv::Scalar kGridColour(228, 228, 228);
inline const cv::Scalar kMinorGridColour(242, 242, 242);
inline const cv::Scalar kFrameColour(150, 150, 150);
inline const cv::Scalar kTickText(70, 70, 70);
inline const cv::Scalar kLabelText(30, 30, 30);
inline const cv::Scalar kNoteText(110, 110, 110);

struct TextStyle {
  double scale = 0.5;
  int thickness = 1;
  cv::Scalar colour = kTickText;
};
inline const TextStyle kTitleStyle{0.85, 2, cv::Scalar(20, 20, 20)};
inline const TextStyle kSubtitleStyle{0.52, 1, kNoteText};
inline const TextStyle kPanelTitleStyle{0.62, 2, cv::Scalar(30, 30, 30)};
inline const TextStyle kNoteStyle{0.46, 1, kNoteText};
inline const TextStyle kTickStyle{0.48, 1, kTickText};
inline const TextStyle kAxisLabelStyle{0.56, 1, kLabelText};
inline const TextStyle kLegendStyle{0.48, 1, kLabelText};

cv::Scalar Bgr(const Rgb& c);
cv::Scalar Tint(const Rgb& c, double amount);  // towards white
// A point in OpenCV's fixed-point drawing coordinates (kShift bits).
cv::Point Fixed(double x, double y);

// The lines of `text` (at least one).
std::vector<std::string> Lines(const std::string& text);
int LineHeight(const TextStyle& s);
cv::Size TextSize(const std::string& text, const TextStyle& s);
// Breaks `text` at spaces into lines no wider than `max_width` pixels (a longer word stays whole).
std::string WrapText(const std::string& text, const TextStyle& s, double max_width);

enum class HAlign { kLeft, kCentre, kRight };
enum class VAlign { kTop, kMiddle, kBottom };

// Text (possibly several lines) anchored at (x, y).
void DrawText(cv::Mat& image, const std::string& text, double x, double y, const TextStyle& s, HAlign h, VAlign v);
// Text turned 90 degrees counter-clockwise (reads bottom to top), centred at (x, y).
void DrawTextVertical(cv::Mat& image, const std::string& text, double x, double y, const TextStyle& s);

void DrawMarker(cv::Mat& image, MarkerShape shape, double x, double y, double r, const cv::Scalar& colour, bool filled);
// A marker blended at `opacity` over what is already drawn.
void DrawMarkerBlended(cv::Mat& image, MarkerShape shape, double x, double y, double r, const cv::Scalar& colour,
                       bool filled, double opacity);

struct Rect2 {
  double left = 0, top = 0, right = 0, bottom = 0;
  double width() const { return right - left; }
  double height() const { return bottom - top; }
};

// The sample (line, error bar, marker) and the name of a series, starting at x, centred on cy.
void DrawLegendEntry(cv::Mat& image, const ChartSeries& s, double sx, double cy);
// Width of a legend entry drawn by DrawLegendEntry.
double LegendEntryWidth(const ChartSeries& s);
// The panel's legend in its corner of `plot`; `occupied`: image pixels where data were drawn, to
// place a kBest legend.
void DrawLegend(cv::Mat& image, const ChartPanel& panel, const Rect2& plot, const std::vector<cv::Point2d>& occupied);

}  // namespace yardstick::plot
