#pragma once

namespace cv {
class Mat;
}

namespace yardstick {

struct QrSymbol;

// 8-bit grey image of the symbol with `quiet_zone_modules` of white around it, each module
// `pixels_per_module` pixels square (0 = dark, 255 = light). Sheet coordinate u (in modules,
// from the symbol's top-left corner) maps to pixel x = (u + quiet_zone_modules) * ppm - 0.5.
cv::Mat RasterizeQrSymbol(const QrSymbol& symbol, int pixels_per_module, int quiet_zone_modules);

}  // namespace yardstick
