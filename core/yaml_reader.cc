#include "core/yaml_reader.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>

#include "core/error.h"
#include "core/input_file.h"

namespace fs = std::filesystem;

namespace yardstick {

namespace {

// yaml-cpp keeps the first of two equal keys and drops the second without a word; a scene
// whose second `camera:` silently loses is worse than one that does not load. The walk is
// capped in depth and in nodes: an alias to its own ancestor (`&a [*a]`) makes yaml-cpp's tree a
// cycle, and nested aliases ("billion laughs") make it exponentially large.
class DuplicateKeyCheck {
 public:
  explicit DuplicateKeyCheck(const fs::path& source) : source_(source) {}

  void Walk(const YAML::Node& node, int depth) {
    if (depth > 256 || ++visited_ > (size_t{1} << 24)) {
      throw InputError(YamlWhere(source_, node.Mark()) +
                       ": nested deeper than 256 levels or expanding past 16 M nodes (aliases to aliases?)");
    }
    if (node.IsSequence()) {
      for (const YAML::Node& item : node) Walk(item, depth + 1);
    } else if (node.IsMap()) {
      std::set<std::string> keys;
      for (auto it = node.begin(); it != node.end(); ++it) {
        if (it->first.IsScalar() && !keys.insert(it->first.Scalar()).second) {
          throw InputError(YamlWhere(source_, it->first.Mark()) + ": duplicate key '" + it->first.Scalar() +
                           "' (a key may appear once in a map)");
        }
        Walk(it->second, depth + 1);
      }
    }
  }

 private:
  const fs::path& source_;
  size_t visited_ = 0;
};

}  // namespace

YAML::Node LoadYamlText(const std::string& text, const fs::path& source) {
  try {
    YAML::Node root = YAML::Load(text);
    DuplicateKeyCheck(source).Walk(root, 0);
    return root;
  } catch (const YAML::ParserException& e) {
    throw InputError(YamlWhere(source, e.mark) + ": YAML syntax error: " + e.msg);
  } catch (const YAML::Exception& e) {
    throw InputError(source.string() + ": cannot parse YAML: " + e.what());
  }
}

YAML::Node LoadYamlFile(const fs::path& path) { return LoadYamlText(ReadInputFile(path, InputKind::kYaml), path); }

std::string YamlWhere(const fs::path& file, const YAML::Mark& mark) {
  std::string where = file.string();
  if (mark.line >= 0) where += ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
  return where;
}

std::string YamlValueText(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "(empty)";
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsSequence()) return "(a list)";
  return "(a map)";
}

std::string YamlNumberText(double value) {
  char text[64];
  std::snprintf(text, sizeof(text), "%.15g", value);
  if (std::strtod(text, nullptr) != value) std::snprintf(text, sizeof(text), "%.17g", value);
  return text;
}

std::string IndexedField(const std::string& field, size_t index) { return field + "[" + std::to_string(index) + "]"; }

YamlMapReader::YamlMapReader(fs::path file, const YAML::Node& node, std::string path, std::string document)
    : file_(std::move(file)), node_(node), path_(std::move(path)), document_(std::move(document)) {
  if (!node_.IsMap()) Fail(node_, path_.empty() ? document_ : path_, YamlValueText(node_), "expected a map of fields");
}

void YamlMapReader::Fail(const YAML::Node& at, const std::string& field, const std::string& value,
                         const std::string& why) const {
  const YAML::Mark mark = at.IsDefined() ? at.Mark() : node_.Mark();
  std::string message = YamlWhere(file_, mark) + ": " + field;
  if (!value.empty()) message += " = " + value;
  throw InputError(message + ": " + why);
}

bool YamlMapReader::Has(const std::string& key) {
  used_.insert(key);
  const YAML::Node child = node_[key];
  return child.IsDefined() && !child.IsNull();
}

YAML::Node YamlMapReader::Get(const std::string& key) {
  used_.insert(key);
  return node_[key];
}

YAML::Node YamlMapReader::Require(const std::string& key) {
  if (!Has(key))
    Fail(node_, Field(key), "", "missing field (required in '" + (path_.empty() ? document_ : path_) + "')");
  return Get(key);
}

YamlMapReader YamlMapReader::Map(const std::string& key) {
  return YamlMapReader(file_, Require(key), Field(key), document_);
}

double YamlMapReader::Number(const YAML::Node& value, const std::string& field) const {
  const double v = Convert<double>(value, field, "a number");
  if (!std::isfinite(v)) Fail(value, field, YamlValueText(value), "expected a finite number");
  return v;
}

double YamlMapReader::Double(const std::string& key, double fallback) {
  return Has(key) ? Number(Get(key), Field(key)) : fallback;
}

double YamlMapReader::RequiredDouble(const std::string& key) { return Number(Require(key), Field(key)); }

double YamlMapReader::Positive(const std::string& key, double fallback) {
  const double v = Double(key, fallback);
  if (!(v > 0.0)) Fail(Get(key), Field(key), YamlNumberText(v), "must be positive");
  return v;
}

