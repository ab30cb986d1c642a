#pragma once

// The world a result was measured in: a scene, its seed, and the error sources of the field model
// (docs/field-model.md) it had on, with their settings. `render` writes it into manifest.json
// ("world", docs/reference/run-folder.md), sweeps into their reports; every accuracy report
// prints it beside its figures, so no number is read without the world it holds in.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/json_io.h"

namespace yardstick {

// One source that is on: its name as an error budget names it ("calibration", "rolling_shutter",
// ...) and its setting in words.
struct FieldSource {
  std::string name;
  std::string setting;
};

struct World {
  std::string scene;       // the scene's name
  std::string scene_file;  // as given to render
  uint64_t seed = 0;
  int frames = 0;
  bool sensor = true;                      // false: `render --sensor off` (the ideal image)
  std::vector<FieldSource> field_sources;  // empty: the paper's world
};

Json WorldToJson(const World& world);
// `prefix` as core/json_fields.h's ("'run/manifest.json': world."); InputError naming the field.
World WorldFromJson(const Json& json, const std::string& prefix);

// The worlds of a report's runs in lines, runs of one scene with the same settings joined ("seeds
// 1, 2, 3"): "paper_field (scenes/paper_field.yaml), 300 frames, seeds 1-5: calibration (drawn per
// flight, ...); rolling_shutter (readout 27 ms); ...". A run without a recorded world (real video,
// a run rendered before worlds were recorded) is "not recorded" with its index.
std::vector<std::string> DescribeWorlds(const std::vector<std::optional<World>>& worlds);

}  // namespace yardstick
