#include "eval/segmentation_metrics.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <stdexcept>
#include <unordered_map>

#include <opencv2/imgcodecs.hpp>

#include "core/coco.h"
#include "core/error.h"
#include "core/image_io.h"
#include "core/option_error.h"
#include "core/parallel_for.h"
#include "core/progress.h"
#include "core/run_folder.h"
#include "detector/front_half.h"

namespace fs = std::filesystem;

namespace yardstick {

// ---- Pure metrics -------------------------------------------------------------------------

MaskOverlap CompareMasks(const cv::Mat& predicted, const cv::Mat& truth) {
  if (predicted.size() != truth.size()) {
    throw std::invalid_argument("masks differ in size: predicted " + std::to_string(predicted.cols) + "x" +
                                std::to_string(predicted.rows) + ", ground truth " + std::to_string(truth.cols) + "x" +
                                std::to_string(truth.rows));
  }
  if (predicted.channels() != 1 || truth.channels() != 1) {
    throw std::invalid_argument("masks must have one channel");
  }
  const cv::Mat p = predicted > 0, t = truth > 0;
  MaskOverlap overlap;
  overlap.predicted = cv::countNonZero(p);
  overlap.truth = cv::countNonZero(t);
  overlap.intersection = cv::countNonZero(p & t);
  overlap.union_pixels = overlap.predicted + overlap.truth - overlap.intersection;
  overlap.iou = overlap.union_pixels == 0
                    ? 1.0
                    : static_cast<double>(overlap.intersection) / static_cast<double>(overlap.union_pixels);
  return overlap;
}

int CountDecoded(const std::vector<std::string>& truth, const std::vector<std::string>& decoded) {
  std::map<std::string, int> available;
  for (const std::string& payload : decoded) ++available[payload];
  int found = 0;
  for (const std::string& payload : truth) {
    auto it = available.find(payload);
    if (it != available.end() && it->second > 0) {
      --it->second;
      ++found;
    }
  }
  return found;
}

SegmentationSummary Summarise(const std::vector<ImageSegmentation>& images) {
  SegmentationSummary s;
  s.images = static_cast<int>(images.size());
  double iou_sum = 0.0;
  int64_t intersection = 0, union_pixels = 0;
  for (const ImageSegmentation& image : images) {
    iou_sum += image.overlap.iou;
    intersection += image.overlap.intersection;
    union_pixels += image.overlap.union_pixels;
    s.codes += image.codes;
    s.decoded += image.decoded;
    s.codes_in_view += image.codes_in_view;
    s.decoded_in_view += image.decoded_in_view;
    s.spurious += image.spurious;
    s.segment_decode_s += image.segment_decode_s;
  }
  s.mean_iou = images.empty() ? 0.0 : iou_sum / static_cast<double>(images.size());
  s.pooled_iou = union_pixels == 0 ? 1.0 : static_cast<double>(intersection) / static_cast<double>(union_pixels);
  s.decoding_rate = s.codes == 0 ? 0.0 : static_cast<double>(s.decoded) / s.codes;
  s.decoding_rate_in_view = s.codes_in_view == 0 ? 0.0 : static_cast<double>(s.decoded_in_view) / s.codes_in_view;
  return s;
}

namespace {

std::string Format(const char* format, double value) {
  char text[64];
  std::snprintf(text, sizeof(text), format, value);
  return text;
}

std::string Percent(double rate) { return Format("%.2f%%", 100.0 * rate); }

std::string Thousands(int n) {
  std::string digits = std::to_string(n), out;
  for (size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0) out += ',';
    out += digits[i];
  }
  return out;
}

}  // namespace

