#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace yardstick {

// One path a command reads or writes, with the flag that named it (for the message).
struct FlagPath {
  std::string flag;
  std::filesystem::path path;  // empty: not given, skipped
};

// Refuses (InputError naming both flags and the path) a command's outputs that would replace
// or delete one of its inputs or each other. Paths are compared canonically (symlinks and
// "..", a trailing slash). Refused: an output that is an input or another output; an output
// that contains an input or another output (replacing it would delete them). Allowed: an
// output inside an input folder (--detections-out in a run folder, a report beside it): the
// guard knows the inputs by the paths the flags name, not by the files inside them.
void CheckOutputsApart(const std::vector<FlagPath>& outputs, const std::vector<FlagPath>& inputs);

// CheckOutputsApart for outputs that are single files, each also a regular file or a new name
// (CheckOutputFile: a device, FIFO, socket or folder is refused).
void CheckOutputFilesApart(const std::vector<FlagPath>& outputs, const std::vector<FlagPath>& inputs);

}  // namespace yardstick
