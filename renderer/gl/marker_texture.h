#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace yardstick {

// Texels per QR module in marker textures. Module edges then fall on texel boundaries, which
// the marker shader's edge-preserving magnification relies on.
inline constexpr int kMarkerTexelsPerModule = 8;

// The printed sheet (symbol + 4-module white quiet zone), 8UC1, 0 dark, 255 light, top row
// first. Throws InputError when the payload does not fit version 3-H.
cv::Mat MarkerSheetImage(const std::string& payload);

// Two triangles covering the sheet in the marker frame (docs/design/contract.md §3), counter-clockwise seen
// from the printed face (+z), interleaved as MeshPart vertices (position, normal +z, texture
// coordinates with v = 0 at the sheet's top edge).
std::vector<float> MarkerSheetVertices(double side_m);
inline constexpr unsigned kMarkerSheetIndices[6] = {0, 1, 2, 0, 2, 3};

}  // namespace yardstick
