#include "core/world.h"

#include <algorithm>
#include <utility>

#include "core/json_fields.h"

namespace yardstick {
namespace {

// Everything but the seed: runs that agree on it are one world drawn with several seeds.
std::string WorldKey(const World& world) {
  std::string key = world.scene + "\n" + world.scene_file + "\n" + std::to_string(world.frames) + "\n" +
                    (world.sensor ? "on" : "off");
  for (const FieldSource& source : world.field_sources) key += "\n" + source.name + "=" + source.setting;
  return key;
}

// "1", "1, 3", "1-5", "1-3, 7": consecutive seeds as ranges.
std::string SeedList(const std::vector<uint64_t>& seeds) {
  std::string text;
  for (size_t i = 0; i < seeds.size();) {
    size_t j = i;
    while (j + 1 < seeds.size() && seeds[j + 1] == seeds[j] + 1) ++j;
    if (!text.empty()) text += ", ";
    text += std::to_string(seeds[i]);
    if (j > i) {
      text += j >= i + 2 ? "-" : ", ";
      text += std::to_string(seeds[j]);
    }
    i = j + 1;
  }
  return text;
}

}  // namespace

Json WorldToJson(const World& world) {
  Json sources = Json::array();
  for (const FieldSource& source : world.field_sources)
    sources.push_back({{"name", source.name}, {"setting", source.setting}});
  return {{"scene", world.scene},   {"scene_file", world.scene_file}, {"seed", world.seed},
          {"frames", world.frames}, {"sensor", world.sensor},         {"field_sources", sources}};
}

World WorldFromJson(const Json& json, const std::string& prefix) {
  World world;
  world.scene = StringField(json, "scene", prefix);
  world.scene_file = StringField(json, "scene_file", prefix);
  const Json& seed = RequireField(json, "seed", prefix);
  if (!seed.is_number_unsigned()) ThrowWrongValue(prefix + "seed", seed, "a seed (an integer >= 0)");
  world.seed = seed.get<uint64_t>();
  const int64_t frames = IntegerField(json, "frames", prefix);
  if (frames < 0 || frames > 10'000'000) ThrowWrongValue(prefix + "frames", json["frames"], "a frame count");
  world.frames = static_cast<int>(frames);
  world.sensor = BoolField(json, "sensor", prefix);
  const Json& sources = RequireField(json, "field_sources", prefix);
  if (!sources.is_array()) ThrowWrongValue(prefix + "field_sources", sources, "a list of {name, setting}");
  for (size_t i = 0; i < sources.size(); ++i) {
    const std::string at = prefix + "field_sources[" + std::to_string(i) + "].";
    world.field_sources.push_back({StringField(sources[i], "name", at), StringField(sources[i], "setting", at)});
  }
  return world;
}

std::vector<std::string> DescribeWorlds(const std::vector<std::optional<World>>& worlds) {
  std::vector<std::string> lines;
  std::vector<std::pair<std::string, std::vector<size_t>>> groups;  // in order of first run
  std::vector<size_t> unrecorded;
  for (size_t i = 0; i < worlds.size(); ++i) {
    if (!worlds[i]) {
      unrecorded.push_back(i);
      continue;
    }
    const std::string key = WorldKey(*worlds[i]);
    auto group = std::find_if(groups.begin(), groups.end(), [&](const auto& g) { return g.first == key; });
    if (group == groups.end())
      groups.push_back({key, {i}});
    else
      group->second.push_back(i);
  }
  for (const auto& [key, runs] : groups) {
    const World& world = *worlds[runs.front()];
    std::vector<uint64_t> seeds;
    for (size_t run : runs) seeds.push_back(worlds[run]->seed);
    std::sort(seeds.begin(), seeds.end());
    std::string line = world.scene + " (" + world.scene_file + "), " + std::to_string(world.frames) + " frames" +
                       (world.sensor ? "" : ", sensor off (ideal images)") + ", seed" +
                       (seeds.size() > 1 ? "s " : " ") + SeedList(seeds) + ": ";
    if (world.field_sources.empty()) {
      line +=
          "no field source on (the paper's world: global shutter, exact calibration, lossless frames, flat codes "
          "at their surveyed places)";
    } else {
      for (size_t k = 0; k < world.field_sources.size(); ++k) {
        const FieldSource& source = world.field_sources[k];
        line += (k ? "; " : "") + source.name + " (" + source.setting + ")";
      }
    }
    lines.push_back(line);
  }
  for (size_t run : unrecorded)
    lines.push_back("run " + std::to_string(run + 1) +
                    ": world not recorded (real video, or a run folder from before manifest.json named its world)");
  return lines;
}

}  // namespace yardstick
