#include "eval/run_truth.h"

namespace yardstick {

std::vector<TruthMarker> ReadRunTruth(const std::filesystem::path& run_dir) { return RunFolder(run_dir).ReadMarkers(); }

}  // namespace yardstick
