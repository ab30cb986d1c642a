#include "detector/front_half.h"

#include <algorithm>
#include <chrono>

#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "core/option_error.h"
#include "core/parallel_for.h"
#include "core/progress.h"
#include "detector/code_reader.h"
#include "detector/quad_fit.h"

namespace yardstick {

void FrontHalfOptions::Check() const {
  if (jobs < 0) throw OptionError("jobs", "= " + std::to_string(jobs) + ": must be 0 (all cores) or more");
}

namespace {

// One pass of segment -> quads -> read over `frame`'s pixels; `previous_mask` (may be null)
// is the segmenter's mask of the frame before, for temporal reuse; the mask is kept in `mask`.
FrameDetections DetectInPixels(const Frame& frame, const Segmenter& segmenter, const cv::Mat* previous_mask,
                               cv::Mat* mask) {
  FrameDetections detections;
  detections.frame_index = frame.index;
  detections.timestamp_s = frame.timestamp_s;
  *mask = previous_mask ? segmenter.SegmentAfter(frame, *previous_mask) : segmenter.Segment(frame);
  cv::Mat gray;
  if (frame.image.channels() == 3) {
    cv::cvtColor(frame.image, gray, cv::COLOR_BGR2GRAY);
  } else {
    gray = frame.image;
  }
  const QuadFitResult quads = FitQuads(*mask);
  detections.candidates = static_cast<int>(quads.quads.size()) + quads.rejected_not_quad;
  for (const ImageQuad& quad : quads.quads) {
    if (std::optional<CodeDetection> code = ReadCode(gray, quad)) detections.codes.push_back(std::move(*code));
  }
  return detections;
}

FrameDetections Detect(const Frame& frame, const Segmenter& segmenter, const cv::Mat* previous_mask, cv::Mat* mask) {
  FrameDetections detections = DetectInPixels(frame, segmenter, previous_mask, mask);
  if (!detections.codes.empty() || frame.image.empty()) return detections;
  // Light-on-dark codes (printed inverted, or a screen) are often missed by segmenters trained
  // or tuned on printed codes, and ZXing-cpp 1.4 has no inverted mode: a frame where nothing
  // decodes is searched once more in its negative. Frames with a code never pay for it.
  Frame negative = frame;
  negative.image = cv::Mat();  // its own pixels: the copy shares the frame's
  cv::bitwise_not(frame.image, negative.image);
  cv::Mat negative_mask;
  FrameDetections inverted = DetectInPixels(negative, segmenter, previous_mask, &negative_mask);
  if (inverted.codes.empty()) return detections;
  *mask = negative_mask;
  return inverted;
}

}  // namespace

FrameDetections DetectCodes(const Frame& frame, const Segmenter& segmenter) {
  cv::Mat mask;
  return Detect(frame, segmenter, nullptr, &mask);
}

std::vector<FrameDetections> DetectInSequence(const std::vector<Frame>& frames, const Segmenter& segmenter, int jobs,
                                              Progress* progress) {
  const size_t interval = static_cast<size_t>(std::max(1, segmenter.keyframe_interval()));
  const size_t groups = (frames.size() + interval - 1) / interval;
  std::vector<FrameDetections> results(frames.size());
  ParallelFor(groups, ParallelOptions{.num_threads = jobs, .min_items_per_thread = 1}, [&](size_t g) {
    cv::Mat previous_mask;
    const size_t end = std::min(frames.size(), (g + 1) * interval);
    for (size_t i = g * interval; i < end; ++i) {
      cv::Mat mask;
      results[i] = Detect(frames[i], segmenter, i == g * interval ? nullptr : &previous_mask, &mask);
      previous_mask = mask;
      if (progress) progress->Advance();
    }
  });
  return results;
}

std::vector<FrameDetections> RunFrontHalf(FrameSource& source, const Segmenter& segmenter,
                                          const FrontHalfOptions& options) {
  options.Check();
  std::vector<FrameDetections> all;
  // Whole keyframe intervals per batch, so every batch starts on a keyframe: two frames a thread
  // without temporal reuse, else one interval a thread (the batch is held in memory: K frames a
  // thread, 12 x 6 MB at 1440 x 1440 with the video settings).
  const int interval = std::max(1, segmenter.keyframe_interval());
  const int batch_size = (interval == 1 ? 2 : interval) * ThreadCount(options.jobs);
  Progress progress("detect", source.frame_count().value_or(0), options.quiet);
  bool more = true;
  while (more) {
    std::vector<Frame> batch;
    while (static_cast<int>(batch.size()) < batch_size) {
      Frame frame;
      if (!source.Next(&frame)) {
        more = false;
        break;
      }
      batch.push_back(std::move(frame));
    }
    for (auto& r : DetectInSequence(batch, segmenter, options.jobs, &progress)) all.push_back(std::move(r));
  }
  progress.Finish();
  return all;
}

DetectionPass DetectAll(FrameSource& source, const Segmenter& segmenter, const FrontHalfOptions& options) {
  DetectionPass pass;
  pass.header.camera = source.camera();
  pass.header.source = source.description();
  pass.header.segmenter = segmenter.name();
  const auto start = std::chrono::steady_clock::now();
  pass.frames = RunFrontHalf(source, segmenter, options);
  pass.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return pass;
}

}  // namespace yardstick
