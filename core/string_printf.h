#pragma once

#include <cstdio>
#include <string>

namespace yardstick {

// printf into a string of whatever length it needs (COLMAP's StringPrintf): for text tables,
// whose cells (a sweep's parameters, a payload) have no useful upper bound.
template <typename... Args>
std::string StringPrintf(const char* format, Args... args) {
  const int size = std::snprintf(nullptr, 0, format, args...);
  if (size <= 0) return {};
  std::string text(static_cast<size_t>(size), '\0');
  std::snprintf(text.data(), text.size() + 1, format, args...);
  return text;
}

}  // namespace yardstick
