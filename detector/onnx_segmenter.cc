#include "detector/onnx_segmenter.h"

#include <algorithm>
#include <fstream>
#include <iterator>
#include <mutex>
#include <stdexcept>
#include <vector>

#include <opencv2/dnn.hpp>
#include <opencv2/imgproc.hpp>

#include <openssl/evp.h>

#include "core/error.h"
#include "core/input_file.h"
#include "core/json_io.h"
#include "detector/coarse_regions.h"
#include "detector/dihedral_views.h"

namespace fs = std::filesystem;

namespace yardstick {

void OnnxSegmenterOptions::Check() const {
  if (channels != 1 && channels != 3)
    throw InputError(name + ": input channels " + std::to_string(channels) + ": expected 1 or 3");
  if (!(scale > 0)) throw InputError(name + ": input scale must be > 0");
  if (multiple < 1) throw InputError(name + ": input multiple " + std::to_string(multiple) + ": must be >= 1");
  if (!(threshold > 0 && threshold < 1))
    throw InputError(name + ": threshold " + std::to_string(threshold) + ": expected (0, 1)");
  if (max_side < 0) throw InputError(name + ": max_side " + std::to_string(max_side) + ": must be >= 0");
  if (min_component_px < 0) {
    throw InputError(name + ": min_component_px " + std::to_string(min_component_px) + ": must be >= 0");
  }
  if (test_time_views < 1 || test_time_views > kDihedralViews) {
    throw InputError(name + ": test_time_views " + std::to_string(test_time_views) + ": expected 1 to " +
                     std::to_string(kDihedralViews));
  }
  if (small_image_px < 0)
    throw InputError(name + ": small_image_px " + std::to_string(small_image_px) + ": must be >= 0");
  if (!(uncertain_share >= 0 && uncertain_share < 1))
    throw InputError(name + ": uncertain_share " + std::to_string(uncertain_share) + ": expected [0, 1)");
  if (coarse_side < 0) throw InputError(name + ": coarse_side " + std::to_string(coarse_side) + ": must be >= 0");
  if (!(coarse_threshold > 0 && coarse_threshold < 1))
    throw InputError(name + ": coarse_threshold " + std::to_string(coarse_threshold) + ": expected (0, 1)");
  if (crop_margin_px < 0)
    throw InputError(name + ": crop_margin_px " + std::to_string(crop_margin_px) + ": must be >= 0");
  if (keyframe_interval < 1) {
    throw InputError(name + ": keyframe_interval " + std::to_string(keyframe_interval) + ": must be >= 1");
  }
  if (!(fine_scale > 0 && fine_scale <= 1))
    throw InputError(name + ": fine_scale " + std::to_string(fine_scale) + ": expected (0, 1]");
}

namespace {

// Field `key` of `object`, or InputError naming file and field.
const Json& Field(const Json& object, const char* key, const fs::path& file, const std::string& where = "") {
  if (!object.is_object() || !object.contains(key)) {
    throw InputError("'" + file.string() + "': missing field '" + where + key + "'");
  }
  return object.at(key);
}

double Number(const Json& object, const char* key, const fs::path& file, const std::string& where = "") {
  const Json& v = Field(object, key, file, where);
  if (!v.is_number()) throw InputError("'" + file.string() + "': field '" + where + key + "' must be a number");
  return v.get<double>();
}

int Integer(const Json& object, const char* key, const fs::path& file, const std::string& where = "") {
  const Json& v = Field(object, key, file, where);
  if (!v.is_number_integer())
    throw InputError("'" + file.string() + "': field '" + where + key + "' must be an integer");
  return v.get<int>();
}

std::string Text(const Json& object, const char* key, const fs::path& file, const std::string& where = "") {
  const Json& v = Field(object, key, file, where);
  if (!v.is_string()) throw InputError("'" + file.string() + "': field '" + where + key + "' must be a string");
  return v.get<std::string>();
}

// SHA-256 of `bytes` as 64 lower-case hex digits (OpenSSL's EVP).
std::string Sha256Hex(const std::vector<char>& bytes) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  if (EVP_Digest(bytes.data(), bytes.size(), digest, &length, EVP_sha256(), nullptr) != 1 || length != 32)
    throw std::runtime_error("OpenSSL could not compute a SHA-256");
  static constexpr char kHex[] = "0123456789abcdef";
  std::string hex;
  for (unsigned int i = 0; i < length; ++i) {
    hex.push_back(kHex[digest[i] >> 4]);
    hex.push_back(kHex[digest[i] & 15]);
  }
  return hex;
}

bool IsSha256Hex(const std::string& text) {
  return text.size() == 64 &&
         std::all_of(text.begin(), text.end(), [](char c) { return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'); });
}

class OnnxSegmenter final : public Segmenter {
 public:
  explicit OnnxSegmenter(OnnxSegmenterOptions options) : options_(std::move(options)) {
    options_.Check();
    CheckInputFile(options_.onnx_path, InputKind::kModel);
    std::ifstream in(options_.onnx_path, std::ios::binary);
    if (!in) throw InputError(options_.name + ": cannot read '" + options_.onnx_path.string() + "'");
    model_.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    if (model_.empty()) throw InputError(options_.name + ": '" + options_.onnx_path.string() + "' is empty");
    // Once a load, over the bytes cv::dnn is given (7.8 MB: about 20 ms).
    if (!options_.onnx_sha256.empty()) {
      const std::string actual = Sha256Hex(model_);
      if (actual != options_.onnx_sha256) {
        throw InputError(options_.name + ": '" + options_.onnx_path.string() + "' has SHA-256 " + actual +
                         " but the sidecar's onnx_sha256 is " + options_.onnx_sha256 +
                         " (the model file was replaced or damaged)");
      }
    }
    pool_.push_back(LoadNet());  // fails here, not on the first frame, if cv::dnn rejects it
  }

  cv::Mat Segment(const Frame& frame) const override {
    return WithNet([&](cv::dnn::Net& net) { return Run(net, frame.image); });
  }

  cv::Mat SegmentAfter(const Frame& frame, const cv::Mat& previous_mask) const override {
    if (options_.keyframe_interval == 1) return Segment(frame);
    if (frame.image.empty() || frame.image.type() != CV_8UC3)
      throw InputError(options_.name + ": expected an 8-bit BGR frame");
    if (previous_mask.size() != frame.image.size() || previous_mask.type() != CV_8UC1) return Segment(frame);
    // The previous mask's components, found at a quarter of its size (exact: zero-padded to a
    // multiple of 4, area-averaged, any pixel > 0 kept), so a box errs outward by under 4 px.
    constexpr int kReduce = 4;
    cv::Mat padded, reduced;
    cv::copyMakeBorder(previous_mask, padded, 0, (kReduce - previous_mask.rows % kReduce) % kReduce, 0,
                       (kReduce - previous_mask.cols % kReduce) % kReduce, cv::BORDER_CONSTANT, cv::Scalar(0));
    cv::resize(padded, reduced, padded.size() / kReduce, 0, 0, cv::INTER_AREA);
    const std::vector<cv::Rect> windows =
        CoarseRegions(reduced, 1.0 / kReduce, frame.image.size(),
                      CoarseRegionOptions{.threshold = 0, .margin_px = options_.crop_margin_px, .min_blob_px = 1});
    return WithNet([&](cv::dnn::Net& net) { return SegmentRegions(net, Convert(frame.image), windows); });
  }

  int keyframe_interval() const override { return options_.keyframe_interval; }

  std::string name() const override { return options_.name; }

 private:
  std::unique_ptr<cv::dnn::Net> LoadNet() const {
    auto net = std::make_unique<cv::dnn::Net>();
    try {
      *net = cv::dnn::readNetFromONNX(model_.data(), model_.size());
    } catch (const cv::Exception& e) {
      throw InputError(options_.name + ": cv::dnn cannot import '" + options_.onnx_path.string() + "': " + e.msg);
    }
    if (net->empty())
      throw InputError(options_.name + ": cv::dnn read an empty net from '" + options_.onnx_path.string() + "'");
    net->setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
    net->setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
    return net;
  }

  std::unique_ptr<cv::dnn::Net> Borrow() const {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!pool_.empty()) {
        std::unique_ptr<cv::dnn::Net> net = std::move(pool_.back());
        pool_.pop_back();
        return net;
      }
    }
    return LoadNet();  // one more concurrent caller than nets so far
  }

  void Return(std::unique_ptr<cv::dnn::Net> net) const {
    std::lock_guard<std::mutex> lock(mutex_);
    pool_.push_back(std::move(net));
  }

  // `run` on a net borrowed from the pool for the call, returned whether or not it throws.
  template <typename F>
  cv::Mat WithNet(F&& run) const {
    std::unique_ptr<cv::dnn::Net> net = Borrow();
    cv::Mat mask;
    try {
      mask = run(*net);
    } catch (...) {
      Return(std::move(net));
      throw;
    }
    Return(std::move(net));
    return mask;
  }

  cv::Mat Convert(const cv::Mat& bgr) const {
    cv::Mat converted;
    if (options_.channels == 1) {
      cv::cvtColor(bgr, converted, cv::COLOR_BGR2GRAY);
    } else if (options_.rgb) {
      cv::cvtColor(bgr, converted, cv::COLOR_BGR2RGB);
    } else {
      converted = bgr;
    }
    return converted;
  }

  cv::Mat Run(cv::dnn::Net& net, const cv::Mat& bgr) const {
    if (bgr.empty() || bgr.type() != CV_8UC3) throw InputError(options_.name + ": expected an 8-bit BGR frame");
    const int long_side = std::max(bgr.cols, bgr.rows);
    if (options_.coarse_side > 0 && long_side > options_.coarse_side) return CoarseToFine(net, bgr);
    if (std::min(bgr.cols, bgr.rows) < options_.small_image_px) return SmallImage(net, bgr);
    cv::Mat input = bgr;
    const bool reduced = options_.max_side > 0 && long_side > options_.max_side;
    if (reduced) {
      const double s = double(options_.max_side) / long_side;
      const cv::Size size(std::max(1, int(std::lround(bgr.cols * s))), std::max(1, int(std::lround(bgr.rows * s))));
      cv::resize(bgr, input, size, 0, 0, cv::INTER_AREA);
    }
    const cv::Mat converted = Convert(input);
    const cv::Mat probability = ProbabilityOverViews(net, converted);
    cv::Mat full;
    if (reduced) {
      cv::resize(probability, full, bgr.size(), 0, 0, cv::INTER_LINEAR);
    } else {
      full = probability;
    }
    return Threshold(full);
  }

  cv::Mat Threshold(const cv::Mat& probability) const {
    cv::Mat mask;
    cv::compare(probability, options_.threshold, mask, cv::CMP_GT);
    if (options_.min_component_px > 0) DropSmallComponents(mask);
    return mask;
  }

  // A small image (a screenshot, a crop: the code fills it, often with no quiet zone) inside a
  // white margin of a quarter of its long side, at its own scale: the net was trained on codes
  // with quiet zones and surroundings, never on one filling the image. (Twice the size, as the
  // classical segmenter searches small images again, takes codes past the largest the net saw.)
  cv::Mat SmallImage(cv::dnn::Net& net, const cv::Mat& bgr) const {
    const int pad = std::max(bgr.cols, bgr.rows) / 4;
    cv::Mat padded;
    cv::copyMakeBorder(bgr, padded, pad, pad, pad, pad, cv::BORDER_CONSTANT, cv::Scalar::all(255));
    const cv::Mat probability = ProbabilityOverViews(net, Convert(padded));
    return Threshold(probability(cv::Rect(pad, pad, bgr.cols, bgr.rows)));
  }

  // The mask from the net's crops where the coarse pass found candidates; 0 elsewhere.
  cv::Mat CoarseToFine(cv::dnn::Net& net, const cv::Mat& bgr) const {
    const cv::Mat converted = Convert(bgr);
    const double coarse_scale = double(options_.coarse_side) / std::max(bgr.cols, bgr.rows);
    const cv::Size coarse_size(std::max(1, int(std::lround(bgr.cols * coarse_scale))),
                               std::max(1, int(std::lround(bgr.rows * coarse_scale))));
    cv::Mat coarse;
    cv::resize(converted, coarse, coarse_size, 0, 0, cv::INTER_AREA);
    const cv::Mat coarse_probability = Probability(net, coarse).clone();
    const CoarseRegionOptions region_options{.threshold = options_.coarse_threshold,
                                             .margin_px = options_.crop_margin_px};
    return SegmentRegions(net, converted, CoarseRegions(coarse_probability, coarse_scale, bgr.size(), region_options));
  }

  // The mask of the whole (converted) frame from the net's crops around `regions` (disjoint,
  // not touching, so no component spans two) at fine_scale with the test-time views; 0 elsewhere.
  cv::Mat SegmentRegions(cv::dnn::Net& net, const cv::Mat& converted, const std::vector<cv::Rect>& regions) const {
    cv::Mat mask(converted.size(), CV_8UC1, cv::Scalar(0));
    for (const cv::Rect& region : regions) {
      const cv::Rect crop = CropWithContext(region, converted.size(), options_.multiple, options_.fine_scale);
      cv::Mat input = converted(crop);
      if (options_.fine_scale < 1) {
        const cv::Size size(std::max(1, int(std::lround(crop.width * options_.fine_scale))),
                            std::max(1, int(std::lround(crop.height * options_.fine_scale))));
        cv::resize(converted(crop), input, size, 0, 0, cv::INTER_AREA);
      }
      cv::Mat probability = ProbabilityOverViews(net, input);
      if (probability.size() != crop.size()) cv::resize(probability, probability, crop.size(), 0, 0, cv::INTER_LINEAR);
      cv::Mat region_mask = mask(region);
      cv::compare(probability(region - crop.tl()), options_.threshold, region_mask, cv::CMP_GT);
      if (options_.min_component_px > 0) DropSmallComponents(region_mask);
    }
    return mask;
  }

  // The mean probability over the test-time views (only the first where it is certain enough:
  // uncertain_share).
  cv::Mat ProbabilityOverViews(cv::dnn::Net& net, const cv::Mat& input) const {
    const auto probability = [&](const cv::Mat& view) { return Probability(net, view); };
    if (options_.test_time_views == 1 || options_.uncertain_share <= 0) {
      return AverageOverDihedralViews(input, options_.test_time_views, probability);
    }
    const cv::Mat identity = Probability(net, input).clone();
    if (UncertainShare(identity) <= options_.uncertain_share) return identity;
    // AverageOverDihedralViews asks for view 0 (the identity) first: it gets the map above.
    bool first = true;
    return AverageOverDihedralViews(input, options_.test_time_views, [&](const cv::Mat& view) {
      if (!first) return probability(view);
      first = false;
      return identity;
    });
  }

  // Of the pixels above 0.2, the share below 0.8 (0 when none is above 0.2).
  static double UncertainShare(const cv::Mat& probability) {
    const int foreground = cv::countNonZero(probability > 0.2f);
    if (foreground == 0) return 0.0;
    return double(foreground - cv::countNonZero(probability >= 0.8f)) / foreground;
  }

  // The net's foreground probability for one preprocessed image, at that image's size. The map
  // shares the net's output buffer: copy it before the next forward pass.
  cv::Mat Probability(cv::dnn::Net& net, const cv::Mat& converted) const {
    const int m = options_.multiple;
    const int pad_bottom = (m - converted.rows % m) % m;
    const int pad_right = (m - converted.cols % m) % m;
    cv::Mat padded;
    cv::copyMakeBorder(converted, padded, 0, pad_bottom, 0, pad_right, cv::BORDER_CONSTANT, cv::Scalar::all(0));
    const cv::Mat blob = cv::dnn::blobFromImage(padded, options_.scale, cv::Size(), cv::Scalar::all(options_.mean),
                                                /*swapRB=*/false, /*crop=*/false, CV_32F);
    cv::Mat out;
    try {
      net.setInput(blob);
      out = net.forward();
    } catch (const cv::Exception& e) {
      throw InputError(options_.name + ": cv::dnn failed on a " + std::to_string(options_.channels) + "-channel " +
                       std::to_string(padded.cols) + "x" + std::to_string(padded.rows) +
                       " input (onnx: feeds RGB / 255; a net with other input needs model: and a sidecar): " + e.msg);
    }
    if (out.dims != 4 || out.size[2] != padded.rows || out.size[3] != padded.cols) {
      throw InputError(options_.name + ": the net's output is not N x C x H x W at the input's size");
    }
    // The last channel: the only one of a sigmoid head, the foreground of a 2-class softmax.
    const int c = out.size[1] - 1;
    const cv::Mat prob(padded.rows, padded.cols, CV_32F, out.ptr<float>(0, c));
    return prob(cv::Rect(0, 0, converted.cols, converted.rows));
  }

  void DropSmallComponents(cv::Mat& mask) const {
    cv::Mat labels, stats, centroids;
    const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
    std::vector<uchar> keep(n, 255);
    keep[0] = 0;
    bool any = false;
    for (int i = 1; i < n; ++i) {
      if (stats.at<int>(i, cv::CC_STAT_AREA) < options_.min_component_px) keep[i] = 0, any = true;
    }
    if (!any) return;
    for (int y = 0; y < mask.rows; ++y) {
      const int* l = labels.ptr<int>(y);
      uchar* m = mask.ptr<uchar>(y);
      for (int x = 0; x < mask.cols; ++x) m[x] = keep[l[x]];
    }
  }

  OnnxSegmenterOptions options_;
  std::vector<char> model_;
  mutable std::mutex mutex_;
  mutable std::vector<std::unique_ptr<cv::dnn::Net>> pool_;
};

}  // namespace

