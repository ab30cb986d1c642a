#include "generator/hard_negatives.h"

#include <cmath>
#include <string>

#include <opencv2/imgproc.hpp>

#include "core/rng.h"
#include "generator/composite.h"
#include "generator/placement.h"

namespace yardstick {
namespace {

cv::Mat BarcodePatch(Rng& rng) {
  const int bars = static_cast<int>(rng.UniformInt(25, 60));
  std::vector<int> widths;
  int total = 10;
  for (int i = 0; i < bars; ++i) {
    widths.push_back(static_cast<int>(rng.UniformInt(1, 4)));
    total += widths.back();
  }
  const int unit = 4;
  cv::Mat patch(static_cast<int>(total * unit * rng.Uniform(0.3, 0.6)), total * unit, CV_8UC1, cv::Scalar(255));
  int x = 5 * unit;
  for (int i = 0; i < bars; ++i) {
    if (i % 2 == 0)
      cv::rectangle(patch, cv::Rect(x, unit * 3, widths[i] * unit, patch.rows - 6 * unit), cv::Scalar(0), cv::FILLED);
    x += widths[i] * unit;
  }
  return patch;
}

cv::Mat CheckerboardPatch(Rng& rng) {
  const int cols = static_cast<int>(rng.UniformInt(4, 10));
  const int rows = static_cast<int>(rng.UniformInt(4, 10));
  const int cell = 12;
  cv::Mat patch(rows * cell, cols * cell, CV_8UC1, cv::Scalar(255));
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      if ((r + c) % 2 == 0) cv::rectangle(patch, cv::Rect(c * cell, r * cell, cell, cell), cv::Scalar(0), cv::FILLED);
    }
  }
  return patch;
}

void DrawFinder(cv::Mat& modules, int col, int row) {
  for (int r = 0; r < 7; ++r) {
    for (int c = 0; c < 7; ++c) {
      const int ring = std::max(std::abs(r - 3), std::abs(c - 3));
      modules.at<uint8_t>(row + r, col + c) = (ring == 2) ? 255 : 0;
    }
  }
}

// Random modules with one or two finder-like squares: the look of a QR fragment.
cv::Mat ModuleBlockPatch(Rng& rng) {
  const int n = static_cast<int>(rng.UniformInt(15, 29));
  cv::Mat modules(n + 4, n + 4, CV_8UC1, cv::Scalar(255));
  for (int r = 2; r < n + 2; ++r) {
    for (int c = 2; c < n + 2; ++c) modules.at<uint8_t>(r, c) = rng.Bernoulli(0.5) ? 0 : 255;
  }
  DrawFinder(modules, 2, 2);
  if (rng.Bernoulli(0.5)) DrawFinder(modules, n + 2 - 7, 2);
  cv::Mat patch;
  cv::resize(modules, patch, cv::Size(), 8, 8, cv::INTER_NEAREST);
  return patch;
}

cv::Mat TextPatch(Rng& rng) {
  static const char kChars[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789-/ ";
  std::string text;
  const int length = static_cast<int>(rng.UniformInt(3, 14));
  for (int i = 0; i < length; ++i) text.push_back(kChars[rng.UniformInt(0, sizeof(kChars) - 2)]);
  const int font = static_cast<int>(rng.UniformInt(0, 4));
  const int thickness = static_cast<int>(rng.UniformInt(2, 5));
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, font, 2.0, thickness, &baseline);
  cv::Mat patch(size.height + baseline + 16, size.width + 16, CV_8UC1, cv::Scalar(255));
  cv::putText(patch, text, cv::Point(8, size.height + 8), font, 2.0, cv::Scalar(0), thickness, cv::LINE_AA);
  return patch;
}

}  // namespace

void DrawHardNegatives(cv::Mat& image, Rng& rng) {
  const int count = static_cast<int>(rng.UniformInt(1, 3));
  for (int i = 0; i < count; ++i) {
    const int kind = static_cast<int>(rng.UniformInt(0, 3));
    const cv::Mat tone = kind == 0   ? TextPatch(rng)
                         : kind == 1 ? BarcodePatch(rng)
                         : kind == 2 ? CheckerboardPatch(rng)
                                     : ModuleBlockPatch(rng);
    // A similarity with a slight perspective, placed anywhere (it may run off the edge).
    const double target = image.cols * rng.Uniform(0.08, 0.3);
    const double scale = target / std::max(tone.cols, tone.rows);
    const double angle = rng.Uniform(0.0, 2.0 * M_PI);
    const cv::Point2d centre(rng.Uniform(0, image.cols), rng.Uniform(0, image.rows));
    const double c = std::cos(angle) * scale, s = std::sin(angle) * scale;
    const cv::Point2d half(tone.cols / 2.0, tone.rows / 2.0);
    cv::Matx33d image_from_patch(c, -s, centre.x - (c * half.x - s * half.y),  //
                                 s, c, centre.y - (s * half.x + c * half.y),   //
                                 rng.Uniform(-1e-4, 1e-4) * scale, rng.Uniform(-1e-4, 1e-4) * scale, 1.0);
    std::vector<cv::Point2d> corners;
    for (const cv::Point2d p :
         {cv::Point2d(0, 0), cv::Point2d(tone.cols, 0), cv::Point2d(tone.cols, tone.rows), cv::Point2d(0, tone.rows)}) {
      corners.push_back(ApplyHomography(image_from_patch, p - cv::Point2d(0.5, 0.5)));
    }
    const cv::Rect roi = BoundingRoi(corners, image.size());
    if (roi.area() < 16) continue;
    cv::Mat patch;
    const cv::Mat footprint(tone.size(), CV_8UC1, cv::Scalar(255));
    const cv::Mat none(tone.size(), CV_8UC1, cv::Scalar(0));
    cv::merge(std::vector<cv::Mat>{tone, footprint, none}, patch);
    const WarpedPatch warped = WarpPatch(patch, image_from_patch, roi, 2);
    const double ink = rng.Uniform(0, 90);
    const double paper = rng.Uniform(150, 255);
    BlendPatch(image, warped, cv::Vec3f(ink, ink, ink), cv::Vec3f(paper, paper * rng.Uniform(0.9, 1.0), paper));
  }
}

}  // namespace yardstick
