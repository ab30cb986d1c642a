#pragma once

// Checked YAML input, shared by scene files and sweep files: loading that turns syntax errors
// into InputError, and a map reader whose typed getters name the field path ("camera.width")
// and whose Finish() rejects unknown keys. Every message reads
//   FILE:LINE:COLUMN: FIELD = VALUE: WHY
// (the value left out where there is none), so a user can go straight to the mistake.

#include <cstdint>
#include <filesystem>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>

#include "core/pose.h"

namespace yardstick {

// YAML text to a node; a syntax error is an InputError naming `source`, line and column.
YAML::Node LoadYamlText(const std::string& text, const std::filesystem::path& source);
// The same from a file; InputError when it cannot be read.
YAML::Node LoadYamlFile(const std::filesystem::path& path);

// "FILE:LINE:COLUMN" (1-based), or just FILE when the mark is unknown.
std::string YamlWhere(const std::filesystem::path& file, const YAML::Mark& mark);
// A node as a message shows it: 'text' for scalars, (empty), (a list) or (a map).
std::string YamlValueText(const YAML::Node& node);
// A double as a message shows it: 15 significant digits unless that does not read back.
std::string YamlNumberText(double value);
// "field[i]".
std::string IndexedField(const std::string& field, size_t index);

// A map node whose keys are checked: every key asked about is marked, Finish() rejects the
// rest. `path` names the map ("camera", "objects[2].codes[0]"); the top level has an empty path
// and is called `document` ("scene", "sweep") in messages.
class YamlMapReader {
 public:
  YamlMapReader(std::filesystem::path file, const YAML::Node& node, std::string path,
                std::string document = "document");

  std::string Field(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  const std::filesystem::path& file() const { return file_; }
  const YAML::Node& node() const { return node_; }

  // Throws InputError "FILE:LINE:COL: field = value: why" at `at` (the map itself when `at` is
  // undefined); `value` may be empty.
  [[noreturn]] void Fail(const YAML::Node& at, const std::string& field, const std::string& value,
                         const std::string& why) const;

  // Whether `key` holds a non-null value; marks it known either way.
  bool Has(const std::string& key);
  // The value (possibly undefined), marked known.
  YAML::Node Get(const std::string& key);
  // The value; "missing field" when absent or null.
  YAML::Node Require(const std::string& key);
  // The map under `key` (required), as a reader of its own.
  YamlMapReader Map(const std::string& key);

  template <typename T>
  T Convert(const YAML::Node& value, const std::string& field, const char* type_name) const {
    if (!value.IsScalar()) Fail(value, field, YamlValueText(value), std::string("expected ") + type_name);
    try {
      return value.as<T>();
    } catch (const YAML::Exception&) {
      Fail(value, field, YamlValueText(value), std::string("expected ") + type_name);
    }
  }
  // A finite double.
  double Number(const YAML::Node& value, const std::string& field) const;

  // Typed getters: `fallback` when the key is absent or null.
  double Double(const std::string& key, double fallback);
  double RequiredDouble(const std::string& key);
  double Positive(const std::string& key, double fallback);
  double NonNegative(const std::string& key, double fallback);
  int Int(const std::string& key, int fallback);
  uint64_t U64(const std::string& key, uint64_t fallback);
  bool Bool(const std::string& key, bool fallback);
  std::string String(const std::string& key, const std::string& fallback);
  std::string RequiredString(const std::string& key);
  // One plain value or a non-empty list of them, as their text (what YAML would read back).
  std::vector<std::string> Scalars(const std::string& key);

  template <int N>
  Eigen::Matrix<double, N, 1> Vector(const YAML::Node& value, const std::string& field) const {
    if (!value.IsSequence() || value.size() != N) {
      Fail(value, field, YamlValueText(value), "expected a list of " + std::to_string(N) + " numbers");
    }
    Eigen::Matrix<double, N, 1> v;
    for (int i = 0; i < N; ++i) v[i] = Number(value[i], IndexedField(field, static_cast<size_t>(i)));
    return v;
  }
  template <int N>
  Eigen::Matrix<double, N, 1> Vec(const std::string& key, const Eigen::Matrix<double, N, 1>& fallback) {
    return Has(key) ? Vector<N>(Get(key), Field(key)) : fallback;
  }
  template <int N>
  Eigen::Matrix<double, N, 1> RequiredVec(const std::string& key) {
    return Vector<N>(Require(key), Field(key));
  }
  // [low, high] with low <= high.
  Eigen::Vector2d Range(const std::string& key, const Eigen::Vector2d& fallback);
  // The same with low > 0.
  Eigen::Vector2d PositiveRange(const std::string& key, const Eigen::Vector2d& fallback);
  // A 4x4 row-major rigid transform.
  Pose Matrix(const YAML::Node& value, const std::string& field) const;

  // The items of the list under `key` (none when absent).
  std::vector<YAML::Node> List(const std::string& key);
  // Every (key, value) of this map in file order, all marked known: for maps whose keys are
  // data (a sweep's dotted scene paths), not a schema.
  std::vector<std::pair<std::string, YAML::Node>> Entries();

  // Throws "unknown key" at the first key nothing asked about.
  void Finish() const;

 private:
  std::filesystem::path file_;
  YAML::Node node_;
  std::string path_;
  std::string document_;
  std::set<std::string> used_;
};

}  // namespace yardstick
