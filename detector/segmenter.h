#pragma once

#include <filesystem>
#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "core/frame_source.h"

namespace yardstick {

// Finds QR areas in a frame. The mask is 8UC1, 255 on what the segmenter takes for symbol
// areas (quiet zone excluded), 0 elsewhere. Implementations are stateless per frame so frames
// can be segmented in parallel, each thread calling Segment on the same instance.
class Segmenter {
 public:
  virtual ~Segmenter() = default;
  virtual cv::Mat Segment(const Frame& frame) const = 0;
  virtual std::string name() const = 0;

  // Temporal reuse in video. Every keyframe_interval()-th frame of a sequence (counting from
  // its first) is segmented whole with Segment; each frame between by SegmentAfter, given this
  // segmenter's mask of the frame before it, so it may search only near what was found there.
  // A sequence's frames thus depend on each other within a keyframe interval and never across
  // one, which keeps results independent of how frames are spread over threads. 1 = no reuse.
  virtual int keyframe_interval() const { return 1; }
  virtual cv::Mat SegmentAfter(const Frame& frame, const cv::Mat& /*previous_mask*/) const { return Segment(frame); }
};

// `classical` (finder patterns, no model), `oracle` (the run folder's instance masks: needs
// `run_dir`), `model:FILE` (our shipped format: an ONNX net and its JSON sidecar, run through
// cv::dnn; docs/design/segmentation.md), `onnx:FILE` (a bare ONNX net, default preprocessing). Throws
// InputError for unknown specs and unreadable models.
std::unique_ptr<Segmenter> MakeSegmenter(const std::string& spec, const std::filesystem::path& run_dir);

}  // namespace yardstick
