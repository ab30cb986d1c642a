#include "detector/oracle_segmenter.h"

#include <cstdio>

#include <opencv2/imgcodecs.hpp>

#include "core/error.h"
#include "detector/classical_segmenter.h"
#include "detector/onnx_segmenter.h"

namespace fs = std::filesystem;

namespace yardstick {

OracleSegmenter::OracleSegmenter(fs::path run_dir) : masks_dir_(std::move(run_dir) / "masks") {
  std::error_code ec;
  if (!fs::is_directory(masks_dir_, ec)) {
    throw InputError("--segmenter oracle needs a run folder with masks/, and '" + masks_dir_.string() + "' is missing");
  }
}

cv::Mat OracleSegmenter::Segment(const Frame& frame) const {
  char name[32];
  std::snprintf(name, sizeof(name), "%06d.png", frame.index);
  const fs::path path = masks_dir_ / name;
  const cv::Mat labels = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
  if (labels.empty()) throw InputError("oracle segmenter: cannot read '" + path.string() + "'");
  return labels > 0;
}

std::unique_ptr<Segmenter> MakeSegmenter(const std::string& spec, const fs::path& run_dir) {
  if (spec == "classical") return std::make_unique<ClassicalSegmenter>();
  if (spec == "oracle") {
    if (run_dir.empty()) throw InputError("--segmenter oracle needs --run (it reads the run folder's instance masks)");
    return std::make_unique<OracleSegmenter>(run_dir);
  }
  if (spec.rfind("onnx:", 0) == 0 || spec.rfind("model:", 0) == 0) return MakeLearnedSegmenter(spec);
  throw InputError("--segmenter '" + spec + "': expected classical, oracle, onnx:FILE or model:FILE");
}

}  // namespace yardstick
