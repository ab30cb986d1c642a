#include "renderer/memory_frame_source.h"

namespace yardstick {

MemoryFrameSource::MemoryFrameSource(CameraModel camera, std::vector<Frame> frames, std::string description)
    : camera_(std::move(camera)), frames_(std::move(frames)), description_(std::move(description)) {}

bool MemoryFrameSource::Next(Frame* frame) {
  if (next_ >= frames_.size()) return false;
  *frame = frames_[next_++];
  return true;
}

}  // namespace yardstick
