#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/pose.h"

namespace yardstick {

// A marker as the run folder's markers.json records it: the ground truth eval scores against.
struct TruthMarker {
  std::string id;
  bool ground = false;
  std::string payload;
  double side_m = 0.0;
  Pose T_world_marker = Pose::Identity();  // its origin is the symbol centre
};

// Throws InputError naming the file and field when markers.json is missing or malformed.
std::vector<TruthMarker> ReadRunTruth(const std::filesystem::path& run_dir);

}  // namespace yardstick
