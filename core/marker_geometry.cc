#include "core/marker_geometry.h"

#include "core/qr_symbol.h"

namespace yardstick {
namespace {
constexpr double kHalf = kQrModules / 2.0;  // 14.5 modules from the centre to an edge
}

Eigen::Vector3d SheetToMarker(double side_m, double u, double v) {
  const double s = side_m / kQrModules;
  return {(u - kHalf) * s, (kHalf - v) * s, 0.0};
}

Eigen::Vector3d ModuleCentreInMarker(double side_m, double col, double row) {
  return SheetToMarker(side_m, col + 0.5, row + 0.5);
}

std::array<Eigen::Vector2d, 4> QuadCornersInSheet() {
  const double n = kQrModules;
  return {Eigen::Vector2d(0, 0), Eigen::Vector2d(n, 0), Eigen::Vector2d(n, n), Eigen::Vector2d(0, n)};
}

std::array<Eigen::Vector2d, 4> DataZoneInSheet() {
  return {Eigen::Vector2d(3.5, 3.5), Eigen::Vector2d(25.5, 3.5), Eigen::Vector2d(3.5, 25.5),
          Eigen::Vector2d(22.5, 22.5)};
}

std::array<Eigen::Vector3d, 4> QuadCornersInMarker(double side_m) {
  std::array<Eigen::Vector3d, 4> out;
  const auto sheet = QuadCornersInSheet();
  for (int i = 0; i < 4; ++i) out[i] = SheetToMarker(side_m, sheet[i].x(), sheet[i].y());
  return out;
}

std::array<Eigen::Vector3d, 4> DataZoneInMarker(double side_m) {
  std::array<Eigen::Vector3d, 4> out;
  const auto sheet = DataZoneInSheet();
  for (int i = 0; i < 4; ++i) out[i] = SheetToMarker(side_m, sheet[i].x(), sheet[i].y());
  return out;
}

}  // namespace yardstick
