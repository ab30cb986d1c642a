#include "detector/oracle_segmenter.h"

#include <opencv2/imgcodecs.hpp>

#include "core/error.h"
#include "core/image_io.h"
#include "detector/classical_segmenter.h"
#include "detector/onnx_segmenter.h"

namespace fs = std::filesystem;

namespace yardstick {

OracleSegmenter::OracleSegmenter(fs::path run_dir) : paths_(std::move(run_dir)) {
  std::error_code ec;
  if (!fs::is_directory(paths_.masks_dir(), ec)) {
    throw InputError("--segmenter oracle needs a run folder with masks/, and '" + paths_.masks_dir().string() +
                     "' is missing");
  }
}

cv::Mat OracleSegmenter::Segment(const Frame& frame) const {
  const fs::path path = paths_.mask(frame.index);
  CheckImageFile(path);  // before imread, which would allocate what a forged header claims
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
