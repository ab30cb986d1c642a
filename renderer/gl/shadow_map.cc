#include "renderer/gl/shadow_map.h"

#include "renderer/gl/gl_api.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace yardstick {

Eigen::Matrix4d FitSunShadowMatrix(const std::vector<Eigen::Vector3d>& caster_points,
                                   const Eigen::Vector3d& sun_direction_world) {
  const Eigen::Vector3d forward = sun_direction_world.normalized();
  // Any up vector not parallel to the sun will do: the map is square and axis choice only
  // rotates it.
  const Eigen::Vector3d helper = std::abs(forward.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
  const Eigen::Vector3d right = forward.cross(helper).normalized();
  const Eigen::Vector3d up = right.cross(forward);

  // Casters plus where their shadows fall on the ground, so every shadowed receiver is inside.
  std::vector<Eigen::Vector3d> points = caster_points;
  if (forward.z() < -1e-3) {
    for (const Eigen::Vector3d& p : caster_points) {
      const double t = -p.z() / forward.z();
      if (t > 0.0) points.push_back(p + t * forward);
    }
  }
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (const Eigen::Vector3d& p : points) {
    const Eigen::Vector3d q(right.dot(p), up.dot(p), forward.dot(p));
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  const double margin = 0.05 + 0.01 * (hi - lo).head<2>().maxCoeff();
  lo -= Eigen::Vector3d::Constant(margin);
  hi += Eigen::Vector3d::Constant(margin);

  Eigen::Matrix4d light = Eigen::Matrix4d::Identity();
  light.block<1, 3>(0, 0) = right.transpose();
  light.block<1, 3>(1, 0) = up.transpose();
  light.block<1, 3>(2, 0) = forward.transpose();
  // Scale each axis to [0, 1].
  Eigen::Matrix4d to_unit = Eigen::Matrix4d::Identity();
  for (int i = 0; i < 3; ++i) {
    const double extent = std::max(hi[i] - lo[i], 1e-6);
    to_unit(i, i) = 1.0 / extent;
    to_unit(i, 3) = -lo[i] / extent;
  }
  return to_unit * light;
}

ShadowMapTarget CreateShadowMapTarget(int size) {
  ShadowMapTarget target;
  target.size = size;
  glGenTextures(1, &target.texture);
  glBindTexture(GL_TEXTURE_2D, target.texture);
  glTexStorage2D(GL_TEXTURE_2D, 1, GL_DEPTH_COMPONENT32F, size, size);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
  glGenFramebuffers(1, &target.framebuffer);
  glBindFramebuffer(GL_FRAMEBUFFER, target.framebuffer);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, target.texture, 0);
  glDrawBuffer(GL_NONE);
  glReadBuffer(GL_NONE);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    throw std::runtime_error("GL: shadow-map framebuffer incomplete");
  }
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  return target;
}

void DestroyShadowMapTarget(ShadowMapTarget* target) {
  if (target->framebuffer != 0) glDeleteFramebuffers(1, &target->framebuffer);
  if (target->texture != 0) glDeleteTextures(1, &target->texture);
  *target = ShadowMapTarget();
}

}  // namespace yardstick
