#pragma once

#include <opencv2/core.hpp>

namespace yardstick {

class Rng;

// Whole-image perturbations that a camera and its surroundings produce: a shading gradient,
// brightness, contrast and gamma, defocus blur, sensor noise and JPEG artefacts. `strength`
// scales every one (0 = untouched).
void ApplyPhotometric(cv::Mat& image_bgr, Rng& rng, double strength);

}  // namespace yardstick
