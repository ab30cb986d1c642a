#include "core/data_dir.h"

#include <cstdlib>
#include <string>
#include <vector>

#include "core/error.h"

namespace fs = std::filesystem;

namespace yardstick {
namespace {

fs::path ExecutableDir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : exe.parent_path();
}

}  // namespace

fs::path DataDir() {
  std::vector<fs::path> candidates;
  if (const char* env = std::getenv("YARDSTICK_DATA_DIR"); env != nullptr && *env != '\0') {
    candidates.emplace_back(env);
  } else if (const fs::path exe_dir = ExecutableDir(); !exe_dir.empty()) {
    candidates.push_back(exe_dir / "share" / "yardstick");
    candidates.push_back(exe_dir.parent_path() / "share" / "yardstick");
  }
  std::string tried;
  for (const fs::path& dir : candidates) {
    std::error_code ec;
    if (fs::is_directory(dir / "scenes", ec)) return dir.lexically_normal();
    tried += (tried.empty() ? "" : ", ") + dir.string();
  }
  throw InputError("cannot find yardstick's data folder (scenes/, models/); looked in " +
                   (tried.empty() ? std::string("nothing: /proc/self/exe is unreadable") : tried) +
                   "; set YARDSTICK_DATA_DIR");
}

}  // namespace yardstick
