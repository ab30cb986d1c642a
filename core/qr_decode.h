#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace cv {
class Mat;
}

namespace yardstick {

struct DecodedQr {
  std::string text;
  std::string ec_level;  // "L", "M", "Q" or "H" as ZXing reports it
  // Symbol corners in image pixels (OpenCV convention) as ZXing locates them, in the symbol's
  // own top-left, top-right, bottom-right, bottom-left order.
  std::array<Eigen::Vector2d, 4> corners;
  // Modules per side, counted from the image (ZXing 1.4 reports no version); 0 if unknown.
  int modules = 0;
  // Read mirrored (ZXing tries the transposed symbol when the upright one fails): a code seen
  // in a mirror or a flipped image. `corners` then follow the image, not the symbol.
  bool mirrored = false;
};

struct QrDecodeOptions {
  bool try_harder = true;
  bool try_rotate = true;
  // Set when the image holds one centred, upright-or-rotated symbol with its quiet zone, as a
  // rectified crop does: ZXing then skips the finder search.
  bool pure = false;
  int max_symbols = 0;  // 0 = all
  // When the local-average binarizer finds nothing, retry with a global histogram threshold
  // and then on a contrast-stretched copy: blurred low-contrast crops often need one of them.
  bool retry_binarizers = true;
};

// Decodes the QR codes in an 8-bit grey (or BGR, converted) image with ZXing-cpp.
std::vector<DecodedQr> DecodeQrCodes(const cv::Mat& image, const QrDecodeOptions& options = {});

// Counts modules per side by sampling the timing patterns between the given symbol corners
// (top-left, top-right, bottom-right, bottom-left). Returns 0 if no size from 21 to 57 fits.
int CountQrModules(const cv::Mat& gray, const std::array<Eigen::Vector2d, 4>& corners);

// How strongly the two timing patterns of an n-module symbol support the sheet-to-image
// homography (sheet: modules from the symbol's top-left corner), as a z-score against chance:
// about 0 for a wrong grid, 4 or more for a true 29-module one. 8-bit grey image.
double QrTimingScore(const cv::Mat& gray, const Eigen::Matrix3d& image_from_sheet, int modules);

}  // namespace yardstick
