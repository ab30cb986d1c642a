#pragma once

// Every file a command reads goes through here first, so that no input can exhaust memory or
// block: a device (/dev/zero), a FIFO or a socket is refused before it is opened, and so is a
// regular file above the cap for its kind. The caps sit far above any file this project writes
// (docs/reference/input-limits.md gives each with the size it admits).

#include <cstdint>
#include <filesystem>
#include <string>

namespace yardstick {

enum class InputKind {
  kYaml,        // a scene or sweep file
  kCameraYaml,  // camera.yaml
  kJson,        // estimate.json, a site map, markers.json, a model sidecar, manifest.json, ...
  kCocoJson,    // a generated split's annotations.json (about 17 KB an image)
  kJsonLines,   // detections JSONL, frames.jsonl
  kTrajectory,  // groundtruth.txt (TUM)
  kModel,       // a segmenter's ONNX file
  kImage,       // a frame or mask (the pixel count is capped apart: core/image_io.h)
};

inline constexpr uint64_t kMiB = uint64_t{1} << 20;
inline constexpr uint64_t kMaxYamlBytes = 16 * kMiB;
inline constexpr uint64_t kMaxCameraYamlBytes = 1 * kMiB;
inline constexpr uint64_t kMaxJsonBytes = 64 * kMiB;
inline constexpr uint64_t kMaxCocoJsonBytes = 1024 * kMiB;
// A detections line of 50 codes with their pattern points is about 235 KB (4.7 KB a code,
// measured at --keypoints patterns); 5,000 such frames are 1.2 GB.
inline constexpr uint64_t kMaxJsonLinesBytes = 4096 * kMiB;
inline constexpr uint64_t kMaxTrajectoryBytes = 64 * kMiB;
inline constexpr uint64_t kMaxModelBytes = 512 * kMiB;
inline constexpr uint64_t kMaxImageBytes = 256 * kMiB;

uint64_t MaxInputBytes(InputKind kind);
// "a scene or sweep YAML file", as messages name the kind.
const char* InputKindName(InputKind kind);

// Throws InputError naming `what` and the file when `path` is missing, not a regular file
// (after following links: a device, FIFO, socket or folder) or larger than `max_bytes`. Looks
// only at the file's type and size: never opens it, so a FIFO cannot block.
void CheckInputFile(const std::filesystem::path& path, uint64_t max_bytes, const std::string& what);
void CheckInputFile(const std::filesystem::path& path, InputKind kind);

// CheckInputFile, then the whole file; reading stops at the cap should the file grow meanwhile.
std::string ReadInputFile(const std::filesystem::path& path, InputKind kind);

}  // namespace yardstick
