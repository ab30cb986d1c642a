#pragma once

// The function patterns ISO/IEC 18004 fixes for a QR symbol of each version: where its
// alignment patterns are and which modules every symbol of that size has dark or light. The
// pattern-point locator (pattern_points.h) builds its sites and reads module colours on it.

#include <array>
#include <cstdint>
#include <vector>

namespace yardstick {

enum class ModuleColour : int8_t { kUnknown = -1, kLight = 0, kDark = 1 };

// Centres (row and column coordinates) of a version's alignment patterns (Annex E): 6, then
// evenly spaced up to n - 7; version 1 has none. Version 3: {6, 22}; version 7: {6, 22, 38}.
std::vector<int> AlignmentCoordinates(int version);

// The function patterns of an n-module symbol: its alignment pattern centres, those not under a
// finder (version 3: the one at (22, 22)).
struct SymbolLayout {
  explicit SymbolLayout(int modules);
  int n;
  std::vector<std::array<int, 2>> alignments;  // (column, row) of each centre
};

// Colour of module (c, r) that the standard fixes for every symbol of this size (finders with
// their separators, timing, alignment, the dark module; light in the quiet zone), or kUnknown
// (data, format and version information).
ModuleColour FunctionColour(const SymbolLayout& layout, int c, int r);

}  // namespace yardstick
