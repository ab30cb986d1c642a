#pragma once

#include <filesystem>
#include <memory>
#include <string>

#include "detector/segmenter.h"

namespace yardstick {

// How frames become the network's input and its output a mask. `onnx:FILE` uses the defaults;
// `model:FILE` reads them from the model's sidecar JSON (train/yardstick_train/export.py).
struct OnnxSegmenterOptions {
  std::filesystem::path onnx_path;
  int channels = 3;          // 1 = grayscale (BGR2GRAY luma), 3 = colour
  bool rgb = true;           // 3 channels in RGB order (else BGR)
  double scale = 1.0 / 255;  // input = (pixel - mean) * scale
  double mean = 0.0;
  int multiple = 32;       // the input is zero-padded right/bottom to a multiple of this
  double threshold = 0.5;  // on the output probability
  // Frames whose long side exceeds this are segmented at that long side and the probability
  // map is up-sampled (bilinear) and thresholded at full resolution. 0 = always full size.
  int max_side = 0;
  // Connected components of the mask smaller than this (full-resolution pixels) are dropped:
  // speckle on textured floors, far below a readable code (60 px side = 3,600 px). 0 = keep all.
  int min_component_px = 0;
  // Test-time augmentation: the mean probability over this many views of the (reduced) frame,
  // the symmetries of the square in the order of estimator/dihedral_views.h; 1 = the frame as
  // it is. Costs one forward pass per view.
  int test_time_views = 1;
  // With test_time_views > 1: when > 0, the views beyond the first run only on a frame or crop
  // where more than this share of its foreground (probability > 0.2) is uncertain (0.2 to 0.8);
  // elsewhere the first view's map is kept. 0 = the views everywhere.
  double uncertain_share = 0.0;
  // Images whose shorter side is under this (screenshots, crops, where a code fills the image)
  // are segmented inside a white margin of a quarter of their long side. 0 = off.
  int small_image_px = 0;
  // Coarse to fine (docs/design/segmentation.md, "Coarse to fine and temporal reuse"): when > 0 and the frame's long
  // side exceeds it, one forward pass at this long side finds candidate regions
  // (detector/coarse_regions.h), and only those are segmented, as crops, at `fine_scale` of
  // full resolution with the test-time views; the rest of the mask is 0. 0 = the whole frame.
  int coarse_side = 0;
  double coarse_threshold = 0.3;  // on the coarse probability
  int crop_margin_px = 32;        // full-resolution pixels around each candidate
  double fine_scale = 1.0;        // the crops' resolution relative to the frame's, in (0, 1]
  // Temporal reuse (Segmenter::keyframe_interval): between keyframes a frame is segmented only
  // in crops around the previous frame's mask components (grown by crop_margin_px, which must
  // then also cover the image motion between frames), at fine_scale. 1 = every frame whole.
  int keyframe_interval = 1;
  // The sidecar's onnx_sha256 (64 lower-case hex digits): the ONNX file's SHA-256, checked when
  // it is loaded. Empty = unchecked (onnx:FILE has no sidecar).
  std::string onnx_sha256;
  std::string name;  // what name() returns: the --segmenter spec
  void Check() const;
};

// Reads a `model:` sidecar (format "yardstick-segmenter", version 1). Its "onnx" field is
// relative to the sidecar's folder. Throws InputError naming the file and field.
OnnxSegmenterOptions ReadModelSidecar(const std::filesystem::path& json_path);

// A cv::dnn network (CPU) as a Segmenter. The net is read once; cv::dnn::Net is not
// thread-safe, so each concurrent Segment call borrows its own copy from a small pool.
// Throws InputError if the file is missing or cv::dnn cannot import it.
std::unique_ptr<Segmenter> MakeOnnxSegmenter(const OnnxSegmenterOptions& options);

// `onnx:FILE` or `model:FILE` (FILE = the sidecar .json, or its path without ".json").
std::unique_ptr<Segmenter> MakeLearnedSegmenter(const std::string& spec);

}  // namespace yardstick
