#include "core/image_io.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string_view>

#include "core/atomic_write.h"
#include "core/error.h"

namespace yardstick {

cv::Mat ReadImageBgr8(const std::filesystem::path& path) {
  auto input = OIIO::ImageInput::open(path.string());
  if (!input) {
    throw InputError("cannot read image '" + path.string() + "': " + OIIO::geterror());
  }
  const OIIO::ImageSpec& spec = input->spec();
  if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0) {
    throw InputError("image '" + path.string() + "' is empty");
  }
  cv::Mat pixels(spec.height, spec.width, CV_8UC(spec.nchannels));
  const bool ok = input->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT8, pixels.data);
  input->close();
  if (!ok) throw InputError("cannot decode image '" + path.string() + "': " + input->geterror());
  cv::Mat bgr;
  switch (spec.nchannels) {
    case 1: cv::cvtColor(pixels, bgr, cv::COLOR_GRAY2BGR); break;
    case 2: {
      cv::Mat grey;
      cv::extractChannel(pixels, grey, 0);
      cv::cvtColor(grey, bgr, cv::COLOR_GRAY2BGR);
      break;
    }
    case 3: cv::cvtColor(pixels, bgr, cv::COLOR_RGB2BGR); break;
    default: {
      cv::Mat rgb;
      cv::Mat channels[3];
      for (int c = 0; c < 3; ++c) cv::extractChannel(pixels, channels[c], c);
      cv::merge(channels, 3, rgb);
      cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    }
  }
  return bgr;
}

std::vector<uint8_t> EncodePng(const cv::Mat& image, int compression_level) {
  std::vector<uint8_t> bytes;
  cv::imencode(".png", image, bytes, {cv::IMWRITE_PNG_COMPRESSION, compression_level});
  return bytes;
}

void WriteImageAtomic(const std::filesystem::path& path, const cv::Mat& image, int jpeg_quality) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  std::vector<uint8_t> bytes;
  if (ext == ".png") {
    bytes = EncodePng(image);
  } else if (ext == ".jpg" || ext == ".jpeg") {
    cv::imencode(".jpg", image, bytes, {cv::IMWRITE_JPEG_QUALITY, jpeg_quality});
  } else {
    throw InputError("cannot write '" + path.string() + "': only .png and .jpg are written");
  }
  WriteFileAtomic(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

bool IsImageFileName(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  for (std::string_view known : {".png", ".jpg", ".jpeg", ".tif", ".tiff", ".webp", ".bmp", ".exr"}) {
    if (ext == known) return true;
  }
  return false;
}

}  // namespace yardstick
