#include "estimator/pose/drone_pose.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "core/geometry.h"

namespace yardstick {

namespace {

// Pattern points are many but some are off (a timing module read one module over, blur at a
// small scale): a pose from the data zone alone gates them, and only those within
// kPatternGatePx of its projection (the data zone always stays) go into PnP.
constexpr double kPatternGatePx = 2.0;
// --all-references: another reference code joins the frame's PnP when the camera pose it gives
// alone lies within this of the primary's (a few times the worst single-code error measured on
// paper_yard's quad keypoints, far below any misplaced code).
constexpr double kReferenceAgreementM = 0.05;
constexpr double kReferenceAgreementShare = 0.05;  // of the camera's distance to the primary code
constexpr double kReferenceAgreementRad = 0.05;

Correspondences GatePatternPoints(const Correspondences& all, const CameraModel& camera, PnpMethod method) {
  // Entries 0-3 are the data zone (KeypointCorrespondences' order: data zone, patterns).
  const std::vector<Eigen::Vector3d> object(all.object.begin(), all.object.begin() + 4);
  const std::vector<Eigen::Vector2d> image(all.image.begin(), all.image.begin() + 4);
  const PnpResult datazone = SolveMarkerPose(object, image, camera, method);
  if (datazone.status != PnpStatus::kOk) return all;
  Correspondences kept;
  for (size_t i = 0; i < all.object.size(); ++i) {
    const Eigen::Vector3d pc = datazone.T_camera_marker * all.object[i];
    const bool keep = i < 4 || (pc.z() > 0.0 && (camera.Project(pc) - all.image[i]).norm() <= kPatternGatePx);
    if (!keep) continue;
    kept.object.push_back(all.object[i]);
    kept.image.push_back(all.image[i]);
  }
  return kept;
}

// Non-finite quads (which a reader never lets through) rank last instead of poisoning the sort.
double SizeKey(const CodeDetection& code) {
  const double area = PolygonArea(code.quad);
  return std::isfinite(area) ? area : -1.0;
}

}  // namespace

ClassifiedCodes ClassifyCodes(const FrameDetections& frame) {
  ClassifiedCodes out;
  std::map<std::string, ClassifiedCodes::Inventory> inventory;  // sorted by payload text
  for (int i = 0; i < static_cast<int>(frame.codes.size()); ++i) {
    const CodeDetection& code = frame.codes[i];
    if (code.mirrored) {
      ++out.mirrored;
      continue;
    }
    const PayloadParseResult parsed = ParsePayload(code.payload);
    if (!parsed.payload) {
      ++out.outside_schema;
      continue;
    }
    if (parsed.payload->kind == PayloadKind::kGround) {
      out.ground.push_back({i, parsed.payload->ground});
      continue;
    }
    auto [it, inserted] = inventory.try_emplace(
        code.payload, ClassifiedCodes::Inventory{i, code.payload, parsed.payload->inventory.item});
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
    case FramePoseStatus::kOk:
      return "ok";
    case FramePoseStatus::kNoGroundCode:
      return "no_ground_code";
    case FramePoseStatus::kPnpFailed:
      return "pnp_failed";
  }
  return "?";
}

Pose CameraPoseInWorld(const Pose& T_world_marker, const Pose& T_camera_marker) {
  return T_world_marker * T_camera_marker.inverse(Eigen::Isometry);
}

Correspondences OwnReferenceCorrespondences(const FrameDetections& frame, const ClassifiedCodes::Ground& ground,
                                            const CameraModel& camera, KeypointSet keypoints, PnpMethod method,
                                            const SiteMap& site_map) {
  const ReferencePose reference = ReferencePoseOf(ground.payload, site_map);
  Correspondences points = KeypointCorrespondences(frame.codes[ground.code], keypoints, reference.side_m);
  if (keypoints == KeypointSet::kPatterns && points.object.size() > 4)
    points = GatePatternPoints(points, camera, method);
  return points;
}

bool CameraPoseFromReference(const Correspondences& points, const Pose& T_world_marker, const CameraModel& camera,
                             PnpMethod method, Pose* T_world_camera) {
  const PnpResult pnp = SolveMarkerPose(points.object, points.image, camera, method);
  if (pnp.status != PnpStatus::kOk) return false;
  *T_world_camera = CameraPoseInWorld(T_world_marker, pnp.T_camera_marker);
  return T_world_camera->matrix().allFinite();
}

bool CameraPosesAgree(const Pose& T_world_camera, const Pose& T_world_camera_other, double range_m) {
  const double moved_m = (T_world_camera_other.translation() - T_world_camera.translation()).norm();
  return moved_m <= kReferenceAgreementM + kReferenceAgreementShare * range_m &&
         RotationAngle(T_world_camera_other.linear(), T_world_camera.linear()) <= kReferenceAgreementRad;
}

Correspondences ReferenceCorrespondences(const FrameDetections& frame, const ClassifiedCodes& codes, size_t primary,
                                         const CameraModel& camera, KeypointSet keypoints, PnpMethod method,
                                         const ReferenceOptions& references, int* codes_used) {
  if (codes_used != nullptr) *codes_used = 1;
  const auto own = [&](const ClassifiedCodes::Ground& ground) {
    return OwnReferenceCorrespondences(frame, ground, camera, keypoints, method, references.site_map);
  };
  Correspondences all = own(codes.ground[primary]);
  if (!references.all_references || codes.ground.size() < 2) return all;
  // Each other code joins only when its own pose agrees with the primary's on where the camera
  // is: a code whose world pose is wrong (moved, or upright without a site map entry) must not
  // pull the joint solve.
  const Pose T_world_primary = ReferencePoseOf(codes.ground[primary].payload, references.site_map).T_world_marker;
  Pose T_world_camera = Pose::Identity();
  if (!CameraPoseFromReference(all, T_world_primary, camera, method, &T_world_camera)) return all;
  const Pose T_marker_world = T_world_primary.inverse(Eigen::Isometry);
  const double range_m = (T_world_camera.translation() - T_world_primary.translation()).norm();
  for (size_t g = 0; g < codes.ground.size(); ++g) {
    if (g == primary) continue;
    const Pose T_world_other = ReferencePoseOf(codes.ground[g].payload, references.site_map).T_world_marker;
    const Correspondences other = own(codes.ground[g]);
    Pose T_world_camera_other = Pose::Identity();
    if (!CameraPoseFromReference(other, T_world_other, camera, method, &T_world_camera_other)) continue;
    if (!CameraPosesAgree(T_world_camera, T_world_camera_other, range_m)) continue;
    const Pose T_marker_other = T_marker_world * T_world_other;
    for (size_t i = 0; i < other.object.size(); ++i) {
      all.object.push_back(T_marker_other * other.object[i]);
      all.image.push_back(other.image[i]);
    }
    if (codes_used != nullptr) ++*codes_used;
  }
  return all;
}

FramePose EstimateFramePose(const FrameDetections& frame, const ClassifiedCodes& codes, const CameraModel& camera,
                            KeypointSet keypoints, PnpMethod method, bool keep_alternative,
                            const ReferenceOptions& references) {
  FramePose pose;
  if (codes.ground.empty()) {
    pose.status = FramePoseStatus::kNoGroundCode;
    return pose;
  }
  const PnpMethod effective = EffectivePnpMethod(method, keypoints);
  for (size_t primary = 0; primary < codes.ground.size(); ++primary) {
    const ClassifiedCodes::Ground& ground = codes.ground[primary];
    const CodeDetection& code = frame.codes[ground.code];
    int codes_used = 1;
    const Correspondences points =
        ReferenceCorrespondences(frame, codes, primary, camera, keypoints, effective, references, &codes_used);
    bool planar = true;
    for (const Eigen::Vector3d& p : points.object) planar = planar && std::abs(p.z()) < 1e-9;
    PnpMethod solver = planar ? effective : PnpMethod::kSqpnp;
    if (solver == PnpMethod::kIppeSquare && points.object.size() > 4) solver = PnpMethod::kIppe;
    // The pose is always SolveMarkerPose's, so keeping the alternative never changes it.
    const PnpResult pnp = SolveMarkerPose(points.object, points.image, camera, solver);
    PnpResult alternative;
    alternative.status = PnpStatus::kSolverFailed;
    if (keep_alternative && planar && pnp.status == PnpStatus::kOk) {
      const PnpCandidates candidates = SolveMarkerPoseCandidates(points.object, points.image, camera, solver);
      for (const PnpResult& c : candidates.solutions) {
        if (RotationAngle(c.T_camera_marker.linear(), pnp.T_camera_marker.linear()) > 1e-6) {
          alternative = c;
          break;
        }
      }
    }
    pose.pnp_status = pnp.status;
    if (pnp.status != PnpStatus::kOk) continue;
    const Pose T_world_marker = ReferencePoseOf(ground.payload, references.site_map).T_world_marker;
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
    pose.T_world_marker = T_world_marker;
    pose.correspondences = static_cast<int>(points.object.size());
    pose.references = codes_used;
    if (alternative.status == PnpStatus::kOk) {
      const Pose T_world_camera_alternative = CameraPoseInWorld(T_world_marker, alternative.T_camera_marker);
      if (T_world_camera_alternative.matrix().allFinite()) {
        pose.has_alternative = true;
        pose.T_camera_marker_alternative = alternative.T_camera_marker;
        pose.T_world_camera_alternative = T_world_camera_alternative;
        pose.rms_alternative_px = alternative.rms_reprojection_px;
      }
    }
    return pose;
  }
  pose.status = FramePoseStatus::kPnpFailed;
  return pose;
}

void SwapWithAlternative(FramePose& pose) {
  if (!pose.has_alternative) return;
  std::swap(pose.T_camera_marker, pose.T_camera_marker_alternative);
  std::swap(pose.T_world_camera, pose.T_world_camera_alternative);
  std::swap(pose.rms_reprojection_px, pose.rms_alternative_px);
  pose.drone_position = pose.T_world_camera.translation();
  pose.alternative_chosen = !pose.alternative_chosen;
}

}  // namespace yardstick
