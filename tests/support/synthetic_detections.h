#pragma once

// Synthetic detections for tests and benchmarks: a ground code and inventory points projected
// with known camera poses, so the back half can be checked against exact geometry.

#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/camera.h"
#include "core/payload.h"
#include "core/pose.h"
#include "estimator/detection.h"

namespace yardstick::testing {

// T_world_camera of an OpenCV camera at `eye` looking at `target`, image rows running down
// towards world -z (no roll): core/geometry.h's LookAtPose.
Pose LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target);

// Rotates a camera pose about its own optical axis by `roll_rad`.
Pose Rolled(const Pose& T_world_camera, double roll_rad);

// `count` poses on a horizontal arc of `radius_m` around the origin at `altitude_m`, from
// `start_deg` over `sweep_deg`, each looking at the point `look_across_m` beyond the origin on
// the far side at ground level (the paper_yard trajectory).
std::vector<Pose> OrbitPoses(int count, double radius_m, double altitude_m, double start_deg, double sweep_deg,
                             double look_across_m);

// Inventory codes are this big, upright, facing the world's z axis (InventoryMarkerPose).
inline constexpr double kInventorySideM = 0.2;
Pose InventoryMarkerPose(const Eigen::Vector3d& position);

struct SyntheticInventory {
  std::string payload;  // e.g. "YS1:I:A"
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
};

// YS1:G:0:+0:+0:+0:0:200, the paper's ground code.
inline GroundPayload PaperGroundPayload() {
  GroundPayload g;
  g.id = "0";
  return g;
}

struct SyntheticScene {
  CameraModel camera = CameraModel::FromFieldOfView(1440, 1440, 70.0);
  GroundPayload ground = PaperGroundPayload();
  std::vector<SyntheticInventory> inventory;
  std::vector<Pose> T_world_camera;
  double pixel_noise = 0.0;  // Gaussian sigma on every detected point, pixels
  uint32_t seed = 1;
  bool include_ground = true;
  std::vector<std::string> extra_payloads;  // decoded in every frame too (e.g. outside the schema)
  // Rolling shutter: row r of frame f exposed at f / 30 + (r / (H - 1) - 0.5) readout_s, the camera
  // then between the poses of the frames beside it (linear in position, slerp in rotation).
  double readout_s = 0.0;
};

// Raw pixel of a world point in frame `f` of the scene, seen at its own row's time when
// scene.readout_s > 0 (fixed point over the row, as the renderer's ground truth does); nullopt
// behind the camera (z < 0.05 m).
std::optional<Eigen::Vector2d> ProjectInFrame(const SyntheticScene& scene, size_t f, const Eigen::Vector3d& p_world);

DetectionsHeader SyntheticHeader(const SyntheticScene& scene);
// One frame per pose; a code is listed when all its points project in front of the camera.
std::vector<FrameDetections> SyntheticDetections(const SyntheticScene& scene);

// The points of a marker lying at T_world_marker, projected into a camera; false when a point
// is behind the camera or outside the image.
bool ProjectMarker(const CameraModel& camera, const Pose& T_world_camera, const Pose& T_world_marker, double side_m,
                   CodeDetection& code);

// Module centres (column, row) of a 29-module symbol's finder centres, finder rings and timing
// modules: where pattern points are found.
std::vector<Eigen::Vector2d> PatternModules();

// Replaces code.pattern_points with PatternModules() of a marker of `side_m` at T_world_marker
// seen in frame `f` of the scene (ProjectInFrame), with Gaussian noise of `noise_px`.
void AddPatternPointsInFrame(const SyntheticScene& scene, size_t f, const Pose& T_world_marker, double side_m,
                             double noise_px, std::mt19937_64& rng, CodeDetection& code);

// Replaces code.pattern_points with PatternModules() of a marker of `side_m` at T_camera_marker,
// projected with Gaussian noise of `noise_px` on each coordinate.
void AddPatternPoints(const CameraModel& camera, const Pose& T_camera_marker, double side_m, double noise_px,
                      std::mt19937_64& rng, CodeDetection& code);

}  // namespace yardstick::testing
