#include "generator/photometric.h"

#include <cmath>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/rng.h"

namespace yardstick {

void ApplyPhotometric(cv::Mat& image, Rng& rng, double strength) {
  if (strength <= 0.0) return;
  // Every draw happens whether or not the effect is applied, so one effect's switch does not
  // shift the others' random numbers.
  const double gradient_amount = rng.Uniform(0.0, 0.45) * strength;
  const double gradient_angle = rng.Uniform(0.0, 2.0 * M_PI);
  const double contrast = 1.0 + rng.Uniform(-0.3, 0.3) * strength;
  const double brightness = rng.Uniform(-35.0, 35.0) * strength;
  const double gamma = std::exp(rng.Uniform(-0.35, 0.35) * strength);
  const bool blur = rng.Bernoulli(0.35);
  const double blur_sigma = rng.Uniform(0.3, 1.1) * strength;
  const double noise_sigma = rng.Uniform(0.0, 7.0) * strength;
  const uint64_t noise_seed = rng.NextU64();
  const bool jpeg = rng.Bernoulli(0.35);
  const int jpeg_quality = static_cast<int>(std::lround(95.0 - rng.Uniform(0.0, 40.0) * std::min(1.0, strength)));

  // Tone curve as one lookup per pixel position class: shading is multiplicative per pixel,
  // then contrast/brightness/gamma through a table.
  cv::Mat lut(1, 256, CV_8UC1);
  for (int v = 0; v < 256; ++v) {
    double x = (v - 128.0) * contrast + 128.0 + brightness;
    x = 255.0 * std::pow(std::clamp(x / 255.0, 0.0, 1.0), gamma);
    lut.at<uint8_t>(v) = cv::saturate_cast<uint8_t>(x);
  }
  if (gradient_amount > 0.01) {
    const int n = image.cols;
    const double dx = std::cos(gradient_angle), dy = std::sin(gradient_angle);
    cv::Mat shade(image.rows, image.cols, CV_32FC1);
    for (int y = 0; y < image.rows; ++y) {
      float* row = shade.ptr<float>(y);
      for (int x = 0; x < image.cols; ++x) {
        const double t = ((x - n / 2.0) * dx + (y - image.rows / 2.0) * dy) / n;  // about [-0.7, 0.7]
        row[x] = static_cast<float>(1.0 + gradient_amount * t);
      }
    }
    cv::Mat float_image;
    image.convertTo(float_image, CV_32FC3);
    cv::Mat shade3;
    cv::merge(std::vector<cv::Mat>{shade, shade, shade}, shade3);
    cv::multiply(float_image, shade3, float_image);
    float_image.convertTo(image, CV_8UC3);
  }
  cv::LUT(image, lut, image);
  if (blur && blur_sigma > 0.05) cv::GaussianBlur(image, image, cv::Size(0, 0), blur_sigma);
  if (noise_sigma > 0.5) {
    cv::Mat noise(image.size(), CV_16SC3);
    cv::RNG cv_rng(noise_seed);
    cv_rng.fill(noise, cv::RNG::NORMAL, 0.0, noise_sigma);
    cv::Mat sum;
    image.convertTo(sum, CV_16SC3);
    sum += noise;
    sum.convertTo(image, CV_8UC3);
  }
  if (jpeg) {
    std::vector<uint8_t> bytes;
    cv::imencode(".jpg", image, bytes, {cv::IMWRITE_JPEG_QUALITY, jpeg_quality});
    image = cv::imdecode(bytes, cv::IMREAD_COLOR);
  }
}

}  // namespace yardstick
