#include "core/image_io.h"

#include <OpenImageIO/imageio.h>
#include <libdeflate.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string_view>

#include "core/atomic_write.h"
#include "core/error.h"
#include "core/input_file.h"

namespace yardstick {

namespace {

[[noreturn]] void ThrowTooLarge(const std::filesystem::path& path, uint64_t width, uint64_t height) {
  throw InputError("image '" + path.string() + "' claims " + std::to_string(width) + " x " + std::to_string(height) +
                   " pixels, over the cap of " + std::to_string(kMaxImagePixels) + " (16384 x 16384)");
}

uint32_t BigEndian32(const unsigned char* p) {
  return uint32_t{p[0]} << 24 | uint32_t{p[1]} << 16 | uint32_t{p[2]} << 8 | uint32_t{p[3]};
}

}  // namespace

void CheckImageFile(const std::filesystem::path& path) {
  CheckInputFile(path, InputKind::kImage);
  // A PNG opens with its 8-byte signature and then the IHDR chunk: length, "IHDR", width, height.
  unsigned char head[24] = {};
  std::ifstream in(path, std::ios::binary);
  in.read(reinterpret_cast<char*>(head), sizeof(head));
  static constexpr unsigned char kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  if (in.gcount() != sizeof(head) || std::memcmp(head, kPng, 8) != 0 || std::memcmp(head + 12, "IHDR", 4) != 0) return;
  const uint64_t width = BigEndian32(head + 16);
  const uint64_t height = BigEndian32(head + 20);
  if (width * height > kMaxImagePixels) ThrowTooLarge(path, width, height);
}

cv::Mat ReadImageBgr8(const std::filesystem::path& path) {
  CheckImageFile(path);
  auto input = OIIO::ImageInput::open(path.string());
  if (!input) {
    throw InputError("cannot read image '" + path.string() + "': " + OIIO::geterror());
  }
  const OIIO::ImageSpec& spec = input->spec();
  if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0) {
    throw InputError("image '" + path.string() + "' is empty");
  }
  // Every format: the header is read, no pixel yet.
  if (static_cast<uint64_t>(spec.width) * static_cast<uint64_t>(spec.height) > kMaxImagePixels) {
    ThrowTooLarge(path, static_cast<uint64_t>(spec.width), static_cast<uint64_t>(spec.height));
  }
  cv::Mat pixels(spec.height, spec.width, CV_8UC(spec.nchannels));
  const bool ok = input->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT8, pixels.data);
  input->close();
  if (!ok) throw InputError("cannot decode image '" + path.string() + "': " + input->geterror());
  cv::Mat bgr;
  switch (spec.nchannels) {
    case 1:
      cv::cvtColor(pixels, bgr, cv::COLOR_GRAY2BGR);
      break;
    case 2: {
      cv::Mat grey;
      cv::extractChannel(pixels, grey, 0);
      cv::cvtColor(grey, bgr, cv::COLOR_GRAY2BGR);
      break;
    }
    case 3:
      cv::cvtColor(pixels, bgr, cv::COLOR_RGB2BGR);
      break;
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

namespace {

void AppendBigEndian32(std::vector<uint8_t>& out, uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<uint8_t>(v >> shift));
}

void AppendChunk(std::vector<uint8_t>& out, const char type[4], const uint8_t* data, size_t size) {
  AppendBigEndian32(out, static_cast<uint32_t>(size));
  const size_t type_at = out.size();
  out.insert(out.end(), type, type + 4);
  out.insert(out.end(), data, data + size);
  const uint32_t crc = static_cast<uint32_t>(libdeflate_crc32(0, out.data() + type_at, size + 4));
  AppendBigEndian32(out, crc);
}

}  // namespace

std::vector<uint8_t> EncodePng(const cv::Mat& image, int compression_level) {
  // The PNG container around libdeflate: with the Up filter at level 1 this encodes our
  // images about 1.5x faster than libspng or libpng (both on zlib) at the same size, and PNG
  // encoding is the floor of both the generator and the renderer.
  int channels = 0;
  int bytes_per_sample = 1;
  uint8_t colour_type = 0;
  switch (image.type()) {
    case CV_8UC1:
      channels = 1;
      colour_type = 0;
      break;
    case CV_8UC3:
      channels = 3;
      colour_type = 2;
      break;
    case CV_8UC4:
      channels = 4;
      colour_type = 6;
      break;
    case CV_16UC1:
      channels = 1;
      colour_type = 0;
      bytes_per_sample = 2;
      break;
    default:
      throw std::invalid_argument("EncodePng: unsupported image type " + std::to_string(image.type()));
  }
  const size_t row_bytes = static_cast<size_t>(image.cols) * channels * bytes_per_sample;
  std::vector<uint8_t> filtered((row_bytes + 1) * static_cast<size_t>(image.rows));
  std::vector<uint8_t> current(row_bytes), previous(row_bytes, 0);
  for (int y = 0; y < image.rows; ++y) {
    // PNG samples are RGB(A) and big-endian; OpenCV rows are BGR(A) and host-endian.
    const uint8_t* in = image.ptr<uint8_t>(y);
    if (channels >= 3) {
      for (int x = 0; x < image.cols; ++x) {
        const uint8_t* p = in + static_cast<size_t>(x) * channels;
        uint8_t* q = current.data() + static_cast<size_t>(x) * channels;
        q[0] = p[2];
        q[1] = p[1];
        q[2] = p[0];
        if (channels == 4) q[3] = p[3];
      }
    } else if (bytes_per_sample == 2) {
      const uint16_t* in16 = image.ptr<uint16_t>(y);
      for (int x = 0; x < image.cols; ++x) {
        current[2 * x] = static_cast<uint8_t>(in16[x] >> 8);
        current[2 * x + 1] = static_cast<uint8_t>(in16[x] & 0xFF);
      }
    } else {
      std::memcpy(current.data(), in, row_bytes);
    }
    uint8_t* out = filtered.data() + static_cast<size_t>(y) * (row_bytes + 1);
    out[0] = 2;  // filter type Up
    for (size_t i = 0; i < row_bytes; ++i) out[i + 1] = static_cast<uint8_t>(current[i] - previous[i]);
    std::swap(current, previous);
  }
  std::unique_ptr<libdeflate_compressor, decltype(&libdeflate_free_compressor)> compressor(
      libdeflate_alloc_compressor(std::clamp(compression_level, 1, 12)), &libdeflate_free_compressor);
  if (!compressor) throw std::bad_alloc();
  std::vector<uint8_t> compressed(libdeflate_zlib_compress_bound(compressor.get(), filtered.size()));
  const size_t compressed_size = libdeflate_zlib_compress(compressor.get(), filtered.data(), filtered.size(),
                                                          compressed.data(), compressed.size());
  if (compressed_size == 0) throw std::runtime_error("PNG encoding failed: deflate output exceeded its bound");

  std::vector<uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  png.reserve(compressed_size + 64);
  std::vector<uint8_t> header;
  AppendBigEndian32(header, static_cast<uint32_t>(image.cols));
  AppendBigEndian32(header, static_cast<uint32_t>(image.rows));
  header.insert(header.end(), {static_cast<uint8_t>(8 * bytes_per_sample), colour_type, 0, 0, 0});
  AppendChunk(png, "IHDR", header.data(), header.size());
  AppendChunk(png, "IDAT", compressed.data(), compressed_size);
  AppendChunk(png, "IEND", nullptr, 0);
  return png;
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
