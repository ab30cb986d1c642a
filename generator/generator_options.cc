#include "generator/generator_options.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <optional>
#include <regex>

#include "core/error.h"
#include "core/option_error.h"
#include "core/qr_symbol.h"

namespace yardstick {
namespace {

template <typename T>
[[noreturn]] void Bad(const std::string& field, T value, const std::string& why) {
  std::string text;
  if constexpr (std::is_arithmetic_v<T>) {
    text = std::to_string(value);
  } else {
    text = value;
  }
  throw OptionError(field, "= " + text + ": " + why);
}

// A whole number of `text` that fits an int; nullopt otherwise.
std::optional<int> ToInt(const std::string& text) {
  int value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return value;
}

void CheckFraction(const std::string& field, double value) {
  if (!(value >= 0.0 && value <= 1.0)) Bad(field, value, "must lie in [0, 1]");
}

}  // namespace

void GeneratorOptions::Check() const {
  if (image_size < 64 || image_size > 8192) Bad("image_size", image_size, "must lie in [64, 8192] pixels");
  if (codes_min < 1) Bad("codes_min", codes_min, "must be at least 1");
  if (codes_max < codes_min) Bad("codes_max", codes_max, "must be at least the minimum");
  if (codes_max > 30) Bad("codes_max", codes_max, "must be at most 30");
  if (!(min_side_px >= 40.0)) Bad("min_side_px", min_side_px, "must be at least 40 (1.4 px per module)");
  if (!(max_side_fraction > 0.0 && max_side_fraction <= 0.7))
    Bad("max_side_fraction", max_side_fraction, "must lie in (0, 0.7]");
  CheckFraction("max_corner_jitter", max_corner_jitter);
  if (max_corner_jitter > 0.25)
    Bad("max_corner_jitter", max_corner_jitter, "must be at most 0.25 (keeps quads convex)");
  if (!(max_foreshortening >= 0.0 && max_foreshortening <= 0.7))
    Bad("max_foreshortening", max_foreshortening, "must lie in [0, 0.7]");
  CheckFraction("hard_negative_rate", hard_negative_rate);
  CheckFraction("occlusion_rate", occlusion_rate);
  CheckFraction("dirt_rate", dirt_rate);
  if (!(photometric_strength >= 0.0 && photometric_strength <= 2.0))
    Bad("photometric_strength", photometric_strength, "must lie in [0, 2]");

  if (specs.empty()) throw OptionError("specs", "is empty: at least one QR version and level");
  const QrSpec* largest = &specs.front();
  for (const QrSpec& spec : specs) {
    if (spec.version < kQrMinVersion || spec.version > kQrMaxVersion)
      Bad("specs", spec.Name(), "the version must lie in 1-40");
    if (spec.modules() > largest->modules()) largest = &spec;
  }
  const double max_side = max_side_fraction * image_size;
  if (max_side < MinSidePx(*largest)) {
    throw OptionError("specs", "= " + largest->Name() + ": its smallest side (" +
                                   std::to_string(static_cast<int>(MinSidePx(*largest))) +
                                   " px, the smallest version 3 side scaled to its " +
                                   std::to_string(largest->modules()) + " modules) is above the largest code side (" +
                                   std::to_string(static_cast<int>(max_side)) +
                                   " px): make the images larger or the version smaller");
  }
  if (max_side < min_side_px) {
    throw OptionError("image_size", "= " + std::to_string(image_size) + " is too small: the largest code side (" +
                                        std::to_string(static_cast<int>(max_side)) + " px) is below the smallest (" +
                                        std::to_string(static_cast<int>(min_side_px)) + " px)");
  }
  // Each code with its quiet zone occupies at least this square; random placement of convex
  // quads needs roughly twice the bare area, so refuse layouts that cannot be drawn (with the
  // largest version's codes, which any image may draw throughout).
  const double footprint = MinSidePx(*largest) * (largest->modules() + 2 * kQuietZoneModules) / largest->modules() *
                           (1.0 + 2.0 * max_corner_jitter);
  if (codes_max * footprint * footprint > 0.45 * image_size * image_size) {
    throw OptionError("image_size", "= " + std::to_string(image_size) + " is too small for " +
                                        std::to_string(codes_max) + " codes of at least " +
                                        std::to_string(static_cast<int>(MinSidePx(*largest))) +
                                        " px each (with quiet zones): make the images larger or the codes fewer");
  }
}

void DatasetOptions::Check() const {
  generator.Check();
  if (out.empty()) throw OptionError("out", "is required");
  int total = 0;
  for (size_t i = 0; i < split_counts.size(); ++i) {
    if (split_counts[i] < 0)
      Bad(std::string("split_counts[") + kSplitNames[i] + "]", split_counts[i], "must not be negative");
    total += split_counts[i];
  }
  if (total <= 0) Bad("split_counts (total)", total, "must be at least 1 image");
  if (jobs < 0) Bad("jobs", jobs, "must be 0 (all cores) or more");
}

std::pair<int, int> ParseCodesPerImage(const std::string& flag, const std::string& text) {
  static const std::regex kRange(R"(^\s*(\d+)\s*(?:-\s*(\d+))?\s*$)");
  std::smatch m;
  std::optional<int> lo, hi;
  if (std::regex_match(text, m, kRange)) {
    lo = ToInt(m[1]);
    hi = m[2].matched ? ToInt(m[2]) : lo;
  }
  if (!lo || !hi) throw InputError(flag + " = '" + text + "': expected N or MIN-MAX, e.g. 2-5");
  return {*lo, *hi};
}

std::array<int, 3> ParseSplitCounts(const std::string& flag, const std::string& text) {
  static const std::regex kSplit(R"(^\s*(-?\d+)\s*,\s*(-?\d+)\s*,\s*(-?\d+)\s*$)");
  std::smatch m;
  std::array<std::optional<int>, 3> counts;
  if (std::regex_match(text, m, kSplit)) counts = {ToInt(m[1]), ToInt(m[2]), ToInt(m[3])};
  if (!counts[0] || !counts[1] || !counts[2]) {
    throw InputError(flag + " = '" + text + "': expected TRAIN,VAL,TEST image counts, e.g. 4000,1000,1000");
  }
  return {*counts[0], *counts[1], *counts[2]};
}

std::vector<QrSpec> ParseQrSpecs(const std::string& versions_flag, const std::string& versions,
                                 const std::string& levels_flag, const std::string& levels) {
  static const std::regex kVersionItem(R"(^\s*(\d+)\s*(?:-\s*(\d+))?\s*$)");
  const auto split = [](const std::string& text) {
    std::vector<std::string> items(1);
    for (char c : text) {
      if (c == ',') {
        items.emplace_back();
      } else {
        items.back().push_back(c);
      }
    }
    return items;
  };
  std::vector<int> version_list;
  for (const std::string& item : split(versions)) {
    std::smatch m;
    std::optional<int> lo, hi;
    if (std::regex_match(item, m, kVersionItem)) {
      lo = ToInt(m[1]);
      hi = m[2].matched ? ToInt(m[2]) : lo;
    }
    if (!lo || !hi || *lo < kQrMinVersion || *hi > kQrMaxVersion || *lo > *hi) {
      throw InputError(versions_flag + " = '" + versions + "': expected versions 1-40 as N, A-B or a list, e.g. 2,4,6");
    }
    for (int v = *lo; v <= *hi; ++v) {
      if (std::find(version_list.begin(), version_list.end(), v) == version_list.end()) version_list.push_back(v);
    }
  }
  std::vector<QrEcLevel> level_list;
  for (std::string item : split(levels)) {
    item.erase(0, item.find_first_not_of(' '));
    item.erase(item.find_last_not_of(' ') + 1);
    const std::optional<QrEcLevel> level = ParseQrEcLevel(item);
    if (!level) throw InputError(levels_flag + " = '" + levels + "': expected levels among L, M, Q, H, e.g. L,M,Q,H");
    if (std::find(level_list.begin(), level_list.end(), *level) == level_list.end()) level_list.push_back(*level);
  }
  std::vector<QrSpec> specs;
  for (int version : version_list) {
    for (QrEcLevel level : level_list) specs.push_back(QrSpec{version, level});
  }
  return specs;
}

std::array<int, 3> SplitCountsFor(int total) {
  const int train = static_cast<int>(std::lround(total * 4.0 / 6.0));
  const int val = static_cast<int>(std::lround(total * 1.0 / 6.0));
  return {train, val, total - train - val};
}

}  // namespace yardstick
