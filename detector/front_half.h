#pragma once

#include "core/frame_source.h"
#include "detector/segmenter.h"
#include "estimator/detection.h"

namespace yardstick {

// Segment -> fit quads -> rectify and decode -> orient -> data-zone points, for one frame; a
// frame where nothing decodes is searched again in its negative (light-on-dark codes).
FrameDetections DetectCodes(const Frame& frame, const Segmenter& segmenter);

class Progress;

// Consecutive frames of one sequence, frames[0] a keyframe: keyframe intervals
// (Segmenter::keyframe_interval) in parallel on `jobs` threads (0 = all cores), the frames of
// one interval in order, each after the one before. The result does not depend on `jobs`.
std::vector<FrameDetections> DetectInSequence(const std::vector<Frame>& frames, const Segmenter& segmenter, int jobs,
                                              Progress* progress = nullptr);

struct FrontHalfOptions {
  int jobs = 0;  // 0 = all cores; results do not depend on it
  bool quiet = false;
  void Check() const;
};

// Every frame of the source, in order (DetectInSequence). Frames are read on one thread and
// processed in parallel batches of whole keyframe intervals.
std::vector<FrameDetections> RunFrontHalf(FrameSource& source, const Segmenter& segmenter,
                                          const FrontHalfOptions& options);

// One detection pass: what a detections file holds (the header names the source's camera and
// description and the segmenter) and the pass's wall time, for `timings`.
struct DetectionPass {
  DetectionsHeader header;
  std::vector<FrameDetections> frames;
  double seconds = 0.0;
};
DetectionPass DetectAll(FrameSource& source, const Segmenter& segmenter, const FrontHalfOptions& options);

}  // namespace yardstick
