#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace cv {
class Mat;
}

namespace yardstick {

// The most pixels an image we read may hold: 16384 x 16384, the largest camera (CameraModel::Check).
inline constexpr uint64_t kMaxImagePixels = uint64_t{16384} * 16384;

// Before decoding: throws InputError naming the file when it is not a regular file, is over the
// image file cap (core/input_file.h) or its header claims more than kMaxImagePixels (a PNG's
// IHDR is read directly; a decoder would allocate the claimed size first).
void CheckImageFile(const std::filesystem::path& path);

// Reads any format OpenImageIO knows (PNG, JPEG, TIFF, WebP, EXR, ...) as 8-bit BGR.
// Throws InputError naming the file when it cannot be read.
cv::Mat ReadImageBgr8(const std::filesystem::path& path);

// PNG bytes of an 8- or 16-bit image. Level 1 is fast and still lossless.
std::vector<uint8_t> EncodePng(const cv::Mat& image, int compression_level = 1);

// Encodes by the extension (.png lossless, .jpg with `jpeg_quality`) and writes atomically.
void WriteImageAtomic(const std::filesystem::path& path, const cv::Mat& image, int jpeg_quality = 95);

bool IsImageFileName(const std::filesystem::path& path);

}  // namespace yardstick
