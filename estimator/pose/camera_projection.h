#pragma once

// CameraModel::Project for any scalar type (double or ceres::Jet), for the Ceres cost functions;
// the distortion polynomial is CameraModel's own (core/distortion.h). Internal to the
// estimator's .cc files.

#include "core/camera.h"
#include "core/distortion.h"

namespace yardstick::internal {

template <typename T>
void ProjectPoint(const CameraModel& camera, const T* p, T* pixel) {
  const T x = p[0] / p[2], y = p[1] / p[2];
  T xd, yd;
  DistortNormalised(camera.distortion, x, y, &xd, &yd);
  pixel[0] = T(camera.fx) * xd + T(camera.cx);
  pixel[1] = T(camera.fy) * yd + T(camera.cy);
}

}  // namespace yardstick::internal
