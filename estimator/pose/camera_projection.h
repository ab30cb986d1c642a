#pragma once

// CameraModel::Project written once for any scalar type (double or ceres::Jet), for the Ceres
// cost functions. Internal to the estimator's .cc files.

#include "core/camera.h"

namespace yardstick::internal {

template <typename T>
void ProjectPoint(const CameraModel& camera, const T* p, T* pixel) {
  const auto& [k1, k2, p1, p2, k3] = camera.distortion;
  const T x = p[0] / p[2], y = p[1] / p[2];
  const T r2 = x * x + y * y;
  const T radial = T(1.0) + r2 * (T(k1) + r2 * (T(k2) + r2 * T(k3)));
  const T xd = x * radial + T(2.0 * p1) * x * y + T(p2) * (r2 + T(2.0) * x * x);
  const T yd = y * radial + T(p1) * (r2 + T(2.0) * y * y) + T(2.0 * p2) * x * y;
  pixel[0] = T(camera.fx) * xd + T(camera.cx);
  pixel[1] = T(camera.fy) * yd + T(camera.cy);
}

}  // namespace yardstick::internal
