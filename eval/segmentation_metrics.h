#pragma once

// The paper's Table 1 figures for a segmenter: mean IoU of the predicted QR mask against the
// ground-truth mask, and the decoding rate (codes decoded with the right payload / all
// ground-truth codes). On a generated dataset split (DIR/<split>: images/, masks/,
// annotations.json) or a rendered run folder (frames/, masks/ with 16-bit instance ids,
// frames.jsonl, markers.json). See docs/design/segmentation.md.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/json_io.h"
#include "detector/segmenter.h"

namespace yardstick {

// ---- Pure metrics -------------------------------------------------------------------------

struct MaskOverlap {
  int64_t predicted = 0;     // pixels > 0 in the prediction
  int64_t truth = 0;         // pixels > 0 in the ground truth
  int64_t intersection = 0;  // pixels > 0 in both
  int64_t union_pixels = 0;  // pixels > 0 in either
  // intersection / union; 1 when both masks are empty (nothing to find, nothing found).
  double iou = 1.0;
};

// Compares two single-channel masks of the same size (any depth: 8-bit 0/255, 16-bit instance
// ids); a pixel is foreground when > 0. The paper thresholds its network output at 0.5; our
// segmenters already give binary masks. Throws std::invalid_argument on a size or channel
// mismatch.
MaskOverlap CompareMasks(const cv::Mat& predicted, const cv::Mat& truth);

// How many of `truth` payloads are found in `decoded`, each decoded payload matching at most
// one ground-truth code (a multiset intersection).
int CountDecoded(const std::vector<std::string>& truth, const std::vector<std::string>& decoded);

// One image (dataset) or frame (run folder).
struct ImageSegmentation {
  int index = 0;     // image number / frame index
  std::string name;  // file name relative to the dataset split or run folder
  MaskOverlap overlap;
  int codes = 0;            // ground-truth codes counted in the decoding rate
  int decoded = 0;          // of those, decoded with the right payload
  int codes_in_view = 0;    // run folders: every code in frames.jsonl (any size); dataset: = codes
  int decoded_in_view = 0;  // of those, decoded
  int spurious = 0;         // decoded payloads that match no ground-truth code of the image
  int candidates = 0;       // QR areas the front half fitted (decoded or not)
  // Wall time of segmenting and decoding this image on its thread (reading excluded): a timing,
  // the one field that differs between two runs on the same input.
  double segment_decode_s = 0.0;
};

struct SegmentationSummary {
  int images = 0;
  double mean_iou = 0.0;    // mean of the per-image IoU (Table 1's figure)
  double pooled_iou = 0.0;  // sum of intersections / sum of unions over all images
  int codes = 0, decoded = 0;
  double decoding_rate = 0.0;  // decoded / codes (0 when there is no code)
  int codes_in_view = 0, decoded_in_view = 0;
  double decoding_rate_in_view = 0.0;
  int spurious = 0;
  double segment_decode_s = 0.0;  // sum over images
};

SegmentationSummary Summarise(const std::vector<ImageSegmentation>& images);

// What the report says about where the figures come from.
struct SegmentationReportInfo {
  std::string source_kind;  // "dataset" | "run"
  std::string source;       // the folder
  std::string segmenter;
  int stride = 1;
  double min_side_px = 0.0;  // run folders: readable-size threshold for the decoding rate
  // Timing (0 = not measured): the evaluation's wall time, reading included, on `threads`.
  double wall_s = 0.0;
  int threads = 0;
};

// Table 1 layout: Model | IoU | Decoding rate, with the paper's U-Net++/Xception row beside.
std::string SegmentationMarkdown(const SegmentationSummary& summary, const SegmentationReportInfo& info);
Json SegmentationJson(const SegmentationSummary& summary, const SegmentationReportInfo& info,
                      const std::vector<ImageSegmentation>& images);

// The paper's Table 1 row (U-Net++ with an Xception encoder).
inline constexpr double kPaperIou = 0.9898;
inline constexpr double kPaperDecodingRate = 0.9907;
inline constexpr int kPaperCodes = 1931;

// ---- Evaluation drivers (read the data, run the front half) ------------------------------

struct SegmentationEvalOptions {
  int jobs = 0;    // 0 = all cores; results do not depend on it
  int stride = 1;  // every stride-th image / frame, starting with the first
  bool quiet = false;
  // Run folders: a code in view counts in the decoding rate when wholly in the image with its
  // shortest projected edge >= this many pixels (about 2 px per module of a version-3 symbol:
  // the smallest size the generator draws, 58 px, rounded).
  double min_side_px = 60.0;
  void Check() const;  // InputError on jobs < 0 or stride < 1
};

// DIR/<split>: images/NNNNNN.png, masks/NNNNNN.png (8-bit), annotations.json (COCO with
// per-instance `payload`). Throws InputError naming the file and field on malformed input.
std::vector<ImageSegmentation> EvaluateDatasetSegmentation(const std::filesystem::path& split_dir,
                                                           const Segmenter& segmenter,
                                                           const SegmentationEvalOptions& options);

// RUN_DIR: frames/, masks/ (16-bit instance ids), frames.jsonl, markers.json.
std::vector<ImageSegmentation> EvaluateRunSegmentation(const std::filesystem::path& run_dir, const Segmenter& segmenter,
                                                       const SegmentationEvalOptions& options);

// `eval segmentation` on a generated split (`run` false) or a run folder: every image's result
// and the report's settings.
struct SegmentationEvaluation {
  SegmentationReportInfo info;
  std::vector<ImageSegmentation> images;
};
SegmentationEvaluation EvaluateSegmentation(bool run, const std::filesystem::path& source, const Segmenter& segmenter,
                                            const SegmentationEvalOptions& options);

}  // namespace yardstick
