#pragma once

#include <opencv2/core.hpp>

namespace yardstick {

class Rng;

// Draws 1-3 pieces of clutter that look code-like but are not QR codes: printed text, 1-D
// barcodes, checkerboards, random module blocks with one or two finder-like squares (never
// the three that make a QR symbol). They go under the codes and stay out of the mask.
void DrawHardNegatives(cv::Mat& image_bgr, Rng& rng);

}  // namespace yardstick
