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
  // Rows [first_row, last_row) of that image alone, as a (last_row - first_row)-row view: the
  // bands of a rolling-shutter frame, each at its own pose. Backends draw them under a scissor,
  // so a frame's bands together cost about one frame's fill; each row is the same as Render's.
  // This default renders the whole image and crops it.
  virtual RenderedView RenderRows(const Pose& T_world_camera, bool with_depth, int first_row, int last_row) {
    const RenderedView full = Render(T_world_camera, with_depth);
    const cv::Range rows(first_row, last_row);
    RenderedView view;
    view.image = full.image.rowRange(rows).clone();
    view.instance_mask = full.instance_mask.rowRange(rows).clone();
    if (!full.depth.empty()) view.depth = full.depth.rowRange(rows).clone();
    return view;
  }
};

// Where the OpenGL backend draws (docs/design/renderer-backend.md). Both give the same ground
// truth; on llvmpipe, the same pixels.
enum class RenderBackend {
  kOsmesa,  // OSMesa: Mesa's llvmpipe on the CPU, no display, no device (the default)
  kEgl,     // EGL without a display: a GPU where a driver has one (headless NVIDIA), else llvmpipe
};

// Offscreen OpenGL through `backend`. Throws InputError when an asset cannot be loaded,
// std::runtime_error when the backend cannot make a context.
std::unique_ptr<FrameRenderer> MakeGlRenderer(const Scene& scene, RenderBackend backend);
std::unique_ptr<FrameRenderer> MakeOsmesaRenderer(const Scene& scene);

}  // namespace yardstick
