#pragma once

#include <opencv2/core.hpp>

#include "renderer/scene.h"

namespace yardstick {

// The ground's tileable diffuse texture (8UC3 BGR): procedural "concrete" or "asphalt"
// (deterministic: a fixed seed, so every run draws the same floor), or an image file.
// Throws InputError naming the texture when it is neither.
cv::Mat MakeGroundTexture(const GroundSpec& ground);

// Large-scale brightness variation laid over the tiled texture at an incommensurate scale, so
// a floor spanning many tiles shows no repeat: 8UC1, smooth and periodic, 128 = neutral. Small
// and smooth enough for plain bilinear sampling (no mipmaps: one cheap fetch per pixel).
cv::Mat MakeGroundVariation();

}  // namespace yardstick
