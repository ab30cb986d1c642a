#include "tests/renderer_gl/test_scene.h"

#include <Eigen/Geometry>

namespace yardstick::testing {

Pose LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  const Eigen::Vector3d z = (target - eye).normalized();
  Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ());
  if (x.norm() < 1e-9) x = Eigen::Vector3d::UnitX();
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  Pose pose = Pose::Identity();
  pose.linear().col(0) = x;
  pose.linear().col(1) = y;
  pose.linear().col(2) = z;
  pose.translation() = eye;
  return pose;
}

Scene OneMarkerScene() {
  Scene scene;
  scene.name = "one_marker";
  scene.camera.width = 400;
  scene.camera.height = 300;
  scene.camera.fx = 420.0;
  scene.camera.fy = 405.0;
  scene.camera.cx = 203.3;
  scene.camera.cy = 146.8;
  MarkerSpec marker;
  marker.id = "G0";
  marker.kind = MarkerKind::kGround;
  marker.payload = "YS1:G:0:+0:+0:+0:0:200";
  marker.side_m = 0.2;
  marker.mask_id = 7;
  scene.markers.push_back(marker);
  scene.ground.half_extent_m = 10.0;
  return scene;
}

}  // namespace yardstick::testing
