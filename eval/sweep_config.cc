#include "eval/sweep_config.h"

#include <algorithm>

#include <yaml-cpp/yaml.h>

#include <set>
#include <sstream>

#include "core/error.h"
#include "core/rng.h"

namespace fs = std::filesystem;

namespace yardstick {
namespace {

std::string Where(const fs::path& path, const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  return path.string() + ":" + std::to_string(mark.line + 1);
}

std::vector<std::string> Strings(const YAML::Node& node, const fs::path& path, const std::string& field) {
  std::vector<std::string> values;
  if (node.IsScalar()) {
    values.push_back(node.as<std::string>());
  } else if (node.IsSequence()) {
    for (const auto& item : node) {
      if (!item.IsScalar()) throw InputError(Where(path, item) + ": " + field + " must list plain values");
      values.push_back(item.as<std::string>());
    }
  } else {
    throw InputError(Where(path, node) + ": " + field + " must be a value or a list");
  }
  if (values.empty()) throw InputError(Where(path, node) + ": " + field + " is empty");
  return values;
}

// Sets `dotted` (a.b.c) in `root` to the scalar `value`, creating maps on the way.
void SetPath(YAML::Node root, const std::string& dotted, const std::string& value) {
  std::vector<std::string> keys;
  std::stringstream parts(dotted);
  std::string key;
  while (std::getline(parts, key, '.')) keys.push_back(key);
  YAML::Node node = root;
  for (size_t i = 0; i + 1 < keys.size(); ++i) {
    if (!node[keys[i]] || !node[keys[i]].IsMap()) node[keys[i]] = YAML::Node(YAML::NodeType::Map);
    node.reset(node[keys[i]]);
  }
  node[keys.back()] = YAML::Load(value);
}

}  // namespace

int SweepConfig::cells() const {
  int cells = 1;
  for (const SweepAxis& axis : grid) cells *= static_cast<int>(axis.values.size());
  return cells;
}

SweepConfig LoadSweepConfig(const fs::path& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw InputError("--config '" + path.string() + "' does not exist");
  YAML::Node root;
  try {
    root = YAML::LoadFile(path.string());
  } catch (const YAML::Exception& e) {
    throw InputError(path.string() + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax error: " + e.msg);
  }
  if (!root.IsMap()) throw InputError(path.string() + ": a sweep file is a map of fields");
  static const std::set<std::string> kKnown = {"name", "seed",     "scene", "trials_per_cell", "scene_overrides",
                                               "grid", "estimator"};
  for (const auto& entry : root) {
    const std::string key = entry.first.as<std::string>();
    if (!kKnown.count(key)) throw InputError(Where(path, entry.first) + ": unknown field '" + key + "'");
  }
  SweepConfig config;
  config.source = path;
  try {
    config.name = root["name"] ? root["name"].as<std::string>() : path.stem().string();
    config.seed = root["seed"] ? root["seed"].as<uint64_t>() : 0;
    if (!root["scene"]) throw InputError(path.string() + ": field 'scene' is missing");
    config.scene = root["scene"].as<std::string>();
    if (config.scene.is_relative() && !fs::exists(config.scene))
      config.scene = path.parent_path() / ".." / config.scene;
    if (!fs::is_regular_file(config.scene, ec)) {
      throw InputError(Where(path, root["scene"]) + ": scene = '" + root["scene"].as<std::string>() +
                       "' does not exist");
    }
    config.trials_per_cell = root["trials_per_cell"] ? root["trials_per_cell"].as<int>() : 1;
    if (config.trials_per_cell < 1) {
      throw InputError(Where(path, root["trials_per_cell"]) +
                       ": trials_per_cell = " + std::to_string(config.trials_per_cell) + " must be at least 1");
    }
    if (const YAML::Node overrides = root["scene_overrides"]) {
      for (const auto& entry : overrides) {
        config.scene_overrides.emplace_back(entry.first.as<std::string>(),
                                            Strings(entry.second, path, "scene_overrides")[0]);
      }
    }
    const YAML::Node grid = root["grid"];
    if (!grid || !grid.IsMap() || grid.size() == 0) {
      throw InputError(path.string() + ": field 'grid' must map at least one scene parameter to its values");
    }
    for (const auto& entry : grid) {
      SweepAxis axis;
      axis.path = entry.first.as<std::string>();
      axis.values = Strings(entry.second, path, "grid." + axis.path);
      config.grid.push_back(axis);
    }
    if (const YAML::Node estimator = root["estimator"]) {
      for (const auto& entry : estimator) {
        const std::string key = entry.first.as<std::string>();
        if (key == "segmenter") {
          config.segmenter = entry.second.as<std::string>();
        } else if (key == "keypoints") {
          config.keypoints.clear();
          for (const std::string& v : Strings(entry.second, path, "estimator.keypoints"))
            config.keypoints.push_back(ParseKeypointSet(v));
        } else if (key == "pnp") {
          config.pnp.clear();
          for (const std::string& v : Strings(entry.second, path, "estimator.pnp"))
            config.pnp.push_back(ParsePnpMethod(v));
        } else if (key == "methods") {
          config.methods.clear();
          for (const std::string& v : Strings(entry.second, path, "estimator.methods")) {
            if (v != "paper" && v != "best") {
              throw InputError(Where(path, entry.first) + ": estimator.methods value '" + v +
                               "' is not one of paper, best");
            }
            if (std::find(config.methods.begin(), config.methods.end(), v) == config.methods.end())
              config.methods.push_back(v);
          }
        } else {
          throw InputError(Where(path, entry.first) + ": unknown field 'estimator." + key + "'");
        }
      }
    }
  } catch (const YAML::Exception& e) {
    throw InputError(path.string() + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  } catch (const InputError& e) {
    const std::string text = e.what();
    if (text.find(path.string()) == std::string::npos) throw InputError(path.string() + ": " + text);
    throw;
  }
  return config;
}

TrialSpec MakeTrial(const SweepConfig& config, int index) {
  TrialSpec trial;
  trial.index = index;
  trial.cell = index / config.trials_per_cell;
  trial.repeat = index % config.trials_per_cell;
  int rest = trial.cell;
  // The last axis varies fastest.
  std::vector<std::pair<std::string, std::string>> assignment(config.grid.size());
  for (size_t a = config.grid.size(); a-- > 0;) {
    const SweepAxis& axis = config.grid[a];
    const int n = static_cast<int>(axis.values.size());
    assignment[a] = {axis.path, axis.values[rest % n]};
    rest /= n;
  }
  trial.assignment = assignment;
  trial.seed = ItemSeed(config.seed, "trial", static_cast<uint64_t>(index));
  return trial;
}

std::string TrialSceneYaml(const SweepConfig& config, const TrialSpec& trial) {
  YAML::Node scene = YAML::LoadFile(config.scene.string());
  for (const auto& [key, value] : config.scene_overrides) SetPath(scene, key, value);
  for (const auto& [key, value] : trial.assignment) SetPath(scene, key, value);
  YAML::Emitter out;
  out << scene;
  return std::string(out.c_str()) + "\n";
}

std::pair<int, int> ParseShard(const std::string& text) {
  int k = 0, n = 0;
  char slash = 0;
  std::istringstream in(text);
  if (!(in >> k >> slash >> n) || slash != '/' || !in.eof() || n < 1 || k < 1 || k > n) {
    throw InputError("--shard = '" + text + "': expected K/N with 1 <= K <= N, e.g. 2/4");
  }
  return {k, n};
}

}  // namespace yardstick
