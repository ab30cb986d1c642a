#pragma once

// A FrameSource over frames held in memory (rendered frames for a sweep, or a test's images).

#include <string>
#include <vector>

#include "core/frame_source.h"

namespace yardstick {

class MemoryFrameSource : public FrameSource {
 public:
  MemoryFrameSource(CameraModel camera, std::vector<Frame> frames, std::string description);
  const CameraModel& camera() const override { return camera_; }
  std::optional<int> frame_count() const override { return static_cast<int>(frames_.size()); }
  bool Next(Frame* frame) override;
  std::string description() const override { return description_; }

 private:
  CameraModel camera_;
  std::vector<Frame> frames_;
  std::string description_;
  size_t next_ = 0;
};

}  // namespace yardstick
