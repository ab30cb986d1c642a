#include "core/pose.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <sstream>

#include "core/error.h"
#include "core/payload.h"

namespace yardstick {

Json PoseToJson(const Pose& pose) {
  Json rows = Json::array();
  const Eigen::Matrix4d m = pose.matrix();
  for (int r = 0; r < 4; ++r) rows.push_back({m(r, 0), m(r, 1), m(r, 2), m(r, 3)});
  return rows;
}

Pose PoseFromJson(const Json& json, const std::string& what) {
  if (!json.is_array() || json.size() != 4) throw InputError(what + ": expected a 4x4 row-major array");
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r) {
    if (!json[r].is_array() || json[r].size() != 4) throw InputError(what + ": expected a 4x4 row-major array");
    for (int c = 0; c < 4; ++c) {
      if (!json[r][c].is_number())
        throw InputError(what + ": entry (" + std::to_string(r) + "," + std::to_string(c) + ") is not a number");
      m(r, c) = json[r][c].get<double>();
    }
  }
  const Eigen::Matrix3d rotation = m.topLeftCorner<3, 3>();
  if ((rotation.transpose() * rotation - Eigen::Matrix3d::Identity()).norm() > 1e-6 || rotation.determinant() < 0 ||
      (m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-9) {
    throw InputError(what + ": not a rigid transform (rotation not orthonormal or last row not 0 0 0 1)");
  }
  Pose pose = Pose::Identity();
  pose.linear() = rotation;
  pose.translation() = m.topRightCorner<3, 1>();
  return pose;
}

Pose GroundMarkerPose(const GroundPayload& payload) {
  Pose pose = Pose::Identity();
  pose.linear() =
      Eigen::AngleAxisd(payload.yaw_deg * std::numbers::pi / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  pose.translation() = Eigen::Vector3d(payload.x_mm, payload.y_mm, payload.z_mm) / 1000.0;
  return pose;
}

std::string FormatTumLine(const TumPose& pose) {
  const Eigen::Vector3d t = pose.T_world_camera.translation();
  Eigen::Quaterniond q(pose.T_world_camera.linear());
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1.0;  // one canonical sign, so files are reproducible
  char line[512];
  std::snprintf(line, sizeof(line), "%.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g", pose.timestamp_s, t.x(), t.y(),
                t.z(), q.x(), q.y(), q.z(), q.w());
  return line;
}

std::vector<TumPose> ReadTumFile(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError("cannot read trajectory '" + path.string() + "'");
  std::vector<TumPose> poses;
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    double v[8];
    for (double& x : v) {
      if (!(fields >> x) || !std::isfinite(x)) {
        throw InputError("'" + path.string() + "' line " + std::to_string(line_number) +
                         ": expected 'timestamp tx ty tz qx qy qz qw'");
      }
    }
    Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);
    if (std::abs(q.norm() - 1.0) > 1e-6) {
      throw InputError("'" + path.string() + "' line " + std::to_string(line_number) +
                       ": quaternion is not unit length");
    }
    TumPose pose;
    pose.timestamp_s = v[0];
    pose.T_world_camera = Pose::Identity();
    pose.T_world_camera.linear() = q.normalized().toRotationMatrix();
    pose.T_world_camera.translation() = Eigen::Vector3d(v[1], v[2], v[3]);
    poses.push_back(pose);
  }
  return poses;
}

}  // namespace yardstick
