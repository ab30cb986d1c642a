#pragma once

#include <array>

#include <Eigen/Core>

namespace yardstick {

// Marker-frame geometry of a 29-module symbol (docs/design/contract.md §3). The marker frame has its origin
// at the symbol's centre, x towards the top-right finder, y up the sheet, z out of the face.
// `side_m` is the symbol side without the quiet zone.

// Module (col, row), 0-based from the top-left, may be fractional: its centre is at
// ((col - 14) s, (14 - row) s, 0) with s = side / 29.
Eigen::Vector3d ModuleCentreInMarker(double side_m, double col, double row);

// Sheet coordinates (u right, v down, in modules from the symbol's top-left corner; module
// (c, r) spans [c, c+1] x [r, r+1]) to the marker frame.
Eigen::Vector3d SheetToMarker(double side_m, double u, double v);

// Outer symbol corners, quiet zone excluded: top-left, top-right, bottom-right, bottom-left.
std::array<Eigen::Vector3d, 4> QuadCornersInMarker(double side_m);

// Centres of the top-left (3,3), top-right (25,3), bottom-left (3,25) finders and the
// alignment pattern (22,22), in that (non-cyclic) order.
std::array<Eigen::Vector3d, 4> DataZoneInMarker(double side_m);

// The same points in sheet coordinates (modules).
std::array<Eigen::Vector2d, 4> QuadCornersInSheet();
std::array<Eigen::Vector2d, 4> DataZoneInSheet();

}  // namespace yardstick
