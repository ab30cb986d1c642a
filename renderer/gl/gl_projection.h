#pragma once

#include <Eigen/Core>

#include "core/camera.h"

namespace yardstick {

// The one place where OpenCV's pixel convention meets OpenGL's window coordinates.
//
// OpenCV: pixel (u, v) has its centre at integers, rows run downwards.
// OpenGL: window pixel (i, j) has its centre at (i + 0.5, j + 0.5), and glReadPixels returns
// row j = 0 first. The matrix maps a camera-frame point (OpenCV axes, metres) to clip space so
// that its window position is (u + 0.5, v + 0.5) with (u, v) = CameraModel::Project without
// distortion: window row j then holds image row v = j, and the read-back buffer is already
// top-down. The y mirror this implies flips triangle winding, so callers set glFrontFace(GL_CW)
// to keep "counter-clockwise seen from outside" as the front face.
//
// Depth is reversed Z with an infinite far plane (use with glClipControl(GL_LOWER_LEFT,
// GL_ZERO_TO_ONE), a float depth buffer, depth test GL_GREATER, clear to 0): window depth
// = near_m / z, which keeps float precision nearly constant in relative terms at any range.
Eigen::Matrix4d GlProjectionFromCamera(const CameraModel& camera, double near_m);

// Window coordinates of a camera-frame point under that matrix (for tests and checks).
Eigen::Vector3d GlWindowFromCamera(const Eigen::Matrix4d& projection, const CameraModel& camera,
                                   const Eigen::Vector3d& point_camera);

}  // namespace yardstick
