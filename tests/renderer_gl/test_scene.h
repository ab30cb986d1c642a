#pragma once

#include <string>

#include <Eigen/Core>

#include "renderer/scene.h"

namespace yardstick::testing {

// T_world_camera of an OpenCV-axes camera at `eye` looking at `target`, world z up
// (core/geometry.h's LookAtPose).
Pose LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target);

// A small scene: deliberately non-square pixels and an off-centre principal point, so a
// half-pixel or axis mistake in the projection shows; one ground code (mask id 7) at the origin.
Scene OneMarkerScene();

}  // namespace yardstick::testing
