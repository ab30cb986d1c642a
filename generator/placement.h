#pragma once

#include <array>
#include <vector>

#include <opencv2/core.hpp>

#include "core/geometry.h"  // ApplyHomography, PolygonArea of a Quad
#include "core/qr_symbol.h"

namespace yardstick {

class Rng;
struct GeneratorOptions;

using Quad = std::array<cv::Point2d, 4>;

// Where one code lands in the image: a homography from sheet coordinates (modules, symbol
// top-left corner at (0, 0), bottom-right at (n, n) for n = spec.modules()) to image pixels
// (OpenCV convention).
struct CodePlacement {
  QrSpec spec;
  cv::Matx33d image_from_sheet;
  Quad symbol_corners;   // TL, TR, BR, BL of the symbol, quiet zone excluded
  Quad outer_corners;    // the same with the 4-module quiet zone
  double side_px = 0.0;  // nominal side before perspective
};

// Convex with all turns the same way, and clockwise in image coordinates (y down), i.e. the
// symbol is seen from its printed side, never mirrored.
bool IsConvexClockwise(const Quad& quad);

// Strictly positive intersection area between two convex quads.
bool QuadsOverlap(const Quad& a, const Quad& b);

// Draws one code placement of `spec` (side, rotation over 0-360 degrees, squeeze, corner
// jitter) whose quiet zone lies inside the image; the caller checks overlaps.
CodePlacement SampleCodePlacement(Rng& rng, const GeneratorOptions& options, double max_side_px,
                                  const QrSpec& spec = {});

// Draws between codes_min and codes_max placements whose quiet zones do not overlap, each of a
// spec drawn from options.specs.
std::vector<CodePlacement> SampleLayout(Rng& rng, const GeneratorOptions& options);

}  // namespace yardstick
