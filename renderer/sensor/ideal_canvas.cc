#include "renderer/sensor/ideal_canvas.h"

#include <algorithm>
#include <cmath>

namespace yardstick {

CameraModel IdealCanvas(const CameraModel& camera) {
  CameraModel canvas = camera;
  canvas.distortion = {0, 0, 0, 0, 0};
  if (!camera.HasDistortion()) return canvas;
  double lo_x = 0, lo_y = 0, hi_x = camera.width - 1, hi_y = camera.height - 1;
  const auto visit = [&](int u, int v) {
    const Eigen::Vector2d n =
        camera.Undistort(Eigen::Vector2d((u - camera.cx) / camera.fx, (v - camera.cy) / camera.fy));
    const double x = camera.fx * n.x() + camera.cx, y = camera.fy * n.y() + camera.cy;
    if (!std::isfinite(x) || !std::isfinite(y)) return;
    lo_x = std::min(lo_x, x), hi_x = std::max(hi_x, x);
    lo_y = std::min(lo_y, y), hi_y = std::max(hi_y, y);
  };
  // The whole border (where the extremes lie for any sensible lens) and a coarse interior grid.
  for (int u = 0; u < camera.width; ++u) visit(u, 0), visit(u, camera.height - 1);
  for (int v = 0; v < camera.height; ++v) visit(0, v), visit(camera.width - 1, v);
  for (int v = 0; v < camera.height; v += 16)
    for (int u = 0; u < camera.width; u += 16) visit(u, v);
  // One pixel more for bilinear sampling; at most half the size again per side, so a lens
  // model that folds over (undistortion diverging) cannot ask for an absurd canvas.
  const auto margin = [](double beyond, int size) {
    return std::min(static_cast<int>(std::ceil(std::max(0.0, beyond))) + 1, size / 2);
  };
  const int left = margin(-lo_x, camera.width), right = margin(hi_x - (camera.width - 1), camera.width);
  const int top = margin(-lo_y, camera.height), bottom = margin(hi_y - (camera.height - 1), camera.height);
  canvas.width = camera.width + left + right;
  canvas.height = camera.height + top + bottom;
  canvas.cx = camera.cx + left;
  canvas.cy = camera.cy + top;
  return canvas;
}

}  // namespace yardstick
