#include "generator/training_sample.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "core/qr_raster.h"
#include "core/qr_symbol.h"
#include "core/rng.h"
#include "generator/background_library.h"
#include "generator/composite.h"
#include "generator/generator_options.h"
#include "generator/hard_negatives.h"
#include "generator/payload_sampler.h"
#include "generator/photometric.h"

namespace yardstick {
namespace {

// Codes with fewer than this many pixels per module are warped at twice the resolution and
// box-filtered down; larger ones are sampled directly from a texture of about their size.
constexpr double kSupersampleBelowPixelsPerModule = 4.0;

class StageTimer {
 public:
  explicit StageTimer(double* sink) : sink_(sink), start_(std::chrono::steady_clock::now()) {}
  ~StageTimer() {
    if (sink_) *sink_ += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  double* sink_;
  std::chrono::steady_clock::time_point start_;
};

// Tone patch, footprint and symbol area of one code at `ppm` pixels per module.
cv::Mat CodePatch(const QrSymbol& symbol, int ppm) {
  const cv::Mat tone = RasterizeQrSymbol(symbol, ppm, kQuietZoneModules);
  const cv::Mat footprint(tone.size(), CV_8UC1, cv::Scalar(255));
  cv::Mat inner(tone.size(), CV_8UC1, cv::Scalar(0));
  inner(cv::Rect(kQuietZoneModules * ppm, kQuietZoneModules * ppm, symbol.modules * ppm, symbol.modules * ppm))
      .setTo(255);
  cv::Mat patch;
  cv::merge(std::vector<cv::Mat>{tone, footprint, inner}, patch);
  return patch;
}

void DrawDirt(cv::Mat& image, const CodePlacement& placement, Rng& rng) {
  const int spots = static_cast<int>(rng.UniformInt(2, 6));
  const cv::Rect bounds =
      BoundingRoi({placement.symbol_corners.begin(), placement.symbol_corners.end()}, image.size(), 0);
  for (int i = 0; i < spots; ++i) {
    cv::Mat overlay = image.clone();
    const cv::Point centre(static_cast<int>(rng.Uniform(bounds.x, bounds.x + bounds.width)),
                           static_cast<int>(rng.Uniform(bounds.y, bounds.y + bounds.height)));
    const cv::Size axes(static_cast<int>(placement.side_px * rng.Uniform(0.03, 0.15)) + 1,
                        static_cast<int>(placement.side_px * rng.Uniform(0.03, 0.15)) + 1);
    const double shade = rng.Uniform(40, 140);
    cv::ellipse(overlay, centre, axes, rng.Uniform(0, 180), 0, 360, cv::Scalar(shade * 0.8, shade * 0.9, shade),
                cv::FILLED, cv::LINE_AA);
    const double alpha = rng.Uniform(0.15, 0.4);
    cv::addWeighted(overlay(bounds), alpha, image(bounds), 1.0 - alpha, 0.0, image(bounds));
  }
}

// A convex occluder over one side of the symbol, covering up to about a quarter of it.
void DrawOccluder(cv::Mat& image, cv::Mat& mask, const CodePlacement& placement, Rng& rng) {
  const int edge = static_cast<int>(rng.UniformInt(0, 3));
  const cv::Point2d a = placement.symbol_corners[edge];
  const cv::Point2d b = placement.symbol_corners[(edge + 1) % 4];
  const cv::Point2d centre = (placement.symbol_corners[0] + placement.symbol_corners[2]) * 0.5;
  const double depth = rng.Uniform(0.1, 0.25);
  const double t0 = rng.Uniform(0.0, 0.4), t1 = rng.Uniform(0.6, 1.0);
  const cv::Point2d p0 = a + (b - a) * t0, p1 = a + (b - a) * t1;
  const cv::Point2d outward = (p0 + p1) * 0.5 - centre;
  std::vector<cv::Point> polygon = {
      cv::Point(cvRound(p0.x + outward.x * 0.25), cvRound(p0.y + outward.y * 0.25)),
      cv::Point(cvRound(p1.x + outward.x * 0.25), cvRound(p1.y + outward.y * 0.25)),
      cv::Point(cvRound(p1.x - outward.x * depth * 2), cvRound(p1.y - outward.y * depth * 2)),
      cv::Point(cvRound(p0.x - outward.x * depth * 2), cvRound(p0.y - outward.y * depth * 2))};
  const cv::Scalar colour(rng.Uniform(0, 255), rng.Uniform(0, 255), rng.Uniform(0, 255));
  cv::fillConvexPoly(image, polygon, colour, cv::LINE_8);
  cv::fillConvexPoly(mask, polygon, cv::Scalar(0), cv::LINE_8);
}

}  // namespace

TrainingSample GenerateTrainingSample(Rng& rng, const GeneratorOptions& options, const BackgroundLibrary& backgrounds,
                                      StageTimes* times, const std::vector<std::string>* payloads) {
  TrainingSample sample;
  {
    StageTimer timer(times ? &times->background_ms : nullptr);
    sample.image = backgrounds.Sample(rng, options.image_size);
    sample.mask = cv::Mat(sample.image.size(), CV_8UC1, cv::Scalar(0));
  }
  const bool negatives = rng.Bernoulli(options.hard_negative_rate);
  if (negatives) {
    StageTimer timer(times ? &times->negatives_ms : nullptr);
    DrawHardNegatives(sample.image, rng);
  }
  const std::vector<CodePlacement> layout = SampleLayout(rng, options);
  for (const CodePlacement& placement : layout) {
    CodeAnnotation annotation;
    annotation.corners = placement.symbol_corners;
    annotation.spec = placement.spec;
    QrSymbol symbol;
    {
      StageTimer timer(times ? &times->encode_symbol_ms : nullptr);
      annotation.payload =
          payloads && !payloads->empty()
              ? (*payloads)[static_cast<size_t>(rng.UniformInt(0, static_cast<int64_t>(payloads->size()) - 1))]
              : SampleTrainingPayload(rng, std::min(kMaxPayloadLength, QrAlphanumericCapacity(placement.spec)));
      symbol = EncodeQrSymbol(annotation.payload, placement.spec);
    }
    WarpedPatch warped;
    {
      StageTimer timer(times ? &times->warp_ms : nullptr);
      // Enough patch pixels per module that the supersampled warp never magnifies much.
      const double image_ppm = placement.side_px / placement.spec.modules();
      const int supersample = image_ppm < kSupersampleBelowPixelsPerModule ? 2 : 1;
      const double output_ppm = supersample * image_ppm * 1.3;
      const int ppm = std::clamp(static_cast<int>(std::ceil(output_ppm)), 2, 24);
      const cv::Mat patch = CodePatch(symbol, ppm);
      // Patch pixel x has its centre at sheet u = (x + 0.5) / ppm - quiet zone.
      const double offset = 0.5 / ppm - kQuietZoneModules;
      const cv::Matx33d sheet_from_patch(1.0 / ppm, 0, offset, 0, 1.0 / ppm, offset, 0, 0, 1);
      const cv::Rect roi =
          BoundingRoi({placement.outer_corners.begin(), placement.outer_corners.end()}, sample.image.size());
      warped = WarpPatch(patch, placement.image_from_sheet * sheet_from_patch, roi, supersample);
    }
    StageTimer timer(times ? &times->composite_ms : nullptr);
    const double ink = rng.Uniform(0.0, 70.0);
    const double paper = rng.Uniform(170.0, 255.0);
    const cv::Vec3f tint(rng.Uniform(0.9, 1.0), rng.Uniform(0.93, 1.0), rng.Uniform(0.9, 1.0));
    BlendPatch(sample.image, warped, cv::Vec3f(ink * tint[0], ink * tint[1], ink * tint[2]),
               cv::Vec3f(paper * tint[0], paper * tint[1], paper * tint[2]));
    StampInnerMask(sample.mask, warped, 255);
    if (rng.Bernoulli(options.dirt_rate)) DrawDirt(sample.image, placement, rng);
    if (rng.Bernoulli(options.occlusion_rate)) {
      DrawOccluder(sample.image, sample.mask, placement, rng);
      annotation.occluded = true;
    }
    sample.codes.push_back(std::move(annotation));
  }
  double smallest_module_px = 1e300;
  for (const CodeAnnotation& code : sample.codes) {
    for (int i = 0; i < 4; ++i) {
      smallest_module_px =
          std::min(smallest_module_px, cv::norm(code.corners[(i + 1) % 4] - code.corners[i]) / code.spec.modules());
    }
  }
  StageTimer timer(times ? &times->photometric_ms : nullptr);
  ApplyPhotometric(sample.image, rng, options.photometric_strength, smallest_module_px);
  return sample;
}

}  // namespace yardstick
