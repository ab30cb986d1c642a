#pragma once

#include <opencv2/core.hpp>

namespace yardstick {

class Rng;

// Whole-image perturbations that a camera and its surroundings produce: a shading gradient,
// brightness, contrast and gamma, defocus blur, sensor noise and JPEG artefacts. `strength`
// scales every one (0 = untouched). Blur and compression are capped by the smallest module
// in the image (pixels), so every annotated code stays decodable.
void ApplyPhotometric(cv::Mat& image_bgr, Rng& rng, double strength, double smallest_module_px);

}  // namespace yardstick