std::string SegmentationMarkdown(const SegmentationSummary& s, const SegmentationReportInfo& info) {
  const bool run = info.source_kind == "run";
  std::string md = "# Segmentation: the paper's Table 1 layout\n\n";
  md += "Source: " + std::string(run ? "run folder" : "dataset split") + " `" + info.source + "`, " +
        std::to_string(s.images) + (run ? " frames" : " images");
  if (info.stride > 1) md += " (every " + std::to_string(info.stride) + "th)";
  md += "; segmenter `" + info.segmenter + "`.\n\n";
  md += "| Model | IoU | Decoding rate |\n";
  md += "|---|---|---|\n";
  md += "| " + info.segmenter + " (ours) | " + Format("%.4f", s.mean_iou) + " | " + Percent(s.decoding_rate) + " (" +
        Thousands(s.decoded) + " / " + Thousands(s.codes) + " codes) |\n";
  md += "| U-Net++ / Xception (paper) | " + Format("%.4f", kPaperIou) + " | " + Percent(kPaperDecodingRate) + " (" +
        Thousands(kPaperCodes) + " codes) |\n\n";
  md += "- IoU: mean over " + std::string(run ? "frames" : "images") +
        " of |predicted ∩ truth| / |predicted ∪ truth| (foreground = mask > 0; 1 where both are empty); "
        "pooled over all pixels: " +
        Format("%.4f", s.pooled_iou) + ".\n";
  if (run) {
    md += "- Decoding rate: codes wholly in the frame with a shortest projected edge >= " +
          Format("%.0f", info.min_side_px) +
          " px (a readable size), counted once per frame; over every code in view (any size, " +
          "partly outside or occluded included): " + Percent(s.decoding_rate_in_view) + " (" +
          Thousands(s.decoded_in_view) + " / " + Thousands(s.codes_in_view) + ").\n";
  } else {
    md += "- Decoding rate: annotated codes whose payload the front half (segment -> quads -> decode) returns.\n";
  }
  md += "- Decoded payloads matching no ground-truth code: " + Thousands(s.spurious) + ".\n";
  if (info.threads > 0 && s.images > 0) {
    const double per_image_s = s.segment_decode_s / s.images;
    md += "- Speed (a timing: differs between runs): segment + decode " + Format("%.1f", 1000.0 * per_image_s) +
          " ms per " + std::string(run ? "frame" : "image") + " on one thread (" +
          Format("%.1f", per_image_s > 0 ? 1.0 / per_image_s : 0.0) +
          " per second per thread); the whole evaluation, " + "reading included, " + Format("%.1f", info.wall_s) +
          " s on " + std::to_string(info.threads) + " threads (" +
          Format("%.1f", info.wall_s > 0 ? s.images / info.wall_s : 0.0) + " per second).\n";
  }
  return md;
}

Json SegmentationJson(const SegmentationSummary& s, const SegmentationReportInfo& info,
                      const std::vector<ImageSegmentation>& images) {
  Json per_image = Json::array();
  for (const ImageSegmentation& image : images) {
    per_image.push_back({{"index", image.index},
                         {"name", image.name},
                         {"iou", image.overlap.iou},
                         {"intersection_px", image.overlap.intersection},
                         {"union_px", image.overlap.union_pixels},
                         {"predicted_px", image.overlap.predicted},
                         {"truth_px", image.overlap.truth},
                         {"codes", image.codes},
                         {"decoded", image.decoded},
                         {"codes_in_view", image.codes_in_view},
                         {"decoded_in_view", image.decoded_in_view},
                         {"spurious", image.spurious},
                         {"candidates", image.candidates}});
  }
  Json decoding = {{"codes", s.codes}, {"decoded", s.decoded}, {"rate", s.decoding_rate}};
  if (info.source_kind == "run") {
    decoding["min_side_px"] = info.min_side_px;
    decoding["in_view"] = {
        {"codes", s.codes_in_view}, {"decoded", s.decoded_in_view}, {"rate", s.decoding_rate_in_view}};
  }
  decoding["spurious"] = s.spurious;
  return {{"source", {{"kind", info.source_kind}, {"path", info.source}, {"stride", info.stride}}},
          {"segmenter", info.segmenter},
          {"images", s.images},
          {"iou", {{"mean", s.mean_iou}, {"pooled", s.pooled_iou}}},
          {"decoding", decoding},
          {"paper",
           {{"model", "U-Net++ / Xception"},
            {"iou", kPaperIou},
            {"decoding_rate", kPaperDecodingRate},
            {"codes", kPaperCodes}}},
          {"timing",
           {{"segment_decode_ms_per_image", s.images > 0 ? 1000.0 * s.segment_decode_s / s.images : 0.0},
            {"wall_s", info.wall_s},
            {"threads", info.threads}}},
          {"per_image", per_image}};
}

// ---- Evaluation drivers -------------------------------------------------------------------

void SegmentationEvalOptions::Check() const {
  if (jobs < 0) throw OptionError("jobs", "= " + std::to_string(jobs) + ": must be 0 (all cores) or more");
  if (stride < 1) throw OptionError("stride", "= " + std::to_string(stride) + ": must be 1 or more");
  if (!(min_side_px >= 0.0)) throw OptionError("min_side_px", "= " + std::to_string(min_side_px) + ": must be >= 0 px");
}

