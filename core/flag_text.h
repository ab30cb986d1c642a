#pragma once

// Checks of a command-line value's text as typed, before it is converted (CLI11 validators):
// conversion alone wraps a seed of -1 to 2^64-1, saturates 1e23 and lets nan through as a rate.

#include <string>

namespace yardstick {

// "" when `text` is a seed: a decimal whole number from 0 to 2^64-1; else why not.
std::string CheckSeedText(const std::string& text);

// "" when `text` is a finite number above 0 (a frame rate); else why not.
std::string CheckPositiveFiniteText(const std::string& text);

}  // namespace yardstick
