#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/coco.h"
#include "generator/placement.h"

namespace yardstick {

class BackgroundLibrary;
class Rng;
struct GeneratorOptions;

// A code as annotations.json records it (payload, corners, occluded).
using CodeAnnotation = CocoCode;

struct TrainingSample {
  cv::Mat image;  // 8UC3 BGR
  cv::Mat mask;   // 8UC1: 255 on the symbol areas, 0 elsewhere
  std::vector<CodeAnnotation> codes;
};

// Wall-clock milliseconds spent in each stage, summed over calls (for the benchmark).
struct StageTimes {
  double background_ms = 0.0;
  double negatives_ms = 0.0;
  double encode_symbol_ms = 0.0;  // libqrencode
  double warp_ms = 0.0;
  double composite_ms = 0.0;  // blending, mask, dirt, occlusion
  double photometric_ms = 0.0;
};

// One training image. Everything random comes from `rng`, so an image depends only on its
// (seed, split, index) stream. Payloads are drawn from `payloads` when it is not empty, else
// generated at random inside the schema.
TrainingSample GenerateTrainingSample(Rng& rng, const GeneratorOptions& options, const BackgroundLibrary& backgrounds,
                                      StageTimes* times = nullptr, const std::vector<std::string>* payloads = nullptr);

}  // namespace yardstick
