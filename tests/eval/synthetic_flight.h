#pragma once

// The eval tests' synthetic flight: an orbit past three inventory codes, and its ground truth.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "eval/run_truth.h"
#include "tests/support/synthetic_detections.h"

namespace yardstick {
namespace eval_testing {

inline testing::SyntheticScene Scene(int frames, double pixel_noise) {
  testing::SyntheticScene scene;
  scene.T_world_camera = testing::OrbitPoses(frames, 0.8, 1.3, -45.0, 90.0, 1.6);
  scene.inventory = {{"YS1:I:A", Eigen::Vector3d(-2.2, 0.0, 0.8)},
                     {"YS1:I:B", Eigen::Vector3d(-2.0, 0.6, 0.4)},
                     {"YS1:I:C", Eigen::Vector3d(-2.3, -0.5, 1.2)}};
  scene.pixel_noise = pixel_noise;
  return scene;
}

inline std::vector<TruthMarker> Truth(const testing::SyntheticScene& scene) {
  std::vector<TruthMarker> truth;
  TruthMarker ground;
  ground.id = "G0";
  ground.ground = true;
  ground.payload = "YS1:G:0:+0:+0:+0:0:200";
  ground.side_m = 0.2;
  truth.push_back(ground);
  for (size_t i = 0; i < scene.inventory.size(); ++i) {
    TruthMarker m;
    m.id = "I" + std::to_string(i);
    m.payload = scene.inventory[i].payload;
    m.side_m = 0.2;
    m.T_world_marker.translation() = scene.inventory[i].position;
    truth.push_back(m);
  }
  return truth;
}

}  // namespace eval_testing
}  // namespace yardstick
