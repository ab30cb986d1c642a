#pragma once

#include <filesystem>
#include <vector>

namespace yardstick {

enum class ImageListing { kTopLevel, kRecursive };

// The image files (IsImageFileName, core/image_io.h) in `folder`, sorted by path: directory
// order differs between file systems, and frame order and seeded draws must not. kRecursive
// descends into subfolders, skipping those it may not read; an entry whose type cannot be read
// (a dangling link) is not an image. Throws InputError naming the folder when it cannot be
// listed.
std::vector<std::filesystem::path> ListImageFiles(const std::filesystem::path& folder,
                                                  ImageListing listing = ImageListing::kTopLevel);

}  // namespace yardstick