OnnxSegmenterOptions ReadModelSidecar(const fs::path& json_path) {
  std::error_code ec;
  if (!fs::is_regular_file(json_path, ec))
    throw InputError("--segmenter model: '" + json_path.string() + "' does not exist");
  const Json sidecar = ReadJsonFile(json_path);
  if (!sidecar.is_object()) throw InputError("'" + json_path.string() + "': expected a JSON object");
  const std::string format = Text(sidecar, "format", json_path);
  if (format != "yardstick-segmenter") {
    throw InputError("'" + json_path.string() + "': field 'format' is '" + format +
                     "', expected 'yardstick-segmenter'");
  }
  const int version = Integer(sidecar, "version", json_path);
  if (version != 1)
    throw InputError("'" + json_path.string() + "': field 'version' " + std::to_string(version) + ": expected 1");
  OnnxSegmenterOptions options;
  options.onnx_path = json_path.parent_path() / Text(sidecar, "onnx", json_path);
  const Json& input = Field(sidecar, "input", json_path);
  options.channels = Integer(input, "channels", json_path, "input.");
  const std::string color = Text(input, "color", json_path, "input.");
  if (color == "gray" ? options.channels != 1 : (color != "rgb" && color != "bgr") || options.channels != 3) {
    throw InputError("'" + json_path.string() + "': field 'input.color' '" + color + "' does not fit input.channels " +
                     std::to_string(options.channels) + " (gray = 1, rgb or bgr = 3)");
  }
  options.rgb = color == "rgb";
  options.scale = Number(input, "scale", json_path, "input.");
  options.mean = Number(input, "mean", json_path, "input.");
  options.multiple = Integer(input, "multiple", json_path, "input.");
  options.threshold = Number(sidecar, "threshold", json_path);
  options.max_side = Integer(sidecar, "max_side", json_path);
  if (sidecar.contains("min_component_px")) options.min_component_px = Integer(sidecar, "min_component_px", json_path);
  if (sidecar.contains("test_time_views")) options.test_time_views = Integer(sidecar, "test_time_views", json_path);
  if (sidecar.contains("small_image_px")) options.small_image_px = Integer(sidecar, "small_image_px", json_path);
  if (sidecar.contains("uncertain_share")) options.uncertain_share = Number(sidecar, "uncertain_share", json_path);
  if (sidecar.contains("coarse_side")) options.coarse_side = Integer(sidecar, "coarse_side", json_path);
  if (sidecar.contains("coarse_threshold")) options.coarse_threshold = Number(sidecar, "coarse_threshold", json_path);
  if (sidecar.contains("crop_margin_px")) options.crop_margin_px = Integer(sidecar, "crop_margin_px", json_path);
  if (sidecar.contains("fine_scale")) options.fine_scale = Number(sidecar, "fine_scale", json_path);
  if (sidecar.contains("keyframe_interval"))
    options.keyframe_interval = Integer(sidecar, "keyframe_interval", json_path);
  if (sidecar.contains("onnx_sha256")) {
    options.onnx_sha256 = Text(sidecar, "onnx_sha256", json_path);
    if (!IsSha256Hex(options.onnx_sha256)) {
      throw InputError("'" + json_path.string() + "': field 'onnx_sha256' = '" + options.onnx_sha256 +
                       "': expected 64 lower-case hex digits");
    }
  }
  options.name = "model:" + json_path.string();
  try {
    options.Check();
  } catch (const InputError& e) {
    throw InputError("'" + json_path.string() + "': " + e.what());
  }
  if (!fs::is_regular_file(options.onnx_path, ec)) {
    throw InputError("'" + json_path.string() + "': field 'onnx' names '" + options.onnx_path.string() +
                     "', which does not exist");
  }
  return options;
}

