#pragma once

// The estimator's back half: detections -> per-frame drone poses -> per inventory code DBSCAN
// over drone positions -> rays -> triangulated world position (docs/design/contract.md §5). Pure: no images,
// no files; estimate_io.h writes the result.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "core/pose.h"
#include "estimator/calibration/self_calibration.h"
#include "estimator/detection.h"
#include "estimator/pose/drone_pose.h"
#include "estimator/pose/pnp.h"
#include "estimator/pose/reference_check.h"
#include "estimator/position/reference_prior.h"

namespace yardstick {

// `--position`: how the kept rays become a position.
enum class PositionMethod {
  kPairwise,      // the paper: (sin-weighted) mean of all pair midpoints, O(n^2)
  kRays,          // least-squares point nearest to all rays, O(n), with covariance
  kReprojection,  // Ceres: reprojection error of the centre over the frames, pose covariance propagated
};
std::string_view ToString(PositionMethod method);
PositionMethod ParsePositionMethod(std::string_view text);  // throws InputError naming --position

struct EstimatorOptions {
  KeypointSet keypoints = KeypointSet::kQuad;  // --keypoints
  // --pnp. IPPE by default: on exact projections it recovers the pose to ~1e-12 m for both
  // keypoint sets, where OpenCV 4.6's EPnP (the paper's solver) is > 1 cm off for a large share
  // of views (bench/estimate/pnp_accuracy_bench, docs).
  PnpMethod pnp = PnpMethod::kIppe;
  bool use_dbscan = true;      // --no-dbscan clears it
  bool use_correction = true;  // --no-correction clears it: plain instead of sin-weighted mean
  double dbscan_eps = 0.2;     // --dbscan-eps, metres
  int dbscan_min_pts = 3;      // --dbscan-min-pts
  // Pair rules (triangulation.h): sin(theta) <= min_sin_angle is parallel; drone positions
  // within min_baseline_m are the same.
  double min_sin_angle = 1e-9;
  double min_baseline_m = 0.0;
  int num_threads = 0;  // pair loop; 0 = all cores. Never changes the output.

  // Beyond the paper (docs/design/best-estimator.md). Defaults: the paper's method.
  PositionMethod position = PositionMethod::kPairwise;  // --position
  bool disambiguate_pose = false;                       // --disambiguate: IPPE's two solutions, chosen over the flight
  bool refine_pose = false;                             // --refine-pose: Ceres reprojection refinement with Huber loss
  // --fuse-code-pose (needs --position reprojection): each sighting's own PnP on the inventory
  // code, whose side is known, adds the camera-to-code distance to the reprojection solve.
  bool fuse_code_pose = false;
  // --consensus (needs --position reprojection): frames whose centre residual is an outlier at
  // the solution (chi-square 2 dof > 13.82, the 99.9% point) are dropped and the code solved again.
  bool reprojection_consensus = false;
  // --all-references / --site-map: every decoded reference code in each frame's PnP, and full
  // poses for codes on walls or racks (estimator/site_map.h).
  ReferenceOptions references;
  double inventory_side_m = 0.2;  // --inventory-side: the symbol side of the inventory codes
  // --calibration: the intrinsics (fx fy cx cy k1 k2) estimated from the flight's own codes
  // (self_calibration.h) before the poses; every later stage uses the calibrated camera. Needs
  // pattern points (any --keypoints: the calibration reads them from the detections).
  bool self_calibrate = false;
  SelfCalibrationOptions calibration;
  // --rolling-shutter (needs --refine-pose): each ground-code point projected from where the
  // camera was when its row was exposed, and each ray cast from there through the code's centre
  // (pose/rolling_shutter.h), the camera's motion from the posed neighbour frames. The readout
  // is rolling_shutter_readout_s (--readout) when given, else the self-calibration's estimate,
  // else (no calibration, or one that did not estimate it) the one that best fits the refined
  // poses; an estimate within 3 sd of zero leaves the frames global-shutter ones.
  bool rolling_shutter = false;
  double rolling_shutter_readout_s = 0.0;
  // --reference-sd: the reference code's survey and print tolerances, added to every located
  // code's covariance (reference_prior.h); none by default, the typical ones in --method best.
  ReferencePrior reference_prior;
  // Report IPPE's second pose per frame even without disambiguation (eval's flip rate). Never
  // changes an estimate.
  bool keep_pose_alternatives = false;

