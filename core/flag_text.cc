#include "core/flag_text.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace yardstick {

std::string CheckSeedText(const std::string& text) {
  const std::string why = "'" + text + "' is not a seed (a whole number from 0 to 18446744073709551615)";
  if (text.empty() || text.size() > 20) return why;
  for (char c : text) {
    if (c < '0' || c > '9') return why;
  }
  errno = 0;
  std::strtoull(text.c_str(), nullptr, 10);
  return errno == ERANGE ? why : "";
}

std::string CheckPositiveFiniteText(const std::string& text) {
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(value) || !(value > 0.0))
    return "'" + text + "' must be a finite number above 0";
  return "";
}

}  // namespace yardstick
