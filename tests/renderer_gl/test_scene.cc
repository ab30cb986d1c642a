#include "tests/renderer_gl/test_scene.h"

#include <Eigen/Geometry>

#include "core/geometry.h"

namespace yardstick::testing {

Pose LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) { return LookAtPose(eye, target); }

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
