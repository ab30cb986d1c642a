#pragma once

#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace yardstick {

class Rng;

// Background photos for training images. Images are decoded on first use (thread-safe) and
// kept reduced so that their short side is at most kCachedShortSide pixels.
class BackgroundLibrary {
 public:
  static constexpr int kCachedShortSide = 960;

  // Every image in `folder` and below. Throws InputError when the folder is missing, holds
  // no image, or an image's header cannot be read.
  static std::shared_ptr<BackgroundLibrary> FromFolder(const std::filesystem::path& folder);
  // Photos that scripts/install-deps.sh brings from Debian (KDE Plasma and MATE wallpapers);
  // procedural textures when none are installed, so this never needs a download.
  static std::shared_ptr<BackgroundLibrary> BuiltIn();

  // A square background of `size` pixels: a random crop, scaled, flipped or turned, with
  // colour jitter, so crops rarely repeat.
  cv::Mat Sample(Rng& rng, int size) const;

  size_t size() const { return paths_.size(); }
  // "folder:<path> (N images)", "built-in (N photos)" or "procedural", for the manifest.
  const std::string& description() const { return description_; }

 private:
  explicit BackgroundLibrary(std::vector<std::filesystem::path> paths, std::string description);
  const cv::Mat& Image(size_t index) const;

  std::vector<std::filesystem::path> paths_;
  std::string description_;
  mutable std::vector<std::unique_ptr<std::once_flag>> loaded_;
  mutable std::vector<cv::Mat> images_;
};

// Procedural backgrounds (smooth noise, concrete-like speckle, stripes and blobs).
cv::Mat ProceduralBackground(Rng& rng, int size);

}  // namespace yardstick
