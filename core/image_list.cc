#include "core/image_list.h"

#include <algorithm>
#include <system_error>

#include "core/error.h"
#include "core/image_io.h"

namespace fs = std::filesystem;

namespace yardstick {
namespace {

template <typename Iterator>
void Collect(const fs::path& folder, Iterator it, std::error_code& ec, std::vector<fs::path>* paths) {
  for (const Iterator end; !ec && it != end; it.increment(ec)) {
    std::error_code type_ec;
    if (it->is_regular_file(type_ec) && IsImageFileName(it->path())) paths->push_back(it->path());
    // A link loop named like an image is a frame nobody can read: dropping it would renumber
    // the frames after it.
    if (type_ec == std::errc::too_many_symbolic_link_levels && IsImageFileName(it->path())) {
      throw InputError("folder '" + folder.string() + "': '" + it->path().filename().string() +
                       "' is a symbolic link loop");
    }
  }
}

}  // namespace

std::vector<fs::path> ListImageFiles(const fs::path& folder, ImageListing listing) {
  std::vector<fs::path> paths;
  std::error_code ec;
  if (listing == ImageListing::kRecursive) {
    Collect(folder, fs::recursive_directory_iterator(folder, fs::directory_options::skip_permission_denied, ec), ec,
            &paths);
  } else {
    Collect(folder, fs::directory_iterator(folder, ec), ec, &paths);
  }
  if (ec) throw InputError("cannot list folder '" + folder.string() + "': " + ec.message());
  std::sort(paths.begin(), paths.end());
  return paths;
}

}  // namespace yardstick
