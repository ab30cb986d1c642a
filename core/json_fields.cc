#include "core/json_fields.h"

#include <cmath>
#include <limits>

#include "core/error.h"

namespace yardstick {
namespace {

// "'f': markers[3]." -> "'f': markers[3]", the name of the object the prefix leads into.
std::string ObjectName(std::string prefix) {
  while (!prefix.empty() && (prefix.back() == '.' || prefix.back() == ' ' || prefix.back() == ':')) prefix.pop_back();
  return prefix;
}

bool IsFiniteNumber(const Json& value) { return value.is_number() && std::isfinite(value.get<double>()); }

}  // namespace

std::string QuoteJson(const Json& value) {
  std::string text = value.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  constexpr size_t kMaxChars = 60;
  if (text.size() > kMaxChars) text = text.substr(0, kMaxChars) + "...";
  return text;
}

void ThrowWrongValue(const std::string& name, const Json& value, const std::string& expected) {
  throw InputError(name + " = " + QuoteJson(value) + ": expected " + expected);
}

const Json& RequireField(const Json& object, const char* key, const std::string& prefix) {
  if (!object.is_object()) ThrowWrongValue(ObjectName(prefix), object, "an object");
  const auto it = object.find(key);
  if (it == object.end()) throw InputError(prefix + key + " is missing");
  return *it;
}

std::string StringField(const Json& object, const char* key, const std::string& prefix) {
  const Json& value = RequireField(object, key, prefix);
  if (!value.is_string()) ThrowWrongValue(prefix + key, value, "a string");
  return value.get<std::string>();
}

bool BoolField(const Json& object, const char* key, const std::string& prefix) {
  const Json& value = RequireField(object, key, prefix);
  if (!value.is_boolean()) ThrowWrongValue(prefix + key, value, "true or false");
  return value.get<bool>();
}

int64_t IntegerField(const Json& object, const char* key, const std::string& prefix) {
  const Json& value = RequireField(object, key, prefix);
  if (!value.is_number_integer() ||
      (value.is_number_unsigned() &&
       value.get<uint64_t>() > static_cast<uint64_t>(std::numeric_limits<int64_t>::max())))
    ThrowWrongValue(prefix + key, value, "an integer");
  return value.get<int64_t>();
}

double NumberField(const Json& object, const char* key, const std::string& prefix) {
  const Json& value = RequireField(object, key, prefix);
  if (!IsFiniteNumber(value)) ThrowWrongValue(prefix + key, value, "a finite number");
  return value.get<double>();
}

template <int N>
std::array<Eigen::Matrix<double, N, 1>, 4> PointsFromJson(const Json& value, const std::string& name) {
  const char* point_form = N == 2 ? "[x, y]" : "[x, y, z]";
  if (!value.is_array() || value.size() != 4)
    ThrowWrongValue(name, value, std::string("four ") + point_form + " points");
  std::array<Eigen::Matrix<double, N, 1>, 4> points;
  for (size_t k = 0; k < 4; ++k) {
    const Json& point = value[k];
    bool ok = point.is_array() && point.size() == static_cast<size_t>(N);
    for (size_t c = 0; ok && c < point.size(); ++c) ok = IsFiniteNumber(point[c]);
    if (!ok)
      ThrowWrongValue(name + "[" + std::to_string(k) + "]", point, std::string(point_form) + " of finite numbers");
    for (int c = 0; c < N; ++c) points[k](c) = point[static_cast<size_t>(c)].get<double>();
  }
  return points;
}

template std::array<Eigen::Matrix<double, 2, 1>, 4> PointsFromJson<2>(const Json&, const std::string&);
template std::array<Eigen::Matrix<double, 3, 1>, 4> PointsFromJson<3>(const Json&, const std::string&);

}  // namespace yardstick
