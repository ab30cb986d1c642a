#pragma once

// Checked access to the fields of the bench's JSON files, for their readers. `prefix` is what
// comes before the field's name in a message: the file and the place in it, ending in ": " or
// "." ("'run/markers.json': markers[3]."). Every failure is an InputError naming the field and
// the value found, so the file can be fixed from the message alone:
//   'run/markers.json': markers[3].side = "big": expected a finite number

#include <array>
#include <cstdint>
#include <string>

#include <Eigen/Core>

#include "core/json_io.h"

namespace yardstick {

// `object[key]`; throws when `object` is not an object or has no `key`.
const Json& RequireField(const Json& object, const char* key, const std::string& prefix);

std::string StringField(const Json& object, const char* key, const std::string& prefix);
bool BoolField(const Json& object, const char* key, const std::string& prefix);
int64_t IntegerField(const Json& object, const char* key, const std::string& prefix);
// A finite number; an integer in the file reads as its double.
double NumberField(const Json& object, const char* key, const std::string& prefix);

// `value`, named `name` in messages, as four points of N finite coordinates ([[x, y], ...] or
// [[x, y, z], ...]).
template <int N>
std::array<Eigen::Matrix<double, N, 1>, 4> PointsFromJson(const Json& value, const std::string& name);
template <int N>
std::array<Eigen::Matrix<double, N, 1>, 4> PointsField(const Json& object, const char* key, const std::string& prefix) {
  return PointsFromJson<N>(RequireField(object, key, prefix), prefix + key);
}

// The value as a message quotes it: its JSON text, shortened past 60 characters.
std::string QuoteJson(const Json& value);
// InputError "NAME = VALUE: expected EXPECTED".
[[noreturn]] void ThrowWrongValue(const std::string& name, const Json& value, const std::string& expected);

}  // namespace yardstick