std::unique_ptr<Segmenter> MakeOnnxSegmenter(const OnnxSegmenterOptions& options) {
  return std::make_unique<OnnxSegmenter>(options);
}

std::unique_ptr<Segmenter> MakeLearnedSegmenter(const std::string& spec) {
  if (spec.rfind("onnx:", 0) == 0) {
    OnnxSegmenterOptions options;
    options.onnx_path = spec.substr(5);
    options.name = spec;
    std::error_code ec;
    if (options.onnx_path.empty() || !fs::is_regular_file(options.onnx_path, ec)) {
      throw InputError("--segmenter " + spec + ": '" + options.onnx_path.string() + "' does not exist");
    }
    return MakeOnnxSegmenter(options);
  }
  if (spec.rfind("model:", 0) == 0) {
    fs::path path = spec.substr(6);
    std::error_code ec;
    if (path.extension() != ".json" && !fs::exists(path, ec)) path += ".json";
    if (path.empty() || !fs::is_regular_file(path, ec)) {
      throw InputError("--segmenter " + spec + ": '" + path.string() + "' does not exist");
    }
    OnnxSegmenterOptions options = ReadModelSidecar(path);
    options.name = spec;
    return MakeOnnxSegmenter(options);
  }
  throw InputError("--segmenter '" + spec + "': expected onnx:FILE or model:FILE");
}

}  // namespace yardstick