namespace {

// Hands DetectCodes a mask computed once, so the IoU and the decoding see the same mask.
class FixedMaskSegmenter final : public Segmenter {
 public:
  FixedMaskSegmenter(cv::Mat mask, std::string name) : mask_(std::move(mask)), name_(std::move(name)) {}
  cv::Mat Segment(const Frame&) const override { return mask_; }
  std::string name() const override { return name_; }

 private:
  cv::Mat mask_;
  std::string name_;
};

// One image to evaluate: where its pixels and mask are, and which payloads it holds.
struct Item {
  int index = 0;
  std::string name;
  fs::path image, mask;
  std::vector<std::string> readable;  // counted in the decoding rate
  std::vector<std::string> in_view;   // every code in view
};

cv::Mat ReadImage(const fs::path& path) {
  CheckImageFile(path);  // before imread, which would allocate what a forged header claims
  cv::Mat image = cv::imread(path.string(), cv::IMREAD_COLOR);
  if (image.empty()) throw InputError("cannot read image '" + path.string() + "'");
  return image;
}

cv::Mat ReadMask(const fs::path& path) {
  CheckImageFile(path);
  cv::Mat mask = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
  if (mask.empty()) throw InputError("cannot read mask '" + path.string() + "'");
  if (mask.channels() != 1)
    throw InputError("mask '" + path.string() + "': expected one channel, found " + std::to_string(mask.channels()));
  return mask;
}

ImageSegmentation EvaluateItem(const Item& item, const Segmenter& segmenter) {
  Frame frame;
  frame.index = item.index;
  frame.image = ReadImage(item.image);
  const cv::Mat truth = ReadMask(item.mask);
  if (truth.size() != frame.image.size()) {
    throw InputError("mask '" + item.mask.string() + "' is " + std::to_string(truth.cols) + "x" +
                     std::to_string(truth.rows) + " but its image is " + std::to_string(frame.image.cols) + "x" +
                     std::to_string(frame.image.rows));
  }
  const auto start = std::chrono::steady_clock::now();
  cv::Mat predicted = segmenter.Segment(frame);
  if (predicted.size() != truth.size() || predicted.channels() != 1) {
    throw std::runtime_error("segmenter " + segmenter.name() + " returned a mask of the wrong size for " + item.name);
  }
  ImageSegmentation result;
  result.index = item.index;
  result.name = item.name;
  result.overlap = CompareMasks(predicted, truth);
  const FixedMaskSegmenter fixed(predicted, segmenter.name());
  const FrameDetections detections = DetectCodes(frame, fixed);
  result.segment_decode_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::vector<std::string> decoded;
  for (const CodeDetection& code : detections.codes) decoded.push_back(code.payload);
  result.candidates = detections.candidates;
  result.codes = static_cast<int>(item.readable.size());
  result.decoded = CountDecoded(item.readable, decoded);
  result.codes_in_view = static_cast<int>(item.in_view.size());
  result.decoded_in_view = CountDecoded(item.in_view, decoded);
  result.spurious = static_cast<int>(decoded.size()) - CountDecoded(decoded, item.in_view);
  return result;
}

std::vector<ImageSegmentation> EvaluateItems(const std::vector<Item>& items, const Segmenter& segmenter,
                                             const SegmentationEvalOptions& options) {
  std::vector<ImageSegmentation> results(items.size());
  Progress progress("segment", static_cast<int64_t>(items.size()), options.quiet);
  ParallelFor(items.size(), ParallelOptions{.num_threads = options.jobs, .min_items_per_thread = 1}, [&](size_t i) {
    results[i] = EvaluateItem(items[i], segmenter);
    progress.Advance();
  });
  progress.Finish();
  return results;
}

void RequireFile(const fs::path& path, const std::string& what) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw InputError(what + ": '" + path.string() + "' is missing");
}

void RequireFolder(const fs::path& path, const std::string& what) {
  std::error_code ec;
  if (!fs::is_directory(path, ec)) throw InputError(what + ": '" + path.string() + "' is not a folder");
}

}  // namespace

