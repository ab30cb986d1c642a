#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/json_io.h"

namespace yardstick {

struct GroundPayload;

// A rigid transform T_a_b maps points from frame b to frame a: p_a = T_a_b * p_b.
using Pose = Eigen::Isometry3d;

// 4x4 row-major nested array, as every file stores poses.
Json PoseToJson(const Pose& pose);
// Throws InputError naming `what` when the value is not a rigid 4x4 transform.
Pose PoseFromJson(const Json& json, const std::string& what);

// T_world_marker of a ground code lying face up: its position, and its x axis `yaw` degrees
// counter-clockwise from world +x (docs/design/contract.md §3).
Pose GroundMarkerPose(const GroundPayload& payload);

// One line of a TUM trajectory: `timestamp tx ty tz qx qy qz qw` of T_world_camera.
struct TumPose {
  double timestamp_s = 0.0;
  Pose T_world_camera = Pose::Identity();
};
std::string FormatTumLine(const TumPose& pose);
// Throws InputError naming the file and line of a malformed entry.
std::vector<TumPose> ReadTumFile(const std::filesystem::path& path);

}  // namespace yardstick