double YamlMapReader::NonNegative(const std::string& key, double fallback) {
  const double v = Double(key, fallback);
  if (!(v >= 0.0)) Fail(Get(key), Field(key), YamlNumberText(v), "must not be negative");
  return v;
}

int YamlMapReader::Int(const std::string& key, int fallback) {
  return Has(key) ? Convert<int>(Get(key), Field(key), "an integer") : fallback;
}

uint64_t YamlMapReader::U64(const std::string& key, uint64_t fallback) {
  if (!Has(key)) return fallback;
  const YAML::Node v = Get(key);
  // yaml-cpp reads "-1" as 2^64 - 1.
  if (v.IsScalar() && !v.Scalar().empty() && v.Scalar()[0] == '-')
    Fail(v, Field(key), YamlValueText(v), "expected a non-negative integer");
  return Convert<uint64_t>(v, Field(key), "a non-negative integer");
}

bool YamlMapReader::Bool(const std::string& key, bool fallback) {
  return Has(key) ? Convert<bool>(Get(key), Field(key), "true or false") : fallback;
}

std::string YamlMapReader::String(const std::string& key, const std::string& fallback) {
  return Has(key) ? Convert<std::string>(Get(key), Field(key), "a string") : fallback;
}

std::string YamlMapReader::RequiredString(const std::string& key) {
  return Convert<std::string>(Require(key), Field(key), "a string");
}

std::vector<std::string> YamlMapReader::Scalars(const std::string& key) {
  const YAML::Node node = Require(key);
  std::vector<std::string> values;
  if (node.IsScalar()) {
    values.push_back(node.Scalar());
  } else if (node.IsSequence()) {
    for (size_t i = 0; i < node.size(); ++i) {
      if (!node[i].IsScalar())
        Fail(node[i], IndexedField(Field(key), i), YamlValueText(node[i]), "expected a plain value");
      values.push_back(node[i].Scalar());
    }
  } else {
    Fail(node, Field(key), YamlValueText(node), "expected a value or a list of values");
  }
  if (values.empty()) Fail(node, Field(key), "[]", "expected at least one value");
  return values;
}

Eigen::Vector2d YamlMapReader::Range(const std::string& key, const Eigen::Vector2d& fallback) {
  const Eigen::Vector2d r = Vec<2>(key, fallback);
  if (r[1] < r[0])
    Fail(Get(key), Field(key), "[" + YamlNumberText(r[0]) + ", " + YamlNumberText(r[1]) + "]",
         "expected [low, high] with low <= high");
  return r;
}

Eigen::Vector2d YamlMapReader::PositiveRange(const std::string& key, const Eigen::Vector2d& fallback) {
  const Eigen::Vector2d r = Range(key, fallback);
  if (!(r[0] > 0.0)) Fail(Get(key), Field(key) + "[0]", YamlNumberText(r[0]), "must be positive");
  return r;
}

Pose YamlMapReader::Matrix(const YAML::Node& value, const std::string& field) const {
  if (!value.IsSequence() || value.size() != 4)
    Fail(value, field, YamlValueText(value), "expected a 4x4 row-major matrix (4 lists of 4 numbers)");
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r) m.row(r) = Vector<4>(value[r], IndexedField(field, static_cast<size_t>(r))).transpose();
  const Eigen::Matrix3d rot = m.topLeftCorner<3, 3>();
  if ((rot.transpose() * rot - Eigen::Matrix3d::Identity()).norm() > 1e-6 || rot.determinant() < 0 ||
      (m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-9) {
    Fail(value, field, "", "not a rigid transform (rotation not orthonormal or last row not 0 0 0 1)");
  }
  Pose pose = Pose::Identity();
  pose.linear() = rot;
  pose.translation() = m.topRightCorner<3, 1>();
  return pose;
}

std::vector<YAML::Node> YamlMapReader::List(const std::string& key) {
  std::vector<YAML::Node> items;
  if (!Has(key)) return items;
  const YAML::Node list = Get(key);
  if (!list.IsSequence()) Fail(list, Field(key), YamlValueText(list), "expected a list");
  for (size_t i = 0; i < list.size(); ++i) items.push_back(list[i]);
  return items;
}

std::vector<std::pair<std::string, YAML::Node>> YamlMapReader::Entries() {
  std::vector<std::pair<std::string, YAML::Node>> entries;
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    if (!it->first.IsScalar()) Fail(it->first, Field("?"), YamlValueText(it->first), "expected a plain key");
    const std::string key = it->first.Scalar();
    used_.insert(key);
    entries.emplace_back(key, it->second);
  }
  return entries;
}

void YamlMapReader::Finish() const {
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const std::string key = it->first.IsScalar() ? it->first.Scalar() : "?";
    if (!used_.count(key)) Fail(it->first, Field(key), "", "unknown key");
  }
}

}  // namespace yardstick
