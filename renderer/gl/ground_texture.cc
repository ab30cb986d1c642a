#include "renderer/gl/ground_texture.h"

#include <filesystem>

#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "core/image_io.h"
#include "core/rng.h"

namespace yardstick {
namespace {

constexpr int kSize = 1024;

// Value noise with `cells` cells across, periodic over the image so the texture tiles.
cv::Mat PeriodicNoise(Rng& rng, int cells) {
  cv::Mat grid(cells, cells, CV_32F);
  for (int r = 0; r < cells; ++r)
    for (int c = 0; c < cells; ++c) grid.at<float>(r, c) = static_cast<float>(rng.Uniform(-1.0, 1.0));
  constexpr int kPad = 3;
  cv::Mat padded;
  cv::copyMakeBorder(grid, padded, kPad, kPad, kPad, kPad, cv::BORDER_WRAP);
  const int scale = kSize / cells;
  cv::Mat big;
  cv::resize(padded, big, cv::Size(padded.cols * scale, padded.rows * scale), 0, 0, cv::INTER_CUBIC);
  return big(cv::Rect(kPad * scale, kPad * scale, kSize, kSize)).clone();
}

// Sum of octaves from `first_cells` cells up to per-pixel grain, amplitude falling by `falloff`.
cv::Mat Fractal(Rng& rng, int first_cells, double falloff) {
  cv::Mat sum(kSize, kSize, CV_32F, cv::Scalar(0));
  double amplitude = 1.0;
  for (int cells = first_cells; cells <= kSize / 2; cells *= 2) {
    sum += PeriodicNoise(rng, cells) * amplitude;
    amplitude *= falloff;
  }
  return sum;
}

cv::Mat Grain(Rng& rng) {
  cv::Mat grain(kSize, kSize, CV_32F);
  for (int r = 0; r < kSize; ++r)
    for (int c = 0; c < kSize; ++c) grain.at<float>(r, c) = static_cast<float>(rng.Normal());
  return grain;
}

cv::Mat ToBgr(const cv::Mat& luminance, const cv::Scalar& tint_bgr) {
  cv::Mat clamped;
  cv::min(cv::max(luminance, 0.0), 1.0, clamped);
  cv::Mat bgr;
  cv::merge(std::vector<cv::Mat>{clamped * tint_bgr[0], clamped * tint_bgr[1], clamped * tint_bgr[2]}, bgr);
  bgr.convertTo(bgr, CV_8UC3, 255.0);
  return bgr;
}

cv::Mat Concrete() {
  Rng rng = MakeItemRng(0, "ground_concrete", 0);
  const cv::Mat cloud = Fractal(rng, 4, 0.55);
  const cv::Mat grain = Grain(rng);
  cv::Mat pores = Fractal(rng, 128, 0.6);
  cv::threshold(pores, pores, 0.75, 1.0, cv::THRESH_BINARY);  // sparse dark pits
  cv::Mat luminance = 0.56 + 0.07 * cloud + 0.035 * grain - 0.12 * pores;
  return ToBgr(luminance, cv::Scalar(0.97, 1.0, 1.02));
}

cv::Mat Asphalt() {
  Rng rng = MakeItemRng(0, "ground_asphalt", 0);
  const cv::Mat cloud = Fractal(rng, 4, 0.5);
  const cv::Mat grain = Grain(rng);
  cv::Mat stones = Fractal(rng, 256, 0.5);
  cv::threshold(stones, stones, 0.55, 1.0, cv::THRESH_BINARY);  // light aggregate
  cv::Mat luminance = 0.22 + 0.04 * cloud + 0.05 * grain + 0.16 * stones;
  return ToBgr(luminance, cv::Scalar(1.0, 1.0, 1.0));
}

}  // namespace

cv::Mat MakeGroundVariation() {
  constexpr int kCells = 64;
  Rng rng = MakeItemRng(0, "ground_variation", 0);
  cv::Mat sum(kCells, kCells, CV_32F, cv::Scalar(0));
  double amplitude = 1.0;
  for (int cells = 4; cells <= 32; cells *= 2) {
    cv::Mat grid(cells, cells, CV_32F);
    for (int r = 0; r < cells; ++r)
      for (int c = 0; c < cells; ++c) grid.at<float>(r, c) = static_cast<float>(rng.Uniform(-1.0, 1.0));
    cv::Mat padded, big;
    cv::copyMakeBorder(grid, padded, 3, 3, 3, 3, cv::BORDER_WRAP);
    const int scale = kCells / cells;
    cv::resize(padded, big, cv::Size(padded.cols * scale, padded.rows * scale), 0, 0, cv::INTER_CUBIC);
    sum += big(cv::Rect(3 * scale, 3 * scale, kCells, kCells)) * amplitude;
    amplitude *= 0.5;
  }
  cv::Mat out;
  sum.convertTo(out, CV_8UC1, 60.0, 128.0);
  return out;
}

cv::Mat MakeGroundTexture(const GroundSpec& ground) {
  // Built once per process (about 0.3 s each): every renderer of a run, one per thread, and
  // every sweep trial share them. Function-local statics initialise thread-safely.
  if (ground.texture == "concrete") {
    static const cv::Mat concrete = Concrete();
    return concrete;
  }
  if (ground.texture == "asphalt") {
    static const cv::Mat asphalt = Asphalt();
    return asphalt;
  }
  if (!std::filesystem::is_regular_file(ground.texture)) {
    throw InputError("ground.texture: '" + ground.texture + "' is neither concrete, asphalt nor an image file");
  }
  return ReadImageBgr8(ground.texture);
}

}  // namespace yardstick
