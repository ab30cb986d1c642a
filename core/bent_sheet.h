#pragma once

// A code sheet that is not flat: the printed sheet (symbol + quiet zone, docs/design/contract.md
// §3) bent on a cylinder whose axis is parallel to the marker's y axis (up the sheet) and
// passes through the sheet's centre line, above the face (+z), so both side edges lift
// towards the printed face, as a curled label or a bowed cardboard face does. Bending is
// isometric: a point's distance along the sheet from the centre line (its flat marker x)
// becomes arc length, so the printed modules keep their size on the sheet. The centre line
// (x = 0) stays on the marker frame's y axis, so the marker origin, the sheet's centre, is
// where the code truly is. `bend_deg` is the angle the sheet's normal turns through from its
// left to its right edge (0 = flat; the bent sheet spans bend_deg of its cylinder).
// Header-only pure functions: the ground truth (renderer/) and the GL mesh (renderer/gl/)
// both use them, and a flat sheet (bend_deg == 0) returns its input unchanged.

#include <cmath>
#include <numbers>

#include <Eigen/Core>

#include "core/qr_symbol.h"

namespace yardstick {

// Width of the printed sheet (symbol + both quiet zones) of a `modules`-module code with symbol
// side `side_m`.
inline double SheetWidthM(double side_m, int modules = kQrModules) {
  return side_m * static_cast<double>(modules + 2 * kQuietZoneModules) / static_cast<double>(modules);
}

// Radius of the cylinder a sheet of `side_m` bent through `bend_deg` lies on (infinite when flat).
inline double BendRadiusM(double side_m, double bend_deg, int modules = kQrModules) {
  return SheetWidthM(side_m, modules) / (bend_deg * std::numbers::pi / 180.0);
}

// The point of the flat marker frame `p_flat` (x, y on the sheet, z along its normal) on the
// bent sheet: x is arc length along the cylinder, z is measured along the bent normal.
inline Eigen::Vector3d BendMarkerPoint(const Eigen::Vector3d& p_flat, double side_m, double bend_deg,
                                       int modules = kQrModules) {
  if (bend_deg == 0.0) return p_flat;
  const double r = BendRadiusM(side_m, bend_deg, modules);
  const double phi = p_flat.x() / r;
  const double half_sin = std::sin(0.5 * phi);
  // r (1 - cos phi) = 2 r sin^2(phi / 2): no cancellation for large radii.
  const Eigen::Vector3d on_sheet(r * std::sin(phi), p_flat.y(), 2.0 * r * half_sin * half_sin);
  const Eigen::Vector3d normal(-std::sin(phi), 0.0, std::cos(phi));
  return on_sheet + p_flat.z() * normal;
}

// The bent sheet's unit normal (towards the printed face) at flat marker x = `x_flat_m`.
inline Eigen::Vector3d BentMarkerNormal(double x_flat_m, double side_m, double bend_deg, int modules = kQrModules) {
  if (bend_deg == 0.0) return Eigen::Vector3d::UnitZ();
  const double phi = x_flat_m / BendRadiusM(side_m, bend_deg, modules);
  return {-std::sin(phi), 0.0, std::cos(phi)};
}

}  // namespace yardstick