  // Throws InputError naming the bad field (as its CLI flag).
  void Check() const;
};

// `estimate --method`: "paper" (the defaults above) or "best" (every switch that measured
// better: docs/design/best-estimator.md). Sets the fields a preset owns and leaves the others.
void ApplyMethodPreset(std::string_view method, EstimatorOptions& options);  // throws InputError naming --method

// `estimate --calibration`: "off"; "plain" (flat codes, a global shutter); "rolling" (+ the
// rolling shutter's readout estimated); "full" (+ each sheet's curl: --method best's). Sets
// self_calibrate and the calibration's model; throws InputError naming --calibration.
void ApplyCalibrationMode(std::string_view mode, EstimatorOptions& options);

// "base", "proposed", "without_dbscan", "without_correction" (docs/design/contract.md §5).
std::string_view VariantName(const EstimatorOptions& options);

// One inventory code as seen in one frame.
struct FrameCodeEstimate {
  std::string payload;
  bool counted = false;  // the frame has a drone pose (a ground code decoded and solved)
  int label = kNoLabel;  // DBSCAN label among this code's counted frames; kNoLabel without DBSCAN
  bool kept = false;     // its ray went into the triangulation
  static constexpr int kNoLabel = -2;
};

struct FrameEstimate {
  int frame_index = 0;
  FramePose pose;  // status, ground code used, T_world_camera, drone position
  int outside_schema = 0;
  int mirrored = 0;                      // codes read mirrored, used for nothing
  std::vector<FrameCodeEstimate> codes;  // inventory codes, sorted by payload
};

enum class InventoryStatus {
  kOk,
  kNoGroundFrames,  // never decoded in a frame with a drone pose
  kTooFewFrames,    // fewer than 2 usable frames (before or after DBSCAN)
  kNoCluster,       // DBSCAN found no cluster among its drone positions
  kDegenerate,      // no valid pair: all rays parallel or from the same position
};
std::string_view ToString(InventoryStatus status);

struct InventoryEstimate {
  std::string payload;  // `YS1:I:<item>`
  std::string item;
  InventoryStatus status = InventoryStatus::kNoGroundFrames;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // world, valid when kOk
  int frames_seen = 0;                                 // frames in which it was decoded
  int frames_counted = 0;  // ... that also have a drone pose (docs/design/contract.md §5 "count")
  int frames_used = 0;     // ... kept by DBSCAN (all counted frames without DBSCAN), less --consensus's rejects
  int clusters = 0;        // DBSCAN clusters among the counted frames
  int64_t pairs_used = 0;
  // World-frame 3x3 covariance of `position` (m^2), from the ray or reprojection methods.
  bool has_covariance = false;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
};

struct EstimateTimings {
  double pose_ms = 0.0;
  double dbscan_ms = 0.0;
  double triangulation_ms = 0.0;  // the position step, whichever method
  double disambiguation_ms = 0.0;
  double refinement_ms = 0.0;   // Ceres pose refinement / pose covariances
  double calibration_ms = 0.0;  // --calibration: the calibration, posing again, its covariance in the positions
  double total_ms = 0.0;
};

struct EstimateResult {
  PnpMethod pnp_used = PnpMethod::kIppe;     // differs from the option when IPPE_SQUARE falls back
  std::vector<FrameEstimate> frames;         // in input order
  std::vector<InventoryEstimate> inventory;  // sorted by payload
  int frames_with_pose = 0;
  int payloads_outside_schema = 0;  // summed over frames
  int duplicate_detections = 0;     // an inventory payload decoded twice in one frame
  int mirrored_codes = 0;           // codes read mirrored (a mirror, a flipped image), summed over frames
  int frames_with_alternative = 0;  // IPPE gave a second pose (with disambiguation)
  int alternatives_chosen = 0;      // ... and the disambiguation took it over IPPE's best
  double pose_sigma_px = 0.0;       // pooled raw-pixel noise of the ground-code fits (covariances)
  // --calibration: what the flight gave (calibration.camera is the camera every stage used when ok).
  bool calibration_attempted = false;
  SelfCalibration calibration;
  // --all-references: the flight-level check of the reference codes (reference_check.h); the
  // kInconsistent ones were left out of every pose.
  std::vector<ReferenceConsistency> reference_check;
  // --rolling-shutter: the readout the poses and rays used (0: none known, global shutter) and
  // where it came from: "given" (--readout), "calibration", "poses" (EstimateReadoutFromPoses,
  // when no calibration estimated one), "none"; the sd of an estimated one.
  double rolling_shutter_readout_s = 0.0;
  double rolling_shutter_readout_sd_s = 0.0;
  std::string rolling_shutter_readout_from = "none";
  EstimateTimings timings;  // not deterministic; written apart
};

// The back half. Throws InputError only for bad options or a bad camera; hard data (frames
// without a ground code, payloads outside the schema, degenerate geometry, a reference code
// that disagrees with the others) gives statuses.
// Every number in the result is finite.
EstimateResult EstimatePositions(const DetectionsHeader& header, const std::vector<FrameDetections>& frames,
                                 const EstimatorOptions& requested);

}  // namespace yardstick
