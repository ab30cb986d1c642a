#pragma once

#include <array>

#include "generator/generator_options.h"
#include "generator/training_sample.h"

namespace yardstick {

struct DatasetSummary {
  std::array<int, 3> images = {0, 0, 0};  // per split
  std::array<int, 3> codes = {0, 0, 0};
  double seconds = 0.0;
  StageTimes stage_times;  // summed over all images
  double png_ms = 0.0;     // PNG encoding of images and masks, summed
};

// Writes DIR/<split>/{images,masks}/NNNNNN.png, DIR/<split>/annotations.json (COCO) and
// DIR/manifest.json. The folder appears complete or not at all. Output depends only on the
// options and the seed, never on `jobs`. Throws InputError on bad options or backgrounds.
DatasetSummary GenerateDataset(const DatasetOptions& options);

}  // namespace yardstick
