#pragma once

#include <memory>

#include <opencv2/core.hpp>

#include "core/pose.h"

namespace yardstick {

struct Scene;

// The ideal pinhole image of a scene from one camera pose, before any sensor effect or lens
// distortion. Pixels follow OpenCV's convention (top row first, pixel centres at integers).
struct RenderedView {
  cv::Mat image;          // 8UC3 BGR
  cv::Mat instance_mask;  // 16UC1: 0 background, MarkerSpec::mask_id on each symbol area (quiet zone excluded)
  cv::Mat depth;          // 32FC1 metres along the optical axis (+inf where nothing); empty unless asked
};

// A rendering backend. Implementations must be deterministic: the same scene and pose give
// the same pixels. One instance is used by one thread at a time.
class FrameRenderer {
 public:
  virtual ~FrameRenderer() = default;
  virtual RenderedView Render(const Pose& T_world_camera, bool with_depth) = 0;
};

// Offscreen OpenGL through OSMesa (llvmpipe). Throws InputError when an asset cannot be loaded.
std::unique_ptr<FrameRenderer> MakeOsmesaRenderer(const Scene& scene);

}  // namespace yardstick
