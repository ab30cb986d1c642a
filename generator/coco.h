#pragma once

#include <string>
#include <vector>

#include "core/json_io.h"
#include "generator/training_sample.h"

namespace yardstick {

struct CocoImage {
  std::string file_name;  // relative to the split's images/ folder
  int width = 0;
  int height = 0;
  std::vector<CodeAnnotation> codes;
};

// COCO instance segmentation with one category `qr_code`. Per instance: `segmentation` is the
// symbol polygon (quiet zone excluded), `bbox` and `area` derive from it, `iscrowd` 0, plus
// `payload`, `version`, `ec_level` and `corners` (TL, TR, BR, BL). Ids start at 1.
Json MakeCocoAnnotations(const std::vector<CocoImage>& images, const std::string& description);

}  // namespace yardstick
