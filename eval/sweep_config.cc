#include "eval/sweep_config.h"

#include <algorithm>
#include <cctype>
#include <optional>

#include <yaml-cpp/yaml.h>

#include <fstream>
#include <sstream>

#include "core/error.h"
#include "core/rng.h"
#include "core/yaml_reader.h"

namespace fs = std::filesystem;

namespace yardstick {
namespace {

// The index a path part names in a list of `size` items (ground_codes.0.version), or nothing.
std::optional<size_t> ListIndex(const std::string& part, size_t size) {
  const auto digit = [](unsigned char c) { return std::isdigit(c) != 0; };
  if (part.empty() || part.size() > 6 || !std::all_of(part.begin(), part.end(), digit)) return std::nullopt;
  const size_t index = std::stoul(part);
  return index < size ? std::optional<size_t>(index) : std::nullopt;
}

// Sets `dotted` (a.b.c) in `root` to the scalar `value`, creating maps on the way; a number
// after a list (ground_codes.0.side_m) names one of its items, which must exist.
void SetPath(YAML::Node root, const std::string& dotted, const std::string& value) {
  std::vector<std::string> keys;
  std::stringstream parts(dotted);
  std::string key;
  while (std::getline(parts, key, '.')) keys.push_back(key);
  YAML::Node node = root;
  for (size_t i = 0; i + 1 < keys.size(); ++i) {
    if (node.IsSequence()) {
      const std::optional<size_t> index = ListIndex(keys[i], node.size());
      if (!index) {
        throw InputError("scene path '" + dotted + "': '" + keys[i] + "' is not an item of a list of " +
                         std::to_string(node.size()));
      }
      node.reset(node[*index]);
      continue;
    }
    if (!node[keys[i]] || !(node[keys[i]].IsMap() || node[keys[i]].IsSequence()))
      node[keys[i]] = YAML::Node(YAML::NodeType::Map);
    node.reset(node[keys[i]]);
  }
  if (node.IsSequence() || (node.IsMap() && node[keys.back()] && node[keys.back()].IsSequence())) {
    throw InputError("scene path '" + dotted + "' ends in a list: name a field of one of its items");
  }
  node[keys.back()] = YAML::Load(value);
}

// `paths` is one dotted path or several joined by commas (ground_codes.0.side_m,
// inventory.code_side_m): one axis that sets each of them to the same value.
void SetPaths(YAML::Node root, const std::string& paths, const std::string& value) {
  std::stringstream parts(paths);
  std::string path;
  while (std::getline(parts, path, ',')) {
    const size_t first = path.find_first_not_of(' '), last = path.find_last_not_of(' ');
    if (first == std::string::npos) throw InputError("scene path '" + paths + "' has an empty part");
    SetPath(root, path.substr(first, last - first + 1), value);
  }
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
  const YAML::Node root = LoadYamlFile(path);
  YamlMapReader top(path, root, "", "sweep");
  SweepConfig config;
  config.source = path;
  config.name = top.String("name", path.stem().string());
  config.seed = top.U64("seed", 0);
  const std::string scene = top.RequiredString("scene");
  config.scene = scene;
  if (config.scene.is_relative() && !fs::exists(config.scene, ec))
    config.scene = path.parent_path() / ".." / config.scene;
  if (!fs::is_regular_file(config.scene, ec))
    top.Fail(top.Get("scene"), "scene", "'" + scene + "'",
             "does not exist (looked in the working directory and in '" + (path.parent_path() / "..").string() + "')");
  config.trials_per_cell = top.Int("trials_per_cell", 1);
  if (config.trials_per_cell < 1) {
    top.Fail(top.Get("trials_per_cell"), "trials_per_cell", std::to_string(config.trials_per_cell),
             "must be at least 1");
  }
  if (top.Has("scene_overrides")) {
    YamlMapReader overrides = top.Map("scene_overrides");
    for (const auto& [key, value] : overrides.Entries()) {
      if (!value.IsScalar())
        overrides.Fail(value, overrides.Field(key), YamlValueText(value), "expected one plain value");
      config.scene_overrides.emplace_back(key, value.Scalar());
      config.overrides_where.push_back(YamlWhere(path, value.Mark()));
    }
  }
  const auto read_set = [&](YamlMapReader& set, SweepCase* into) {
    for (const auto& [key, value] : set.Entries()) {
      if (!value.IsScalar()) set.Fail(value, set.Field(key), YamlValueText(value), "expected one plain value");
      if (key == kSweepCaseAxis) set.Fail(value, set.Field(key), value.Scalar(), "'case' is not a scene field");
      into->set.emplace_back(key, value.Scalar());
      into->where.push_back(YamlWhere(path, value.Mark()));
    }
  };
  if (top.Has("cases") && top.Has("error_budget"))
    top.Fail(top.Get("error_budget"), "error_budget", "", "give either cases or error_budget, not both");
  if (top.Has("cases")) {
    const std::vector<YAML::Node> items = top.List("cases");
    if (items.empty()) top.Fail(top.Get("cases"), "cases", "[]", "must list at least one case");
    for (size_t i = 0; i < items.size(); ++i) {
      YamlMapReader item(path, items[i], IndexedField("cases", i), "sweep");
      SweepCase c;
      c.name = item.RequiredString("name");
      if (c.name.empty()) item.Fail(item.Get("name"), item.Field("name"), "''", "must not be empty");
      for (const SweepCase& other : config.cases)
        if (other.name == c.name) item.Fail(item.Get("name"), item.Field("name"), "'" + c.name + "'", "named twice");
      if (item.Has("set")) {
        YamlMapReader set = item.Map("set");
        read_set(set, &c);
      }
      item.Finish();
      config.cases.push_back(std::move(c));
    }
  }
  if (top.Has("error_budget")) {
    YamlMapReader budget = top.Map("error_budget");
    std::vector<SweepCase> sources;
    for (const auto& [name, value] : budget.Entries()) {
      YamlMapReader off = budget.Map(name);
      SweepCase source;
      source.name = name;
      read_set(off, &source);
      if (source.set.empty())
        off.Fail(off.node(), "error_budget." + name, "{}", "must name the scene values that turn the source off");
      sources.push_back(std::move(source));
    }
    if (sources.empty()) budget.Fail(budget.node(), "error_budget", "{}", "must name at least one source");
    config.cases = ErrorBudgetCases(sources);
  }
  if (!config.cases.empty()) {
    const std::string cases_where = YamlWhere(path, top.Get(top.Has("cases") ? "cases" : "error_budget").Mark());
    SweepAxis axis;
    axis.path = kSweepCaseAxis;
    for (const SweepCase& c : config.cases) {
      axis.values.push_back(c.name);
      axis.where.push_back(c.where.empty() ? cases_where : c.where.front());
    }
    config.grid.push_back(axis);
  }
  // The grid may be absent when cases are given; then the cases are the only axis.
  const bool has_grid = top.Has("grid") || config.cases.empty();
  YamlMapReader grid =
      has_grid ? top.Map("grid") : YamlMapReader(path, YAML::Node(YAML::NodeType::Map), "grid", "sweep");
  if (has_grid && grid.node().size() == 0 && config.cases.empty())
    grid.Fail(grid.node(), "grid", "{}", "must map at least one scene parameter to its values");
  for (const auto& [key, value] : grid.Entries()) {
    if (key == kSweepCaseAxis)
      grid.Fail(value, "grid.case", YamlValueText(value), "'case' is the cases' axis, not a scene field");
    SweepAxis axis;
    axis.path = key;
    axis.values = grid.Scalars(key);
    const YAML::Node node = grid.Get(key);
    for (size_t i = 0; i < axis.values.size(); ++i)
      axis.where.push_back(YamlWhere(path, (node.IsSequence() ? node[i] : node).Mark()));
    config.grid.push_back(axis);
  }
  if (top.Has("estimator")) {
    YamlMapReader estimator = top.Map("estimator");
    config.segmenter = estimator.String("segmenter", config.segmenter);
    // Each value is checked where it stands, so the message points at it.
    const auto each = [&](const std::string& key, const auto& take) {
      const std::vector<std::string> values = estimator.Scalars(key);
      const YAML::Node node = estimator.Get(key);
      for (size_t i = 0; i < values.size(); ++i) {
        const YAML::Node at = node.IsSequence() ? node[i] : node;
        const std::string field = node.IsSequence() ? IndexedField(estimator.Field(key), i) : estimator.Field(key);
        try {
          take(values[i]);
        } catch (const InputError& e) {
          // The parsers speak of their CLI flag ("--pnp: 'x' is not one of ..."); keep the list.
          std::string why = e.what();
          const size_t list = why.find("is not one of");
          if (list != std::string::npos) why = why.substr(list + 3);
          estimator.Fail(at, field, "'" + values[i] + "'", why);
        }
      }
    };
    if (estimator.Has("keypoints")) {
      config.keypoints.clear();
      each("keypoints", [&](const std::string& v) { config.keypoints.push_back(ParseKeypointSet(v)); });
    }
    if (estimator.Has("pnp")) {
      config.pnp.clear();
      each("pnp", [&](const std::string& v) { config.pnp.push_back(ParsePnpMethod(v)); });
    }
    if (estimator.Has("methods")) {
      config.methods.clear();
      each("methods", [&](const std::string& v) {
        if (v != "paper" && v != "best") throw InputError("expected paper or best");
        if (std::find(config.methods.begin(), config.methods.end(), v) == config.methods.end())
          config.methods.push_back(v);
      });
    }
    estimator.Finish();
  }
  top.Finish();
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

std::vector<SweepCase> ErrorBudgetCases(const std::vector<SweepCase>& sources_off) {
  std::vector<SweepCase> cases;
  SweepCase all_on, all_off;
  all_on.name = "all_on";
  all_off.name = "all_off";
  for (const SweepCase& source : sources_off) {
    all_off.set.insert(all_off.set.end(), source.set.begin(), source.set.end());
    all_off.where.insert(all_off.where.end(), source.where.begin(), source.where.end());
  }
  cases.push_back(all_on);
  cases.push_back(all_off);
  for (const SweepCase& source : sources_off) {
    SweepCase only;
    only.name = "only:" + source.name;
    for (const SweepCase& other : sources_off) {
      if (&other == &source) continue;
      only.set.insert(only.set.end(), other.set.begin(), other.set.end());
      only.where.insert(only.where.end(), other.where.begin(), other.where.end());
    }
    cases.push_back(only);
  }
  for (const SweepCase& source : sources_off) {
    SweepCase without = source;
    without.name = "without:" + source.name;
    cases.push_back(without);
  }
  return cases;
}

std::string TrialSceneYaml(const SweepConfig& config, const TrialSpec& trial) {
  YAML::Node scene = LoadYamlFile(config.scene);
  for (const auto& [key, value] : config.scene_overrides) SetPaths(scene, key, value);
  for (const auto& [key, value] : trial.assignment) {
    if (key != kSweepCaseAxis) {
      SetPaths(scene, key, value);
      continue;
    }
    for (const SweepCase& c : config.cases)
      if (c.name == value)
        for (const auto& [path, text] : c.set) SetPaths(scene, path, text);
  }
  YAML::Emitter out;
  out << scene;
  return std::string(out.c_str()) + "\n";
}

namespace {

// A scene's message without its "FILE:LINE:COL: " (lines of a text the sweep made, not a file).
std::string WithoutPlace(const std::string& message, const fs::path& scene) {
  const std::string prefix = scene.string() + ":";
  if (message.compare(0, prefix.size(), prefix) != 0) return message;
  const size_t colon = message.find(": ", prefix.size());
  return colon == std::string::npos ? message : message.substr(colon + 2);
}

// The refusal of the scene with the overrides and `values` set, or "".
std::string SceneRefusal(const SweepConfig& config, const std::vector<std::pair<std::string, std::string>>& values,
                         const SceneTextParser& parse) {
  TrialSpec trial = MakeTrial(config, 0);
  trial.assignment = values;
  try {
    parse(TrialSceneYaml(config, trial), trial.seed);
  } catch (const InputError& e) {
    return WithoutPlace(e.what(), config.scene);
  }
  return "";
}

}  // namespace

void CheckSweepValues(const SweepConfig& config, const SceneTextParser& parse) {
  const std::string scene = "the scene '" + config.scene.string() + "' refuses ";
  if (const std::string why = SceneRefusal(config, {}, parse); !why.empty()) {
    // The scene file itself, where it fails alone, is the place to point at.
    std::ifstream in(config.scene, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    parse(text.str(), MakeTrial(config, 0).seed);
    const std::string where = config.overrides_where.empty() ? config.source.string() : config.overrides_where[0];
    throw InputError(where + ": scene_overrides: " + scene + "them: " + why);
  }
  for (const SweepAxis& axis : config.grid) {
    for (size_t i = 0; i < axis.values.size(); ++i) {
      if (axis.path == kSweepCaseAxis) {
        if (const std::string why = SceneRefusal(config, {{axis.path, axis.values[i]}}, parse); !why.empty())
          throw InputError(axis.where[i] + ": case '" + axis.values[i] + "': " + scene + "it: " + why);
        continue;
      }
      if (const std::string why = SceneRefusal(config, {{axis.path, axis.values[i]}}, parse); !why.empty()) {
        throw InputError(axis.where[i] + ": " + IndexedField("grid." + axis.path, i) + " = '" + axis.values[i] +
                         "': " + scene + "it: " + why);
      }
    }
  }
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
