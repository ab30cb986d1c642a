#pragma once

#include "detector/segmenter.h"

namespace yardstick {

struct ClassicalSegmenterOptions {
  // Adaptive-threshold window (pixels, odd) and offset: dark = darker than the local mean - c.
  int block_size = 31;
  double offset = 5.0;
  void Check() const;
};

// Finds QR symbols by their structure, without a model: adaptive threshold, finder patterns
// from the contour hierarchy (a ring within a ring within a ring), finder triples assembled
// into 29-module quads through a homography, each quad filled into the mask.
class ClassicalSegmenter final : public Segmenter {
 public:
  explicit ClassicalSegmenter(ClassicalSegmenterOptions options = {});
  cv::Mat Segment(const Frame& frame) const override;
  std::string name() const override { return "classical"; }

 private:
  ClassicalSegmenterOptions options_;
};

}  // namespace yardstick
