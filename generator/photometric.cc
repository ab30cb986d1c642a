#include "generator/photometric.h"

#include <cmath>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/rng.h"

namespace yardstick {

void ApplyPhotometric(cv::Mat& image, Rng& rng, double strength, double smallest_module_px) {
  if (strength <= 0.0) return;
  // Every draw happens whether or not the effect is applied, so one effect's switch does not
  // shift the others' random numbers.
  const double gradient_amount = rng.Uniform(0.0, 0.45) * strength;
  const double gradient_angle = rng.Uniform(0.0, 2.0 * M_PI);
  const double contrast = 1.0 + rng.Uniform(-0.3, 0.3) * strength;
  const double brightness = rng.Uniform(-35.0, 35.0) * strength;
  const double gamma = std::exp(rng.Uniform(-0.35, 0.35) * strength);
  const bool blur = rng.Bernoulli(0.35);
  const double blur_sigma = std::min(rng.Uniform(0.3, 1.1) * strength, 0.3 * smallest_module_px);
  const double noise_sigma = rng.Uniform(0.0, 7.0) * strength;
  const uint64_t noise_seed = rng.NextU64();
  const bool jpeg = rng.Bernoulli(0.35);
  // Below 3 px per module, 8x8 DCT blocks span whole modules: keep quality higher there.
  const double max_quality_drop = smallest_module_px < 3.0 ? 20.0 : 40.0;
  const int jpeg_quality =
      static_cast<int>(std::lround(95.0 - rng.Uniform(0.0, max_quality_drop) * std::min(1.0, strength)));

  cv::Mat lut(1, 256, CV_8UC1);
  for (int v = 0; v < 256; ++v) {
    double x = (v - 128.0) * contrast + 128.0 + brightness;
    x = 255.0 * std::pow(std::clamp(x / 255.0, 0.0, 1.0), gamma);
    lut.at<uint8_t>(v) = cv::saturate_cast<uint8_t>(x);
  }
  // Shading and tone curve in one pass: shade is linear in (x, y), so each row is a ramp.
  const uint8_t* table = lut.ptr<uint8_t>();
  const double dx = std::cos(gradient_angle) * gradient_amount / image.cols;
  const double dy = std::sin(gradient_angle) * gradient_amount / image.cols;
  for (int y = 0; y < image.rows; ++y) {
    uint8_t* row = image.ptr<uint8_t>(y);
    float shade = static_cast<float>(1.0 + (y - image.rows / 2.0) * dy - (image.cols / 2.0) * dx);
    const float step = static_cast<float>(dx);
    for (int x = 0; x < image.cols; ++x, shade += step) {
      for (int c = 0; c < 3; ++c) {
        const int v = static_cast<int>(row[3 * x + c] * shade + 0.5f);
        row[3 * x + c] = table[std::clamp(v, 0, 255)];
      }
    }
  }
  if (blur && blur_sigma > 0.05) cv::GaussianBlur(image, image, cv::Size(0, 0), blur_sigma);
  if (noise_sigma > 0.5) {
    // Approximately Gaussian noise from the sum of four uniform bytes (Irwin-Hall; one byte
    // has SD 73.9, the sum 147.8): one 64-bit draw gives two samples, far cheaper than
    // Box-Muller per pixel and still independent between images.
    Rng noise_rng(noise_seed);
    const int scale_q16 = static_cast<int>(std::lround(noise_sigma / 147.8 * 65536.0));
    const size_t count = image.total() * 3;
    uint8_t* data = image.ptr<uint8_t>();
    for (size_t i = 0; i < count; i += 2) {
      const uint64_t bits = noise_rng.NextU64();
      for (size_t k = 0; k < 2 && i + k < count; ++k) {
        const uint64_t b = bits >> (32 * k);
        const int sum =
            static_cast<int>((b & 0xFF) + ((b >> 8) & 0xFF) + ((b >> 16) & 0xFF) + ((b >> 24) & 0xFF)) - 510;
        const int v = data[i + k] + ((sum * scale_q16 + 32768) >> 16);
        data[i + k] = static_cast<uint8_t>(std::clamp(v, 0, 255));
      }
    }
  }
  if (jpeg) {
    std::vector<uint8_t> bytes;
    cv::imencode(".jpg", image, bytes, {cv::IMWRITE_JPEG_QUALITY, jpeg_quality});
    image = cv::imdecode(bytes, cv::IMREAD_COLOR);
  }
}

}  // namespace yardstick
