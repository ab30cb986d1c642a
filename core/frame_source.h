#pragma once

#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "core/camera.h"

namespace yardstick {

struct Frame {
  int index = 0;
  double timestamp_s = 0.0;
  cv::Mat image;  // 8UC3 BGR, as the camera delivers it (distorted)
};

// Frames in order, from a run folder, a video file, an image folder or the renderer's memory.
// The renderer and the estimator meet only here, so neither includes the other.
class FrameSource {
 public:
  virtual ~FrameSource() = default;
  virtual const CameraModel& camera() const = 0;
  // Frames in total when known up front.
  virtual std::optional<int> frame_count() const = 0;
  // The next frame, or false at the end. Throws InputError on unreadable data.
  virtual bool Next(Frame* frame) = 0;
  // What the frames come from, for headers and manifests ("run:<dir>", "video:<file>", ...).
  virtual std::string description() const = 0;
};

}  // namespace yardstick
