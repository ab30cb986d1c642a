#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/qr_symbol.h"

namespace yardstick {

// Texels per QR module in marker textures. Module edges then fall on texel boundaries, which
// the marker shader's edge-preserving magnification relies on.
inline constexpr int kMarkerTexelsPerModule = 8;

// The printed sheet (symbol + 4-module white quiet zone), 8UC1, 0 dark, 255 light, top row
// first. Throws InputError when the payload does not fit `spec`.
cv::Mat MarkerSheetImage(const std::string& payload, const QrSpec& spec = {});

// Two triangles covering the sheet in the marker frame (docs/design/contract.md §3), counter-clockwise seen
// from the printed face (+z), interleaved as MeshPart vertices (position, normal +z, texture
// coordinates with v = 0 at the sheet's top edge), for a `modules`-module symbol.
std::vector<float> MarkerSheetVertices(double side_m, int modules = kQrModules);
inline constexpr unsigned kMarkerSheetIndices[6] = {0, 1, 2, 0, 2, 3};

// The sheet bent through `bend_deg` (core/bent_sheet.h): a strip of two triangles per half
// module across the sheet, so every column of vertices lies on the cylinder and the ground
// truth's keypoints (symbol corners, finder and alignment centres, all on half-module lines)
// are vertices' columns, exactly on the drawn surface; between columns a chord is within
// r (1 - cos(bend / 148)) of the arc (5 um for a 0.2 m code bent 45 degrees). Normals are
// the cylinder's, so the laminate's highlight runs across the sheet as on a real curl.
// Same vertex layout, orientation and texture coordinates as MarkerSheetVertices.
struct SheetMesh {
  std::vector<float> vertices;
  std::vector<uint32_t> indices;
};
inline constexpr int kBentSheetStripsPerModule = 2;
SheetMesh BentMarkerSheetMesh(double side_m, double bend_deg, int modules = kQrModules);

}  // namespace yardstick
