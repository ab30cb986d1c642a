#include "estimator/drone_pose.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace yardstick {

double QuadArea(const std::array<Eigen::Vector2d, 4>& quad) {
  double twice = 0.0;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector2d& a = quad[i];
    const Eigen::Vector2d& b = quad[(i + 1) % 4];
    twice += a.x() * b.y() - b.x() * a.y();
  }
  return 0.5 * twice;
}

namespace {

// Non-finite quads (which a reader never lets through) rank last instead of poisoning the sort.
double SizeKey(const CodeDetection& code) {
  const double area = std::abs(QuadArea(code.quad));
  return std::isfinite(area) ? area : -1.0;
}

}  // namespace

ClassifiedCodes ClassifyCodes(const FrameDetections& frame) {
  ClassifiedCodes out;
  std::map<std::string, ClassifiedCodes::Inventory> inventory;  // sorted by payload text
  for (int i = 0; i < static_cast<int>(frame.codes.size()); ++i) {
    const CodeDetection& code = frame.codes[i];
    const PayloadParseResult parsed = ParsePayload(code.payload);
    if (!parsed.payload) {
      ++out.outside_schema;
      continue;
    }
    if (parsed.payload->kind == PayloadKind::kGround) {
      out.ground.push_back({i, parsed.payload->ground});
      continue;
    }
    auto [it, inserted] = inventory.try_emplace(code.payload, ClassifiedCodes::Inventory{i, code.payload,
                                                                                        parsed.payload->inventory.item});
    if (!inserted) {
      ++out.duplicates;
      if (SizeKey(code) > SizeKey(frame.codes[it->second.code])) it->second.code = i;
    }
  }
  std::stable_sort(out.ground.begin(), out.ground.end(), [&](const auto& a, const auto& b) {
    return SizeKey(frame.codes[a.code]) > SizeKey(frame.codes[b.code]);
  });
  out.inventory.reserve(inventory.size());
  for (auto& [payload, entry] : inventory) out.inventory.push_back(std::move(entry));
  return out;
}

std::string_view ToString(FramePoseStatus status) {
  switch (status) {
    case FramePoseStatus::kOk: return "ok";
    case FramePoseStatus::kNoGroundCode: return "no_ground_code";
    case FramePoseStatus::kPnpFailed: return "pnp_failed";
  }
  return "?";
}

Pose CameraPoseInWorld(const Pose& T_world_marker, const Pose& T_camera_marker) {
  return T_world_marker * T_camera_marker.inverse(Eigen::Isometry);
}

FramePose EstimateFramePose(const FrameDetections& frame, const ClassifiedCodes& codes, const CameraModel& camera,
                            KeypointSet keypoints, PnpMethod method) {
  FramePose pose;
  if (codes.ground.empty()) {
    pose.status = FramePoseStatus::kNoGroundCode;
    return pose;
  }
  const PnpMethod effective = EffectivePnpMethod(method, keypoints);
  for (const ClassifiedCodes::Ground& ground : codes.ground) {
    const CodeDetection& code = frame.codes[ground.code];
    const double side_m = ground.payload.side_mm / 1000.0;
    const PnpResult pnp =
        SolveMarkerPose(MarkerKeypoints(keypoints, side_m), DetectionKeypoints(code, keypoints), camera, effective);
    pose.pnp_status = pnp.status;
    if (pnp.status != PnpStatus::kOk) continue;
    const Pose T_world_marker = GroundMarkerPose(ground.payload);
    const Pose T_world_camera = CameraPoseInWorld(T_world_marker, pnp.T_camera_marker);
    // = T_world_marker * (-R^T t), the paper's drone position, mapped into the world.
    const Eigen::Vector3d position = T_world_camera.translation();
    if (!T_world_camera.matrix().allFinite()) {
      pose.pnp_status = PnpStatus::kNonFinite;
      continue;
    }
    pose.status = FramePoseStatus::kOk;
    pose.ground_code = ground.code;
    pose.ground_payload = code.payload;
    pose.T_camera_marker = pnp.T_camera_marker;
    pose.T_world_camera = T_world_camera;
    pose.drone_position = position;
    pose.rms_reprojection_px = pnp.rms_reprojection_px;
    return pose;
  }
  pose.status = FramePoseStatus::kPnpFailed;
  return pose;
}

}  // namespace yardstick
