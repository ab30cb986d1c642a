#pragma once

#include <array>

#include <Eigen/Core>

namespace cv {
class Mat;
}

namespace yardstick {

// Resamples the symbol whose corners (TL, TR, BR, BL, image pixels) are given into an upright
// square crop with a `quiet_zone_modules` margin, `pixels_per_module` pixels per module:
// sheet coordinate u maps to crop pixel (u + quiet_zone_modules) * ppm - 0.5. Decoding such
// a crop is what makes small codes in large frames readable.
cv::Mat RectifySymbol(const cv::Mat& image, const std::array<Eigen::Vector2d, 4>& corners, int pixels_per_module = 6,
                      int quiet_zone_modules = 4);

}  // namespace yardstick