std::vector<ImageSegmentation> EvaluateDatasetSegmentation(const fs::path& split_dir, const Segmenter& segmenter,
                                                           const SegmentationEvalOptions& options) {
  options.Check();
  RequireFolder(split_dir, "--dataset");
  RequireFolder(split_dir / "images", "--dataset");
  RequireFolder(split_dir / "masks", "--dataset");
  const fs::path annotations_path = split_dir / "annotations.json";
  RequireFile(annotations_path, "--dataset");
  const std::vector<CocoImage> images = ReadCocoAnnotations(annotations_path);
  std::vector<Item> all;
  for (size_t i = 0; i < images.size(); ++i) {
    const std::string base = fs::path(images[i].file_name).filename().string();
    Item item;
    item.name = "images/" + base;
    item.image = split_dir / "images" / base;
    item.mask = split_dir / "masks" / (fs::path(base).stem().string() + ".png");
    try {
      item.index = std::stoi(fs::path(base).stem().string());
    } catch (const std::exception&) {
      item.index = static_cast<int>(i);  // the oracle segmenter needs NNNNNN names
    }
    for (const CocoCode& code : images[i].codes) {
      item.readable.push_back(code.payload);
      item.in_view.push_back(code.payload);
    }
    all.push_back(std::move(item));
  }
  std::sort(all.begin(), all.end(), [](const Item& x, const Item& y) { return x.name < y.name; });
  std::vector<Item> items;
  for (size_t i = 0; i < all.size(); i += static_cast<size_t>(options.stride)) {
    RequireFile(all[i].image, "--dataset");
    RequireFile(all[i].mask, "--dataset");
    items.push_back(std::move(all[i]));
  }
  if (items.empty()) throw InputError("--dataset '" + split_dir.string() + "': annotations.json lists no image");
  return EvaluateItems(items, segmenter, options);
}

std::vector<ImageSegmentation> EvaluateRunSegmentation(const fs::path& run_dir, const Segmenter& segmenter,
                                                       const SegmentationEvalOptions& options) {
  options.Check();
  RequireFolder(run_dir, "--run");
  RequireFolder(run_dir / "frames", "--run");
  RequireFolder(run_dir / "masks", "--run");
  const RunFolder run(run_dir);
  std::unordered_map<std::string, std::string> payload_of;
  for (const MarkerRecord& marker : run.ReadMarkers()) payload_of[marker.id] = marker.payload;
  const std::vector<FrameRecord> records = run.ReadFrameRecords();
  const std::string frames_file = "'" + run.paths().frames_jsonl().string() + "'";
  std::vector<Item> items;
  for (size_t position = 0; position < records.size(); position += static_cast<size_t>(options.stride)) {
    const FrameRecord& record = records[position];
    Item item;
    item.index = record.frame;
    item.mask = run.paths().mask(item.index);
    item.image = run.FrameImage(item.index);
    item.name = "frames/" + item.image.filename().string();
    RequireFile(item.image, "--run");
    RequireFile(item.mask, "--run");
    for (size_t k = 0; k < record.markers.size(); ++k) {
      const FrameMarkerRecord& marker = record.markers[k];
      auto payload = payload_of.find(marker.id);
      if (payload == payload_of.end()) {
        throw InputError(frames_file + " frame " + std::to_string(record.frame) + ": markers[" + std::to_string(k) +
                         "].id = \"" + marker.id + "\" is not in markers.json");
      }
      item.in_view.push_back(payload->second);
      if (marker.in_image && marker.side_px >= options.min_side_px) item.readable.push_back(payload->second);
    }
    items.push_back(std::move(item));
  }
  if (items.empty()) throw InputError(frames_file + " lists no frame");
  return EvaluateItems(items, segmenter, options);
}

SegmentationEvaluation EvaluateSegmentation(bool run, const fs::path& source, const Segmenter& segmenter,
                                            const SegmentationEvalOptions& options) {
  SegmentationEvaluation evaluation;
  const auto start = std::chrono::steady_clock::now();
  evaluation.images = run ? EvaluateRunSegmentation(source, segmenter, options)
                          : EvaluateDatasetSegmentation(source, segmenter, options);
  evaluation.info.source_kind = run ? "run" : "dataset";
  evaluation.info.source = source.string();
  evaluation.info.segmenter = segmenter.name();
  evaluation.info.stride = options.stride;
  evaluation.info.min_side_px = options.min_side_px;
  evaluation.info.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  evaluation.info.threads = ThreadCount(options.jobs);
  return evaluation;
}

}  // namespace yardstick
