#include "renderer/gl/marker_texture.h"

#include "core/marker_geometry.h"
#include "core/qr_raster.h"
#include "core/qr_symbol.h"

namespace yardstick {

cv::Mat MarkerSheetImage(const std::string& payload) {
  return RasterizeQrSymbol(EncodeQrSymbol(payload), kMarkerTexelsPerModule, kQuietZoneModules);
}

std::vector<float> MarkerSheetVertices(double side_m) {
  const double q = kQuietZoneModules;
  const double n = kQrModules + 2 * kQuietZoneModules;
  // Sheet corners in modules from the symbol's top-left: top-left, bottom-left, bottom-right,
  // top-right, i.e. counter-clockwise seen from +z (the sheet's up is marker +y).
  const double sheet[4][2] = {{-q, -q}, {-q, kQrModules + q}, {kQrModules + q, kQrModules + q}, {kQrModules + q, -q}};
  std::vector<float> vertices;
  for (const auto& uv : sheet) {
    const Eigen::Vector3d p = SheetToMarker(side_m, uv[0], uv[1]);
    vertices.insert(vertices.end(),
                    {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()), 0.0f, 0.0f, 1.0f,
                     static_cast<float>((uv[0] + q) / n), static_cast<float>((uv[1] + q) / n)});
  }
  return vertices;
}

}  // namespace yardstick
