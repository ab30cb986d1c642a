#pragma once

#include <vector>

#include <Eigen/Core>
#include "renderer/gl/gl_api.h"

namespace yardstick {

// World -> shadow-map coordinates ([0,1]^2 texture position, [0,1] depth along the sun) of an
// orthographic sun view fitted around `caster_points` and their shadows on the ground z = 0.
// The scene is static and the sun fixed, so the map is drawn once per renderer, not per frame.
Eigen::Matrix4d FitSunShadowMatrix(const std::vector<Eigen::Vector3d>& caster_points,
                                   const Eigen::Vector3d& sun_direction_world);

// A depth texture with comparison sampling (sampler2DShadow, 2x2 PCF by GL_LINEAR) and the
// framebuffer that draws into it.
struct ShadowMapTarget {
  GLuint texture = 0;
  GLuint framebuffer = 0;
  int size = 0;
};
ShadowMapTarget CreateShadowMapTarget(int size);
void DestroyShadowMapTarget(ShadowMapTarget* target);

}  // namespace yardstick
