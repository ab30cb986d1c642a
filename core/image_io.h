#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace cv {
class Mat;
}

namespace yardstick {

// Reads any format OpenImageIO knows (PNG, JPEG, TIFF, WebP, EXR, ...) as 8-bit BGR.
// Throws InputError naming the file when it cannot be read.
cv::Mat ReadImageBgr8(const std::filesystem::path& path);

// PNG bytes of an 8- or 16-bit image. Level 1 is fast and still lossless.
std::vector<uint8_t> EncodePng(const cv::Mat& image, int compression_level = 1);

// Encodes by the extension (.png lossless, .jpg with `jpeg_quality`) and writes atomically.
void WriteImageAtomic(const std::filesystem::path& path, const cv::Mat& image, int jpeg_quality = 95);

bool IsImageFileName(const std::filesystem::path& path);

}  // namespace yardstick
