#pragma once

// The stages of EstimatePositions (position_estimator.h), in the order it runs them: pose the
// frames, disambiguate IPPE's two solutions over the flight, refine the poses (and give them
// covariances), locate each inventory code. Each stage works on the frames the one before left.
// Declared here for the tests; position_estimator.h is the module's entry.

#include <map>
#include <string>
#include <vector>

#include "core/camera.h"
#include "estimator/detection.h"
#include "estimator/pose/drone_pose.h"
#include "estimator/pose/pnp.h"
#include "estimator/position_estimator.h"

namespace yardstick {

// Where one inventory payload was seen: (frame, entry in FrameEstimate::codes, index into
// FrameDetections::codes).
struct Sighting {
  int frame = 0;
  int entry = 0;
  int code = 0;
};

// One inventory payload over the flight.
struct CodeSightings {
  std::string item;
  std::vector<Sighting> seen;  // in frame order
};

// What posing the frames leaves for the later stages.
struct PosedFrames {
  std::vector<FrameEstimate> frames;               // in input order, each with its pose and inventory codes
  std::vector<ClassifiedCodes> classified;         // per frame
  std::map<std::string, CodeSightings> sightings;  // by payload, sorted
  int frames_with_pose = 0;
  int payloads_outside_schema = 0;  // summed over frames
  int duplicate_detections = 0;
  int mirrored_codes = 0;  // summed over frames
};

// Stage 1: each frame's codes classified and its drone pose solved from the ground code (frames
// are independent: on all threads, gathered in order); ground codes of a rejected payload
// (options.references.rejected_payloads) are left out of `classified`, as if not decoded. Keeps IPPE's second solution
// when the options disambiguate or keep alternatives.
PosedFrames PoseFrames(const std::vector<FrameDetections>& detections, const CameraModel& camera,
                       const EstimatorOptions& options);

// Stage 1b (--calibration): one CalibrationView per decoded code with pattern points in each
// frame, ground and inventory codes alike (each code's side from its payload, or
// options.inventory_side_m), in frame order, codes in detection order; each with the camera's
// motion from its posed neighbour frames (central differences; zero without a posed neighbour).
std::vector<CalibrationView> CalibrationViews(const std::vector<FrameDetections>& detections, const PosedFrames& posed,
                                              const EstimatorOptions& options);

struct DisambiguationCounts {
  int frames_with_alternative = 0;  // posed frames for which IPPE gave a second pose
  int alternatives_chosen = 0;      // ... where the choice over the flight took it over IPPE's best
};

// Stage 2 (--disambiguate): each posed frame keeps the IPPE solution chosen jointly over the
// flight (pose_ambiguity.h); a frame whose choice is the alternative has the two swapped.
DisambiguationCounts DisambiguatePoses(std::vector<FrameEstimate>& frames);

// Stage 3 (--refine-pose, and --position reprojection for the covariances): every posed frame's
// pose refined by Ceres from the points it was solved from (with --refine-pose; otherwise only
// evaluated there), and given the covariance scaled by the pixel variance pooled over all frames
// (a 4-point fit has 2 degrees of freedom: one frame alone cannot tell its noise). Returns that
// pooled sigma in pixels (0 when no frame could be refined). `pnp_used` is the solver the poses
// came from (EffectivePnpMethod).
double RefinePoses(const std::vector<FrameDetections>& detections, const std::vector<ClassifiedCodes>& classified,
                   const CameraModel& camera, PnpMethod pnp_used, const EstimatorOptions& options,
                   std::vector<FrameEstimate>& frames);

// Stage 3b (--rolling-shutter): each posed frame's camera motion over its readout of
// `readout_s` (rows: image_height), from the posed frames beside it (central differences; a
// frame without a posed neighbour stays a global-shutter one). All motions are computed from
// the poses as they are, then set.
void SetRollingShutterMotion(const std::vector<FrameDetections>& detections, double readout_s, int image_height,
                             std::vector<FrameEstimate>& frames);

// Stage 3c (--rolling-shutter with neither --readout nor a calibrated readout): the readout that
// best explains the reference codes' points, i.e. minimises the pooled residual of the refined
// poses (RefinePoses with each frame's motion), over a grid of 5 ms steps from 0 to the frame
// interval (at most 60 ms), refined by a parabola through the best step and its neighbours. Its
// sd from the parabola's curvature: the readout at which the pooled chi-square, in units of the
// noise, rises by 1. `frames` are left as they are. ok = false without posed frames.
struct ReadoutFit {
  bool ok = false;
  double readout_s = 0.0;
  double sd_s = 0.0;
};
ReadoutFit EstimateReadoutFromPoses(const std::vector<FrameDetections>& detections,
                                    const std::vector<ClassifiedCodes>& classified, const CameraModel& camera,
                                    PnpMethod pnp_used, const EstimatorOptions& options,
                                    const std::vector<FrameEstimate>& frames);

// Stage 4: one inventory code's world position from the frames it was seen in: the posed ones,
// DBSCAN over their drone positions (keeping the largest cluster), rays through its centre, then
// the pairwise mean, the ray least squares or the reprojection solve (options.position). Writes
// each sighting's DBSCAN label and whether its ray was kept into `frames`, and adds its time to
// timings.dbscan_ms and timings.triangulation_ms.
InventoryEstimate LocateCode(const std::string& payload, const CodeSightings& sightings,
                             const std::vector<FrameDetections>& detections, const CameraModel& camera,
                             const EstimatorOptions& options, std::vector<FrameEstimate>& frames,
                             EstimateTimings& timings);

// Stage 5 (--calibration): the calibration's own uncertainty in each located code's covariance.
// With its covariance L L^T, each column of L (one sigma along it) perturbs the calibrated
// camera; the frames are posed again and each code solved by the O(n) rays (the same geometry,
// a fraction of the cost), and the shifts of its position J_k add sum_k J_k J_k^T (first order).
// Only codes with status ok and a covariance change.
void AddCalibrationCovariance(const std::vector<FrameDetections>& detections, const SelfCalibration& calibration,
                              const EstimatorOptions& options, std::vector<InventoryEstimate>& inventory);

}  // namespace yardstick
