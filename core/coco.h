#pragma once

// annotations.json of a generated split (docs/design/generator.md, docs/design/contract.md §4): COCO
// instance segmentation with one category `qr_code`, its writer and its reader together.

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core/types.hpp>

#include "core/json_io.h"
#include "core/qr_symbol.h"

namespace yardstick {

// One code in one image.
struct CocoCode {
  std::string payload;
  QrSpec spec;                         // version and level it was printed at
  std::array<cv::Point2d, 4> corners;  // symbol corners TL, TR, BR, BL (quiet zone excluded), image pixels
  bool occluded = false;               // an occluder covers part of it (and is cut from the mask)
};

struct CocoImage {
  std::string file_name;  // relative to the split's images/ folder
  int width = 0;
  int height = 0;
  std::vector<CocoCode> codes;
};

// Per instance: `segmentation` is the symbol polygon (quiet zone excluded), `bbox` and `area`
// derive from it, `iscrowd` 0, plus `payload`, `version`, `ec_level`, `corners` (TL, TR, BR,
// BL) and `occluded` when true. Image and annotation ids count from 1 in list order.
Json MakeCocoAnnotations(const std::vector<CocoImage>& images, const std::string& description);

// The images in file order, each with its annotations in file order (the derived fields are
// not read back). Throws InputError naming `file`, the entry, the field and the value.
std::vector<CocoImage> CocoImagesFromJson(const Json& coco, const std::string& file);
std::vector<CocoImage> ReadCocoAnnotations(const std::filesystem::path& path);

}  // namespace yardstick
