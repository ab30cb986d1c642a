#pragma once

#include "core/camera.h"

namespace yardstick {

// The pinhole camera a renderer draws before lens distortion is applied: the same focal lengths,
// no distortion, and an image enlarged by whole pixels (principal point shifted by the left and
// top margins) so that it holds the undistorted source of every pixel of `camera`. Barrel
// distortion pulls the image corners from outside the camera's own pinhole frame; without this
// margin they could only repeat the border. Equal in size to `camera` when it has no distortion.
CameraModel IdealCanvas(const CameraModel& camera);

}  // namespace yardstick
