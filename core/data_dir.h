#pragma once

#include <filesystem>

namespace yardstick {

// Where yardstick finds what ships beside the binary (scenes/, models/, train/, sweeps/),
// relative to the running executable, so a build tree and an installed copy both work from any
// working folder and no source path is baked into the binary:
//   1. $YARDSTICK_DATA_DIR, when set;
//   2. <folder of the executable>/share/yardstick (a build tree: CMake links it to the sources);
//   3. <folder of the executable>/../share/yardstick (`cmake --install --prefix P`: P/bin, P/share).
// Throws InputError naming the places it looked when none holds a scenes/ folder.
std::filesystem::path DataDir();

}  // namespace yardstick
