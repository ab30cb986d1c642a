#pragma once

// Where a code's centre is, as a ray of the camera: the symbol centre mapped through a
// homography fitted in undistorted normalised coordinates. The detection's own `centre` is
// mapped through a homography fitted in raw pixels, which lens distortion bends: on
// paper_yard (k1 = -0.05) it sits 0.04 px towards the image centre on average, and
// triangulation turns that into 0.5 mm of depth (docs/design/best-estimator.md).

#include <Eigen/Core>

#include "core/camera.h"
#include "estimator/detection.h"
#include "estimator/pose/pnp.h"

namespace yardstick {

// Homography H with image ~ H * (x, y, 1) from >= 4 plane points to image points, by the
// normalised DLT (least squares beyond 4). Returns false for degenerate input (fewer than 4
// points, collinear points, non-finite values).
bool FitHomography(const std::vector<Eigen::Vector2d>& plane, const std::vector<Eigen::Vector2d>& image,
                   Eigen::Matrix3d* image_from_plane);

// The unit-depth ray (x, y, 1), camera frame, through the symbol centre of `code`: from the data
// zone, or from the data zone and every pattern point with KeypointSet::kPatterns (the quad
// corners are too coarse and never used). Falls back to camera.PixelToRay(code.centre) when the
// fit fails.
Eigen::Vector3d CodeCentreRay(const CameraModel& camera, const CodeDetection& code, KeypointSet keypoints);

}  // namespace yardstick
