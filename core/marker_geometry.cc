#include "core/marker_geometry.h"

namespace yardstick {

Eigen::Vector3d SheetToMarker(double side_m, double u, double v, int modules) {
  const double half = modules / 2.0;  // from the centre to an edge, in modules
  const double s = side_m / modules;
  return {(u - half) * s, (half - v) * s, 0.0};
}

Eigen::Vector3d ModuleCentreInMarker(double side_m, double col, double row, int modules) {
  return SheetToMarker(side_m, col + 0.5, row + 0.5, modules);
}

std::array<Eigen::Vector2d, 4> QuadCornersInSheet(int modules) {
  const double n = modules;
  return {Eigen::Vector2d(0, 0), Eigen::Vector2d(n, 0), Eigen::Vector2d(n, n), Eigen::Vector2d(0, n)};
}

std::array<Eigen::Vector2d, 4> DataZoneInSheet(int modules) {
  const double n = modules;
  // The bottom-right alignment pattern's centre module is n - 7 (ISO/IEC 18004 Annex E).
  const double fourth = modules == QrModulesOfVersion(1) ? n : n - 6.5;
  return {Eigen::Vector2d(3.5, 3.5), Eigen::Vector2d(n - 3.5, 3.5), Eigen::Vector2d(3.5, n - 3.5),
          Eigen::Vector2d(fourth, fourth)};
}

std::array<Eigen::Vector3d, 4> QuadCornersInMarker(double side_m, int modules) {
  std::array<Eigen::Vector3d, 4> out;
  const auto sheet = QuadCornersInSheet(modules);
  for (int i = 0; i < 4; ++i) out[i] = SheetToMarker(side_m, sheet[i].x(), sheet[i].y(), modules);
  return out;
}

std::array<Eigen::Vector3d, 4> DataZoneInMarker(double side_m, int modules) {
  std::array<Eigen::Vector3d, 4> out;
  const auto sheet = DataZoneInSheet(modules);
  for (int i = 0; i < 4; ++i) out[i] = SheetToMarker(side_m, sheet[i].x(), sheet[i].y(), modules);
  return out;
}

}  // namespace yardstick
