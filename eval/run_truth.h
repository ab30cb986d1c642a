#pragma once

#include <filesystem>
#include <vector>

#include "core/run_folder.h"

namespace yardstick {

// A marker as the run folder's markers.json records it: the ground truth eval scores against.
using TruthMarker = MarkerRecord;

// RunFolder(run_dir).ReadMarkers(): throws InputError naming the file and field when
// markers.json is missing or malformed.
std::vector<TruthMarker> ReadRunTruth(const std::filesystem::path& run_dir);

}  // namespace yardstick
