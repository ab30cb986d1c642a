#include "core/statistics.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace yardstick {

double Quantile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return 0.0;
  // A q outside [0, 1] reads the nearer end rather than past the array.
  const double at = std::clamp(q, 0.0, 1.0) * (sorted.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(at));
  const size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (sorted[hi] - sorted[lo]) * (at - lo);
}

}  // namespace yardstick
