#pragma once

// A grey image of one code warped by a known sheet-to-image homography, blurred and noisy, for
// the pattern-point tests and bench: the truth of any sheet point is that homography applied
// to it, computed apart from the detector.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace yardstick::testing {

struct CodeView {
  cv::Mat gray;                  // 8UC1
  cv::Matx33d image_from_sheet;  // sheet (u right, v down, modules from the symbol's top-left)
};

// Corners TL, TR, BR, BL of the 29-module symbol in the image. Rendered at 4x and
// area-averaged down (a direct bilinear warp of a sharp raster would jitter edges by up to
// half a raster pixel), then blurred (Gaussian, image pixels) and given Gaussian noise.
// Paper 210, toner 30, background 110.
CodeView MakeCodeView(const std::string& payload, const std::vector<cv::Point2f>& symbol_corners, double blur_sigma_px,
                      double noise_sigma, uint64_t seed, cv::Size size = {640, 480});

// The image position of module coordinates (module (c, r) centred at (c, r)).
Eigen::Vector2d ModuleToImage(const CodeView& view, const Eigen::Vector2d& module);

}  // namespace yardstick::testing
