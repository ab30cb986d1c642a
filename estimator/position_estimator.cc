#include "estimator/position_estimator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>

#include "core/error.h"
#include "core/option_error.h"
#include "estimator/estimate_stages.h"
#include "estimator/position/dbscan.h"
#include "estimator/position/triangulation.h"

namespace yardstick {

void EstimatorOptions::Check() const {
  DbscanOptions dbscan;
  dbscan.eps = dbscan_eps;
  dbscan.min_pts = dbscan_min_pts;
  try {
    dbscan.Check();
  } catch (const OptionError& e) {
    throw OptionError("dbscan_" + e.field(), e.problem());  // this struct's name of the field
  }
  TriangulationOptions triangulation;
  triangulation.min_sin_angle = min_sin_angle;
  triangulation.min_baseline_m = min_baseline_m;
  triangulation.num_threads = num_threads;
  triangulation.Check();
  if (!(inventory_side_m > 0.0) || !std::isfinite(inventory_side_m)) {
    throw OptionError("inventory_side_m",
                      "= " + std::to_string(inventory_side_m) + ": must be a positive length in metres");
  }
  if (fuse_code_pose && position != PositionMethod::kReprojection) {
    throw OptionError("fuse_code_pose", "needs the reprojection position method");
  }
  try {
    reference_prior.Check();
  } catch (const OptionError& e) {
    throw OptionError("reference_prior_" + e.field(), e.problem());
  }
  if (self_calibrate) {
    try {
      calibration.Check();
    } catch (const OptionError& e) {
      throw OptionError("calibration_" + e.field(), e.problem());
    }
  }
  if (reprojection_consensus && position != PositionMethod::kReprojection) {
    throw OptionError("reprojection_consensus", "needs the reprojection position method");
  }
  if (!(rolling_shutter_readout_s >= 0.0) || !(rolling_shutter_readout_s <= 1.0)) {
    throw OptionError("rolling_shutter_readout_s",
                      "= " + std::to_string(rolling_shutter_readout_s) + ": must be a time in seconds, 0 to 1");
  }
  if (rolling_shutter && !refine_pose) throw OptionError("rolling_shutter", "needs the Ceres pose refinement");
}

std::string_view ToString(PositionMethod method) {
  switch (method) {
    case PositionMethod::kPairwise:
      return "pairwise";
    case PositionMethod::kRays:
      return "rays";
    case PositionMethod::kReprojection:
      return "reprojection";
  }
  return "?";
}

PositionMethod ParsePositionMethod(std::string_view text) {
  for (PositionMethod m : {PositionMethod::kPairwise, PositionMethod::kRays, PositionMethod::kReprojection}) {
    if (text == ToString(m)) return m;
  }
  throw InputError("--position: '" + std::string(text) + "' is not one of pairwise, rays, reprojection");
}

void ApplyMethodPreset(std::string_view method, EstimatorOptions& options) {
  if (method == "paper") {
    options.position = PositionMethod::kPairwise;
    options.disambiguate_pose = false;
    options.refine_pose = false;
    options.fuse_code_pose = false;
    options.reprojection_consensus = false;
    options.references.all_references = false;
    options.self_calibrate = false;
    options.rolling_shutter = false;
    options.reference_prior = ReferencePrior{};
    return;
  }
  if (method == "best") {
    options.keypoints = KeypointSet::kPatterns;
    options.pnp = PnpMethod::kIppe;
    options.use_dbscan = true;
    options.position = PositionMethod::kReprojection;
    options.disambiguate_pose = true;
    options.refine_pose = true;
    options.fuse_code_pose = true;
    options.reprojection_consensus = true;
    options.references.all_references = true;
    options.self_calibrate = true;
    options.rolling_shutter = true;
    options.reference_prior = TypicalReferencePrior();
    return;
  }
  throw InputError("--method: '" + std::string(method) + "' is not one of paper, best");
}

void ApplyCalibrationMode(std::string_view mode, EstimatorOptions& options) {
  if (mode != "off" && mode != "plain" && mode != "rolling" && mode != "full") {
    throw InputError("--calibration: '" + std::string(mode) + "' is not one of off, plain, rolling, full");
  }
  options.self_calibrate = mode != "off";
  options.calibration.estimate_readout = mode == "rolling" || mode == "full";
  options.calibration.estimate_sheet_bend = mode == "full";
}

std::string_view VariantName(const EstimatorOptions& options) {
  if (options.use_dbscan) return options.use_correction ? "proposed" : "without_correction";
  return options.use_correction ? "without_dbscan" : "base";
}

std::string_view ToString(InventoryStatus status) {
  switch (status) {
    case InventoryStatus::kOk:
      return "ok";
    case InventoryStatus::kNoGroundFrames:
      return "no_ground_frames";
    case InventoryStatus::kTooFewFrames:
      return "too_few_frames";
    case InventoryStatus::kNoCluster:
      return "no_cluster";
    case InventoryStatus::kDegenerate:
      return "degenerate";
  }
  return "?";
}

namespace {

using Clock = std::chrono::steady_clock;
double Ms(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

}  // namespace

EstimateResult EstimatePositions(const DetectionsHeader& header, const std::vector<FrameDetections>& frames,
                                 const EstimatorOptions& requested) {
  requested.Check();
  header.camera.Check();
  EstimatorOptions options = requested;  // the reference check may reject codes
  CameraModel camera = header.camera;
  const Clock::time_point start = Clock::now();

  EstimateResult result;
  result.pnp_used = EffectivePnpMethod(options.pnp, options.keypoints);
  PosedFrames posed = PoseFrames(frames, camera, options);
  if (options.references.all_references) {
    result.reference_check =
        CheckReferenceConsistency(frames, posed.classified, camera, options.keypoints, options.pnp,
                                  options.references.site_map, ReferenceCheckOptions{}, options.num_threads);
    options.references.rejected_payloads = RejectedReferences(result.reference_check);
    if (!options.references.rejected_payloads.empty()) posed = PoseFrames(frames, camera, options);
  }
  const Clock::time_point first_posed_at = Clock::now();
  if (options.self_calibrate) {
    result.calibration_attempted = true;
    result.calibration = SelfCalibrate(CalibrationViews(frames, posed, options), camera, options.calibration);
    if (result.calibration.ok()) {
      camera = result.calibration.camera;
      posed = PoseFrames(frames, camera, options);
    }
  }
  const Clock::time_point calibrated_at = Clock::now();
  result.frames = std::move(posed.frames);
  result.frames_with_pose = posed.frames_with_pose;
  result.payloads_outside_schema = posed.payloads_outside_schema;
  result.duplicate_detections = posed.duplicate_detections;
  result.mirrored_codes = posed.mirrored_codes;

  if (options.disambiguate_pose) {
    const DisambiguationCounts counts = DisambiguatePoses(result.frames);
    result.frames_with_alternative = counts.frames_with_alternative;
    result.alternatives_chosen = counts.alternatives_chosen;
  }
  const Clock::time_point disambiguated = Clock::now();

  const SelfCalibration& c = result.calibration;
  const bool readout_calibrated = c.ok() && c.readout_estimated;
  if (options.rolling_shutter && options.rolling_shutter_readout_s > 0.0) {
    result.rolling_shutter_readout_s = options.rolling_shutter_readout_s;
    result.rolling_shutter_readout_from = "given";
  } else if (options.rolling_shutter && readout_calibrated) {
    result.rolling_shutter_readout_sd_s = c.readout_sd_s;
    // A readout within 3 sd of zero is a global shutter as far as the flight can tell.
    if (c.readout_s > 3.0 * c.readout_sd_s) {
      result.rolling_shutter_readout_s = c.readout_s;
      result.rolling_shutter_readout_from = "calibration";
    }
  }
  if (options.refine_pose || options.position == PositionMethod::kReprojection) {
    result.pose_sigma_px = RefinePoses(frames, posed.classified, camera, result.pnp_used, options, result.frames);
    if (options.rolling_shutter && !(options.rolling_shutter_readout_s > 0.0) && !readout_calibrated) {
      const ReadoutFit fit =
          EstimateReadoutFromPoses(frames, posed.classified, camera, result.pnp_used, options, result.frames);
      result.rolling_shutter_readout_sd_s = fit.sd_s;
      if (fit.ok && fit.readout_s > 3.0 * fit.sd_s) {
        result.rolling_shutter_readout_s = fit.readout_s;
        result.rolling_shutter_readout_from = "poses";
      }
    }
    // With a rolling shutter: the motion from the poses, the poses again under it, and the motion
    // once more from those (the rays use it). The first motion comes from poses that absorbed the
    // shutter's distortion, but neighbours absorb it alike, so their difference is hardly biased.
    if (result.rolling_shutter_readout_s > 0.0) {
      for (int pass = 0; pass < 2; ++pass) {
        SetRollingShutterMotion(frames, result.rolling_shutter_readout_s, camera.height, result.frames);
        result.pose_sigma_px = RefinePoses(frames, posed.classified, camera, result.pnp_used, options, result.frames);
      }
      SetRollingShutterMotion(frames, result.rolling_shutter_readout_s, camera.height, result.frames);
    }
  }
  const Clock::time_point refined_at = Clock::now();

  for (const auto& [payload, sightings] : posed.sightings) {
    result.inventory.push_back(LocateCode(payload, sightings, frames, camera, options, result.frames, result.timings));
  }
  double propagation_ms = 0.0;
  if (options.self_calibrate && result.calibration.ok() && options.calibration.propagate) {
    const Clock::time_point t0 = Clock::now();
    AddCalibrationCovariance(frames, result.calibration, options, result.inventory);
    propagation_ms = Ms(t0, Clock::now());
  }
  if (options.reference_prior.enabled()) {
    // The reference code the most frames were posed from (ties: the first payload in order).
    std::map<std::string, std::pair<int, Eigen::Vector3d>> used;
    for (const FrameEstimate& f : result.frames) {
      if (f.pose.status != FramePoseStatus::kOk) continue;
      auto& [count, centre] = used[f.pose.ground_payload];
      ++count;
      centre = f.pose.T_world_marker.translation();
    }
    const auto reference = std::max_element(
        used.begin(), used.end(), [](const auto& a, const auto& b) { return a.second.first < b.second.first; });
    for (InventoryEstimate& code : result.inventory) {
      if (reference == used.end() || code.status != InventoryStatus::kOk || !code.has_covariance) continue;
      code.covariance += ReferencePriorCovariance(options.reference_prior, code.position - reference->second.second);
    }
  }

  const Clock::time_point end = Clock::now();
  result.timings.pose_ms = Ms(start, first_posed_at);
  result.timings.calibration_ms = Ms(first_posed_at, calibrated_at) + propagation_ms;
  result.timings.disambiguation_ms = Ms(calibrated_at, disambiguated);
  result.timings.refinement_ms = Ms(disambiguated, refined_at);
  result.timings.total_ms = Ms(start, end);
  return result;
}

}  // namespace yardstick
