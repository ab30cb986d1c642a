#include "detector/symbol_layout.h"

#include <algorithm>
#include <cstdlib>

namespace yardstick {

std::vector<int> AlignmentCoordinates(int version) {
  if (version < 2) return {};
  const int n = 17 + 4 * version, count = version / 7 + 2;
  const int step = version == 32 ? 26 : (version * 4 + count * 2 + 1) / (count * 2 - 2) * 2;
  std::vector<int> out(count);
  out[0] = 6;
  for (int i = count - 1, at = n - 7; i >= 1; --i, at -= step) out[i] = at;
  return out;
}

SymbolLayout::SymbolLayout(int modules) : n(modules) {
  const std::vector<int> at = AlignmentCoordinates((modules - 17) / 4);
  for (const int r : at) {
    for (const int c : at) {
      const bool under_finder = (c == 6 && r == 6) || (c == 6 && r == at.back()) || (c == at.back() && r == 6);
      if (!under_finder) alignments.push_back({c, r});
    }
  }
}

ModuleColour FunctionColour(const SymbolLayout& layout, int c, int r) {
  using enum ModuleColour;
  const int n = layout.n;
  if (c < 0 || r < 0 || c >= n || r >= n) return kLight;
  const auto finder = [](int dc, int dr) {
    if (dc < 0 || dr < 0 || dc > 6 || dr > 6) return kLight;  // separator
    return std::max(std::abs(dc - 3), std::abs(dr - 3)) == 2 ? kLight : kDark;
  };
  if (c <= 7 && r <= 7) return finder(c, r);
  if (c >= n - 8 && r <= 7) return finder(c - (n - 7), r);
  if (c <= 7 && r >= n - 8) return finder(c, r - (n - 7));
  for (const auto& [ac, ar] : layout.alignments) {
    if (std::abs(c - ac) <= 2 && std::abs(r - ar) <= 2) {
      return std::max(std::abs(c - ac), std::abs(r - ar)) == 1 ? kLight : kDark;
    }
  }
  if (r == 6 && c >= 8 && c <= n - 9) return c % 2 == 0 ? kDark : kLight;
  if (c == 6 && r >= 8 && r <= n - 9) return r % 2 == 0 ? kDark : kLight;
  if (c == 8 && r == n - 8) return kDark;  // the dark module at (8, 4V + 9)
  return kUnknown;
}

}  // namespace yardstick
