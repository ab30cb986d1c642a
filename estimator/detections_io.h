#pragma once

// The detections file (`estimate --detections-out`, `--from-detections`; docs/design/contract.md §4): JSON
// lines. Line 1 is the header (camera, source, segmenter), then one line per frame with its
// decoded codes in raw image pixels. Doubles are written as the shortest text that reads back
// to the same value, so the back half gives the same estimate.json from the file as from memory.
// Each code's pattern points are `"pattern_points": [[c, r, x, y], ...]` (module coordinates,
// then pixels); a file without the key reads as codes without pattern points.

#include <filesystem>
#include <string>
#include <vector>

#include "core/json_io.h"
#include "estimator/detection.h"

namespace yardstick {

inline constexpr const char* kDetectionsFormat = "yardstick-detections";
inline constexpr int kDetectionsVersion = 1;

// Throw std::invalid_argument on a non-finite number: that is a bug upstream, not bad input.
Json DetectionsHeaderToJson(const DetectionsHeader& header);
Json FrameDetectionsToJson(const FrameDetections& frame);

// Throw InputError naming `where` (file and line) and the field.
DetectionsHeader DetectionsHeaderFromJson(const Json& json, const std::string& where);
FrameDetections FrameDetectionsFromJson(const Json& json, const std::string& where);

// The whole file as text: one compact JSON object per line, each ending in '\n'.
std::string FormatDetections(const DetectionsHeader& header, const std::vector<FrameDetections>& frames);
// Written atomically (temporary sibling, then rename).
void WriteDetectionsFile(const std::filesystem::path& path, const DetectionsHeader& header,
                         const std::vector<FrameDetections>& frames);

struct DetectionsFile {
  DetectionsHeader header;
  std::vector<FrameDetections> frames;  // frame indices strictly increasing
};
// Throws InputError naming the file, line and field of the first malformed entry; an empty
// file, a missing header, or frame indices not strictly increasing are malformed.
DetectionsFile ReadDetectionsFile(const std::filesystem::path& path);

}  // namespace yardstick
