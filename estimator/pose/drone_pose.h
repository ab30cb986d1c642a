#pragma once

// Per frame: which decoded codes are ground codes, inventory codes or outside the payload
// schema, and the drone's world pose from the ground code (docs/design/contract.md §3, §5).

#include <array>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "core/camera.h"
#include "core/payload.h"
#include "core/pose.h"
#include "estimator/detection.h"
#include "estimator/pose/pnp.h"
#include "estimator/pose/pose_refinement.h"
#include "estimator/pose/rolling_shutter.h"
#include "estimator/pose/site_map.h"

namespace yardstick {

// The decoded codes of one frame sorted by what their payload says.
struct ClassifiedCodes {
  struct Ground {
    int code = 0;  // index into FrameDetections::codes
    GroundPayload payload;
  };
  struct Inventory {
    int code = 0;
    std::string payload;  // the full payload text, `YS1:I:<item>`
    std::string item;
  };
  // Ground codes by decreasing image area, ties in detection order (the order tried for PnP).
  std::vector<Ground> ground;
  // One entry per distinct inventory payload, sorted by payload text; when a payload is decoded
  // twice in a frame the larger one in the image is kept (ties: the first detected).
  std::vector<Inventory> inventory;
  int outside_schema = 0;  // payloads ParsePayload rejects
  int mirrored = 0;        // codes read mirrored (CodeDetection::mirrored), used for nothing
  int duplicates = 0;      // inventory detections dropped as repeats of a payload in the frame
};
ClassifiedCodes ClassifyCodes(const FrameDetections& frame);

enum class FramePoseStatus {
  kOk,
  kNoGroundCode,  // no decoded code with a ground payload in the schema (or only rejected ones)
  kPnpFailed,     // every ground code's PnP failed (see PnpStatus)
};
std::string_view ToString(FramePoseStatus status);

struct FramePose {
  FramePoseStatus status = FramePoseStatus::kNoGroundCode;
  int ground_code = -1;                                      // index into FrameDetections::codes of the code used
  std::string ground_payload;                                // its payload text
  PnpStatus pnp_status = PnpStatus::kOk;                     // of the last ground code tried, when kPnpFailed
  Pose T_camera_marker = Pose::Identity();                   // valid when kOk
  Pose T_world_camera = Pose::Identity();                    // valid when kOk
  Eigen::Vector3d drone_position = Eigen::Vector3d::Zero();  // world, valid when kOk
  double rms_reprojection_px = 0.0;
  Pose T_world_marker = Pose::Identity();  // the ground code's pose (from its payload), when kOk
  int correspondences = 0;                 // PnP points used
  int references = 0;                      // reference codes whose points went into the PnP (>= 1 when kOk)
  // IPPE's other solution for the same ground code (EstimateFramePose with keep_alternative).
  bool has_alternative = false;
  Pose T_camera_marker_alternative = Pose::Identity();
  Pose T_world_camera_alternative = Pose::Identity();
  double rms_alternative_px = 0.0;
  bool alternative_chosen = false;  // disambiguation swapped the two (the alternative was IPPE's best)
  bool refined = false;             // Ceres refined T_camera_marker
  // The camera's motion over the frame's readout (--rolling-shutter; inactive otherwise): the
  // refinement, the rays and the reprojection solve see each point from its row's time.
  RollingShutterMotion rolling_shutter;
  // Covariance of T_camera_marker (pose_refinement.h convention), when has_covariance.
  bool has_covariance = false;
  Matrix6d covariance = Matrix6d::Zero();
};

// T_world_camera = T_world_marker * T_camera_marker^-1.
Pose CameraPoseInWorld(const Pose& T_world_marker, const Pose& T_camera_marker);

// Reference codes beyond the paper's single ground code (docs/design/best-estimator.md).
struct ReferenceOptions {
  // --all-references: every decoded ground code of the frame in one PnP, not only the largest.
  bool all_references = false;
  // --site-map: full poses by ground-code id (codes on walls or racks); others use their payload.
  SiteMap site_map;
  // Ground payloads the flight-level check rejected (reference_check.h): used for no pose.
  std::set<std::string> rejected_payloads;
};

// A reference code's own PnP correspondences (its keypoints; pattern points gated by its data
// zone's pose) and the camera pose in the world it gives alone; false when its PnP fails.
Correspondences OwnReferenceCorrespondences(const FrameDetections& frame, const ClassifiedCodes::Ground& ground,
                                            const CameraModel& camera, KeypointSet keypoints, PnpMethod method,
                                            const SiteMap& site_map);
bool CameraPoseFromReference(const Correspondences& points, const Pose& T_world_marker, const CameraModel& camera,
                             PnpMethod method, Pose* T_world_camera);

// Whether two reference codes put the camera at the same place: within 5 cm + 5 % of the
// camera's distance to the first code (`range_m`), and within 0.05 rad.
bool CameraPosesAgree(const Pose& T_world_camera, const Pose& T_world_camera_other, double range_m);

// The PnP correspondences of a frame's reference codes in the marker frame of codes.ground[primary]:
// its own keypoints, and with all_references those of every other decoded ground code mapped
// through the two world poses, when that code alone puts the camera where the primary does
// (within 5 cm + 5% of the range and 0.05 rad). Pattern points are gated per code. `codes_used`
// receives how many codes went in.
Correspondences ReferenceCorrespondences(const FrameDetections& frame, const ClassifiedCodes& codes, size_t primary,
                                         const CameraModel& camera, KeypointSet keypoints, PnpMethod method,
                                         const ReferenceOptions& references, int* codes_used = nullptr);

// The drone's pose in one frame. When several ground codes are decoded, the largest in the
// image is used (it has the most pixels per metre, so the best-conditioned pose); when its PnP
// fails, the next largest, and so on. The choice depends on the detections alone, so it is
// deterministic.
// With keep_alternative, IPPE's second solution is kept too (for pose_ambiguity.h).
// With all_references the largest code's frame carries the others' points too; when they are not
// coplanar with it (a site map's wall codes), SQPnP solves them and there is no alternative.
FramePose EstimateFramePose(const FrameDetections& frame, const ClassifiedCodes& codes, const CameraModel& camera,
                            KeypointSet keypoints, PnpMethod method, bool keep_alternative = false,
                            const ReferenceOptions& references = {});

// Swaps the chosen pose and the alternative (all derived fields follow).
void SwapWithAlternative(FramePose& pose);

}  // namespace yardstick
