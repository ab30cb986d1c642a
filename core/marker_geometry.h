#pragma once

#include <array>

#include <Eigen/Core>

#include "core/qr_symbol.h"

namespace yardstick {

// Marker-frame geometry of an n-module symbol (n = 17 + 4 version; the paper's version 3 has
// 29, the default; docs/design/contract.md §3). The marker frame has its origin at the
// symbol's centre, x towards the top-right finder, y up the sheet, z out of the face.
// `side_m` is the symbol side without the quiet zone, whatever the version.

// Module (col, row), 0-based from the top-left, may be fractional: its centre is at
// ((col + 0.5 - n/2) s, (n/2 - row - 0.5) s, 0) with s = side / n (for version 3,
// ((col - 14) s, (14 - row) s, 0)).
Eigen::Vector3d ModuleCentreInMarker(double side_m, double col, double row, int modules = kQrModules);

// Sheet coordinates (u right, v down, in modules from the symbol's top-left corner; module
// (c, r) spans [c, c+1] x [r, r+1]) to the marker frame.
Eigen::Vector3d SheetToMarker(double side_m, double u, double v, int modules = kQrModules);

// Outer symbol corners, quiet zone excluded: top-left, top-right, bottom-right, bottom-left.
std::array<Eigen::Vector3d, 4> QuadCornersInMarker(double side_m, int modules = kQrModules);

// The data zone, in this (non-cyclic) order: the centres of the top-left, top-right and
// bottom-left finders and of the bottom-right alignment pattern (version 3: modules (3,3),
// (25,3), (3,25), (22,22)). Version 1 has no alignment pattern: its fourth point is the
// symbol's bottom-right corner.
std::array<Eigen::Vector3d, 4> DataZoneInMarker(double side_m, int modules = kQrModules);

// The same points in sheet coordinates (modules).
std::array<Eigen::Vector2d, 4> QuadCornersInSheet(int modules = kQrModules);
std::array<Eigen::Vector2d, 4> DataZoneInSheet(int modules = kQrModules);

// Modules per side of a QR symbol of `version` (1-40).
constexpr int QrModulesOfVersion(int version) { return 17 + 4 * version; }

}  // namespace yardstick
