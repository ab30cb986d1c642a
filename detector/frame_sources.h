#pragma once

#include <filesystem>
#include <memory>

#include "core/frame_source.h"

namespace yardstick {

// frames/NNNNNN.{png,jpg} of a run folder with its camera.yaml. Reads no ground truth.
std::unique_ptr<FrameSource> OpenRunFolderFrames(const std::filesystem::path& run_dir);
// Any video OpenCV's videoio reads, with the camera file of the camera that filmed it.
std::unique_ptr<FrameSource> OpenVideoFrames(const std::filesystem::path& video,
                                             const std::filesystem::path& camera_yaml);
// A folder of images in name order; timestamps are index / fps.
std::unique_ptr<FrameSource> OpenImageFolderFrames(const std::filesystem::path& folder,
                                                   const std::filesystem::path& camera_yaml, double fps);

// Where `estimate` reads frames from: exactly one of a run folder, a video or an image folder;
// the last two with the camera file of the camera that filmed them.
struct FrameSourceSpec {
  std::filesystem::path run, video, images, camera;
  double fps = 30.0;  // --images: timestamps are index / fps
};
// Throws InputError naming the flags when not exactly one source is given or a camera is missing.
std::unique_ptr<FrameSource> OpenFrames(const FrameSourceSpec& spec);

}  // namespace yardstick
