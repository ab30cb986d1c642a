#pragma once

#include <filesystem>

#include "core/run_folder.h"
#include "detector/segmenter.h"

namespace yardstick {

// The run folder's 16-bit instance masks as the segmentation: isolates the error downstream
// of segmentation. The only part of the estimator that reads ground truth.
class OracleSegmenter final : public Segmenter {
 public:
  explicit OracleSegmenter(std::filesystem::path run_dir);
  cv::Mat Segment(const Frame& frame) const override;
  std::string name() const override { return "oracle"; }

 private:
  RunFolderPaths paths_;  // a run folder or a generated split: both keep masks/NNNNNN.png
};

}  // namespace yardstick
