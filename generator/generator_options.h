#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "core/qr_symbol.h"

namespace yardstick {

// How one training image is drawn. Sides are the symbol without its quiet zone.
struct GeneratorOptions {
  // Each code draws its version and level uniformly from these (one draw of the image's random
  // stream per code, only when there are several, so the paper's 3-H alone draws as before).
  std::vector<QrSpec> specs = {QrSpec{}};
  int image_size = 640;
  int codes_min = 2;
  int codes_max = 5;
  // Symbol sides are drawn log-uniformly in [MinSidePx(spec), max_side_fraction * image_size]:
  // 58 px is 2 px per module of a version 3 symbol, about the smallest a segmenter should still
  // find and decode; other versions keep the same module size.
  double min_side_px = 58.0;
  double max_side_fraction = 0.35;
  // Perspective: each corner moves by up to this fraction of the side, after a squeeze along
  // a random axis by a factor in [1 - max_foreshortening, 1].
  double max_corner_jitter = 0.10;
  double max_foreshortening = 0.45;
  // Share of images that carry code-like clutter (text, 1-D barcodes, checkerboards,
  // finder-like squares) that must not be segmented.
  double hard_negative_rate = 0.5;
  // Share of codes that get a partial occluder (removed from the mask) or dirt (kept).
  double occlusion_rate = 0.0;
  double dirt_rate = 0.0;
  // Scales every photometric perturbation; 0 gives clean composites.
  double photometric_strength = 1.0;

  // min_side_px at version 3's module size, scaled to the spec's module count.
  double MinSidePx(const QrSpec& spec) const { return min_side_px * spec.modules() / kQrModules; }

  // Throws InputError naming the first bad field.
  void Check() const;
};

inline constexpr std::array<const char*, 3> kSplitNames = {"train", "val", "test"};

struct DatasetOptions {
  std::filesystem::path out;
  std::array<int, 3> split_counts = {4000, 1000, 1000};  // train, val, test
  uint64_t seed = 0;
  int jobs = 0;                       // 0 = all cores
  std::filesystem::path backgrounds;  // empty = built-in photos
  std::filesystem::path payloads;     // optional text file, one payload per line; empty = random
  bool overwrite = false;
  bool quiet = false;
  GeneratorOptions generator;

  void Check() const;
};

// "2-5" or "3": the codes per image as (min, max). InputError naming `flag` when malformed or
// out of int range.
std::pair<int, int> ParseCodesPerImage(const std::string& flag, const std::string& text);

// "4000,1000,1000": images per split (train, val, test). InputError naming `flag` when
// malformed or out of int range.
std::array<int, 3> ParseSplitCounts(const std::string& flag, const std::string& text);

// "3", "1-10", "2,4,6" (versions) with "H" or "L,M,Q,H" (levels): every version at every level,
// in that order. InputError naming the flag and the value when malformed or outside 1-40 / LMQH.
std::vector<QrSpec> ParseQrSpecs(const std::string& versions_flag, const std::string& versions,
                                 const std::string& levels_flag, const std::string& levels);

// `--count N` split 4:1:1 (rounded; small N may leave a split empty).
std::array<int, 3> SplitCountsFor(int total);

}  // namespace yardstick
