#include "renderer/gl/marker_texture.h"

#include "core/bent_sheet.h"
#include "core/marker_geometry.h"
#include "core/qr_raster.h"
#include "core/qr_symbol.h"

namespace yardstick {

cv::Mat MarkerSheetImage(const std::string& payload, const QrSpec& spec) {
  return RasterizeQrSymbol(EncodeQrSymbol(payload, spec), kMarkerTexelsPerModule, kQuietZoneModules);
}

std::vector<float> MarkerSheetVertices(double side_m, int modules) {
  const double q = kQuietZoneModules;
  const double n = modules + 2 * kQuietZoneModules;
  // Sheet corners in modules from the symbol's top-left: top-left, bottom-left, bottom-right,
  // top-right, i.e. counter-clockwise seen from +z (the sheet's up is marker +y).
  const double sheet[4][2] = {{-q, -q}, {-q, modules + q}, {modules + q, modules + q}, {modules + q, -q}};
  std::vector<float> vertices;
  for (const auto& uv : sheet) {
    const Eigen::Vector3d p = SheetToMarker(side_m, uv[0], uv[1], modules);
    vertices.insert(vertices.end(),
                    {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()), 0.0f, 0.0f, 1.0f,
                     static_cast<float>((uv[0] + q) / n), static_cast<float>((uv[1] + q) / n)});
  }
  return vertices;
}

SheetMesh BentMarkerSheetMesh(double side_m, double bend_deg, int modules) {
  const double q = kQuietZoneModules;
  const double n = modules + 2 * kQuietZoneModules;
  const int strips = kBentSheetStripsPerModule * (modules + 2 * kQuietZoneModules);
  SheetMesh mesh;
  for (int k = 0; k <= strips; ++k) {
    const double u = -q + static_cast<double>(k) / kBentSheetStripsPerModule;
    // Top then bottom vertex of column k.
    for (const double v : {-q, modules + q}) {
      const Eigen::Vector3d flat = SheetToMarker(side_m, u, v, modules);
      const Eigen::Vector3d p = BendMarkerPoint(flat, side_m, bend_deg, modules);
      const Eigen::Vector3d normal = BentMarkerNormal(flat.x(), side_m, bend_deg, modules);
      mesh.vertices.insert(mesh.vertices.end(), {static_cast<float>(p.x()), static_cast<float>(p.y()),
                                                 static_cast<float>(p.z()), static_cast<float>(normal.x()),
                                                 static_cast<float>(normal.y()), static_cast<float>(normal.z()),
                                                 static_cast<float>((u + q) / n), static_cast<float>((v + q) / n)});
    }
  }
  for (int k = 0; k < strips; ++k) {
    // Top-left, bottom-left, bottom-right, top-right of strip k, wound as kMarkerSheetIndices.
    const uint32_t tl = 2 * k, bl = 2 * k + 1, br = 2 * k + 3, tr = 2 * k + 2;
    mesh.indices.insert(mesh.indices.end(), {tl, bl, br, tl, br, tr});
  }
  return mesh;
}

}  // namespace yardstick
