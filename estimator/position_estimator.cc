#include "estimator/position_estimator.h"

#include <chrono>
#include <cmath>
#include <map>

#include "core/error.h"
#include "core/parallel_for.h"
#include "estimator/pose/pose_ambiguity.h"
#include "estimator/pose/pose_refinement.h"
#include "estimator/position/code_centre.h"
#include "estimator/position/dbscan.h"
#include "estimator/position/ray_least_squares.h"
#include "estimator/position/reprojection_position.h"
#include "estimator/position/triangulation.h"

namespace yardstick {

void EstimatorOptions::Check() const {
  DbscanOptions dbscan;
  dbscan.eps = dbscan_eps;
  dbscan.min_pts = dbscan_min_pts;
  dbscan.Check();
  TriangulationOptions triangulation;
  triangulation.min_sin_angle = min_sin_angle;
  triangulation.min_baseline_m = min_baseline_m;
  triangulation.num_threads = num_threads;
  triangulation.Check();
  if (!(inventory_side_m > 0.0) || !std::isfinite(inventory_side_m)) {
    throw InputError("--inventory-side must be a positive length in metres, got " + std::to_string(inventory_side_m));
  }
  if (fuse_code_pose && position != PositionMethod::kReprojection) {
    throw InputError("--fuse-code-pose needs --position reprojection");
  }
  if (reprojection_consensus && position != PositionMethod::kReprojection) {
    throw InputError("--consensus needs --position reprojection");
  }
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
    return;
  }
  throw InputError("--method: '" + std::string(method) + "' is not one of paper, best");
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

// Where one inventory payload was seen: (frame, entry in FrameEstimate::codes, code index).
struct Sighting {
  int frame = 0;
  int entry = 0;
  int code = 0;
};

struct CodeRange {
  double range_m = 0.0;
  double sigma_m = 0.0;  // 0: none
};

// Camera-to-centre distance of an inventory code from its own PnP (IPPE, then Ceres), with the
// standard deviation of that distance from the refinement's covariance scaled by the code's own
// residual variance (the solver calibrates it further: range_variance_scale).
CodeRange OwnRange(const CodeDetection& code, const CameraModel& camera, const EstimatorOptions& options) {
  CodeRange out;
  const Correspondences points = KeypointCorrespondences(code, options.keypoints, options.inventory_side_m);
  const PnpResult pnp = SolveMarkerPose(points.object, points.image, camera, PnpMethod::kIppe);
  if (pnp.status != PnpStatus::kOk) return out;
  const PoseRefinement refined = RefineMarkerPose(points.object, points.image, camera, pnp.T_camera_marker, {});
  if (!refined.ok || refined.dof <= 0) return out;
  const Eigen::Vector3d t = refined.T_camera_marker.translation();
  const Eigen::Vector3d u = t.normalized();
  const double sigma2_px = std::max(refined.chi2_px2 / refined.dof, 1e-4);
  const double variance = sigma2_px * u.dot(refined.information_inverse.block<3, 3>(3, 3) * u);
  if (!(variance > 0.0) || !std::isfinite(variance) || !t.allFinite()) return out;
  out.range_m = t.norm();
  out.sigma_m = std::sqrt(variance);
  return out;
}

}  // namespace

EstimateResult EstimatePositions(const DetectionsHeader& header, const std::vector<FrameDetections>& frames,
                                 const EstimatorOptions& options) {
  options.Check();
  header.camera.Check();
  const CameraModel& camera = header.camera;
  const Clock::time_point start = Clock::now();

  EstimateResult result;
  result.pnp_used = EffectivePnpMethod(options.pnp, options.keypoints);
  result.frames.resize(frames.size());
  std::map<std::string, std::vector<Sighting>> sightings;  // sorted by payload
  std::map<std::string, std::string> items;
  // Frames are independent here: classified and posed on all threads, then gathered in order.
  std::vector<ClassifiedCodes> classified(frames.size());
  ParallelFor(frames.size(), options.num_threads, [&](size_t f) {
    classified[f] = ClassifyCodes(frames[f]);
    result.frames[f].pose =
        EstimateFramePose(frames[f], classified[f], camera, options.keypoints, options.pnp,
                          options.disambiguate_pose || options.keep_pose_alternatives, options.references);
  });
  for (size_t f = 0; f < frames.size(); ++f) {
    const FrameDetections& frame = frames[f];
    FrameEstimate& out = result.frames[f];
    out.frame_index = frame.frame_index;
    const ClassifiedCodes& codes = classified[f];
    out.outside_schema = codes.outside_schema;
    result.payloads_outside_schema += codes.outside_schema;
    result.duplicate_detections += codes.duplicates;
    const bool counted = out.pose.status == FramePoseStatus::kOk;
    result.frames_with_pose += counted;
    for (const ClassifiedCodes::Inventory& inventory : codes.inventory) {
      FrameCodeEstimate code;
      code.payload = inventory.payload;
      code.counted = counted;
      sightings[inventory.payload].push_back({static_cast<int>(f), static_cast<int>(out.codes.size()), inventory.code});
      items.emplace(inventory.payload, inventory.item);
      out.codes.push_back(std::move(code));
    }
  }
  const Clock::time_point posed = Clock::now();
  double dbscan_ms = 0.0, triangulation_ms = 0.0;

  if (options.disambiguate_pose) {
    std::vector<PoseChoiceFrame> choice_frames(result.frames.size());
    for (size_t f = 0; f < result.frames.size(); ++f) {
      const FramePose& pose = result.frames[f].pose;
      PoseChoiceFrame& c = choice_frames[f];
      c.frame_index = result.frames[f].frame_index;
      if (pose.status != FramePoseStatus::kOk) continue;
      c.correspondences = pose.correspondences;
      c.T_world_camera.push_back(pose.T_world_camera);
      c.rms_px.push_back(pose.rms_reprojection_px);
      if (pose.has_alternative) {
        c.T_world_camera.push_back(pose.T_world_camera_alternative);
        c.rms_px.push_back(pose.rms_alternative_px);
        ++result.frames_with_alternative;
      }
    }
    const std::vector<int> chosen = ChoosePoseSolutions(choice_frames, PoseAmbiguityOptions{});
    for (size_t f = 0; f < result.frames.size(); ++f) {
      if (chosen[f] == 1) {
        SwapWithAlternative(result.frames[f].pose);
        ++result.alternatives_chosen;
      }
    }
  }
  const Clock::time_point disambiguated = Clock::now();

  // Ceres refinement of the chosen pose, and every pose's covariance where the reprojection
  // position needs it. The pixel variance is pooled over all frames (a 4-point fit has 2
  // degrees of freedom: one frame alone cannot tell its noise).
  const bool need_covariance = options.position == PositionMethod::kReprojection;
  if (options.refine_pose || need_covariance) {
    PoseRefinementOptions refine;
    refine.max_iterations = options.refine_pose ? 20 : 0;
    std::vector<PoseRefinement> refined(result.frames.size());
    double chi2 = 0.0;
    int64_t dof = 0;
    // Frames are independent: refined on all threads; the pooled chi-square is summed in order.
    ParallelFor(result.frames.size(), options.num_threads, [&](size_t f) {
      FramePose& pose = result.frames[f].pose;
      if (pose.status != FramePoseStatus::kOk) return;
      size_t primary = 0;
      for (size_t g = 0; g < classified[f].ground.size(); ++g) {
        if (classified[f].ground[g].code == pose.ground_code) primary = g;
      }
      // The points the pose was solved from (gated, every reference code with --all-references).
      const Correspondences points = ReferenceCorrespondences(frames[f], classified[f], primary, camera,
                                                              options.keypoints, result.pnp_used, options.references);
      refined[f] = RefineMarkerPose(points.object, points.image, camera, pose.T_camera_marker, refine);
      if (!refined[f].ok || !options.refine_pose) return;
      const Pose T_world_camera = CameraPoseInWorld(pose.T_world_marker, refined[f].T_camera_marker);
      if (T_world_camera.matrix().allFinite()) {
        pose.T_camera_marker = refined[f].T_camera_marker;
        pose.T_world_camera = T_world_camera;
        pose.drone_position = T_world_camera.translation();
        pose.rms_reprojection_px = refined[f].rms_px;
        pose.refined = true;
      }
    });
    for (size_t f = 0; f < result.frames.size(); ++f) {
      if (result.frames[f].pose.status != FramePoseStatus::kOk || !refined[f].ok) continue;
      chi2 += refined[f].chi2_px2;
      dof += refined[f].dof;
    }
    const double sigma2 = dof > 0 ? chi2 / static_cast<double>(dof) : 0.0;
    result.pose_sigma_px = std::sqrt(sigma2);
    for (size_t f = 0; f < result.frames.size(); ++f) {
      FramePose& pose = result.frames[f].pose;
      if (pose.status != FramePoseStatus::kOk || !refined[f].ok || !(sigma2 > 0.0)) continue;
      pose.has_covariance = true;
      pose.covariance = sigma2 * refined[f].information_inverse;
    }
  }
  const Clock::time_point refined_at = Clock::now();

  DbscanOptions dbscan_options;
  dbscan_options.eps = options.dbscan_eps;
  dbscan_options.min_pts = options.dbscan_min_pts;
  TriangulationOptions triangulation_options;
  triangulation_options.weighted = options.use_correction;
  triangulation_options.min_sin_angle = options.min_sin_angle;
  triangulation_options.min_baseline_m = options.min_baseline_m;
  triangulation_options.num_threads = options.num_threads;

  for (const auto& [payload, seen] : sightings) {
    InventoryEstimate estimate;
    estimate.payload = payload;
    estimate.item = items.at(payload);
    estimate.frames_seen = static_cast<int>(seen.size());
    std::vector<Sighting> counted;
    for (const Sighting& s : seen) {
      if (result.frames[s.frame].pose.status == FramePoseStatus::kOk) counted.push_back(s);
    }
    estimate.frames_counted = static_cast<int>(counted.size());
    auto finish = [&](InventoryStatus status) {
      estimate.status = status;
      result.inventory.push_back(estimate);
    };
    if (counted.empty()) {
      finish(InventoryStatus::kNoGroundFrames);
      continue;
    }
    if (counted.size() < 2) {
      finish(InventoryStatus::kTooFewFrames);
      continue;
    }

    std::vector<Sighting> kept;
    if (options.use_dbscan) {
      const Clock::time_point t0 = Clock::now();
      std::vector<Eigen::Vector3d> positions;
      positions.reserve(counted.size());
      for (const Sighting& s : counted) positions.push_back(result.frames[s.frame].pose.drone_position);
      const DbscanResult clusters = Dbscan(positions, dbscan_options);
      const int largest = LargestCluster(clusters);
      estimate.clusters = clusters.num_clusters;
      for (size_t k = 0; k < counted.size(); ++k) {
        FrameCodeEstimate& code = result.frames[counted[k].frame].codes[counted[k].entry];
        code.label = clusters.labels[k];
        if (largest != kDbscanNoise && clusters.labels[k] == largest) kept.push_back(counted[k]);
      }
      dbscan_ms += Ms(t0, Clock::now());
      if (largest == kDbscanNoise) {
        finish(InventoryStatus::kNoCluster);
        continue;
      }
    } else {
      kept = counted;
    }
    estimate.frames_used = static_cast<int>(kept.size());
    if (kept.size() < 2) {
      finish(InventoryStatus::kTooFewFrames);
      continue;
    }

    const Clock::time_point t0 = Clock::now();
    std::vector<Ray> rays;
    std::vector<Sighting> kept_rays;
    std::vector<Eigen::Vector3d> kept_rays_camera;
    rays.reserve(kept.size());
    for (const Sighting& s : kept) {
      const FramePose& pose = result.frames[s.frame].pose;
      const Eigen::Vector3d ray_camera = CodeCentreRay(camera, frames[s.frame].codes[s.code], options.keypoints);
      Ray ray;
      ray.origin = pose.drone_position;
      ray.direction = (pose.T_world_camera.linear() * ray_camera).normalized();
      if (!ray.direction.allFinite() || !ray.origin.allFinite()) continue;  // a non-finite centre
      rays.push_back(ray);
      kept_rays.push_back(s);
      kept_rays_camera.push_back(ray_camera);
      result.frames[s.frame].codes[s.entry].kept = true;
    }
    estimate.frames_used = static_cast<int>(rays.size());
    if (options.position == PositionMethod::kPairwise) {
      const TriangulationResult triangulated = TriangulateRays(rays, triangulation_options);
      triangulation_ms += Ms(t0, Clock::now());
      estimate.pairs_used = triangulated.pairs_used;
      if (!triangulated.valid) {
        finish(InventoryStatus::kDegenerate);
        continue;
      }
      estimate.position = triangulated.position;
      finish(InventoryStatus::kOk);
      continue;
    }
    const RayLeastSquaresResult nearest = NearestPointToRays(rays);
    if (!nearest.valid) {
      triangulation_ms += Ms(t0, Clock::now());
      finish(InventoryStatus::kDegenerate);
      continue;
    }
    estimate.position = nearest.position;
    estimate.covariance = nearest.covariance;
    estimate.has_covariance = true;
    if (options.position == PositionMethod::kReprojection) {
      ReprojectionPositionOptions reprojection_options;
      if (options.reprojection_consensus) reprojection_options.consensus_chi2 = 13.82;
      std::vector<CodeRange> ranges(options.fuse_code_pose ? kept_rays.size() : 0);
      ParallelFor(ranges.size(), options.num_threads, [&](size_t k) {
        ranges[k] = OwnRange(frames[kept_rays[k].frame].codes[kept_rays[k].code], camera, options);
      });
      std::vector<PositionObservation> observations;
      observations.reserve(kept_rays.size());
      for (size_t k = 0; k < kept_rays.size(); ++k) {
        const Sighting& s = kept_rays[k];
        const FramePose& pose = result.frames[s.frame].pose;
        PositionObservation o;
        o.T_camera_world = pose.T_world_camera.inverse(Eigen::Isometry);
        o.T_marker_world = pose.T_world_marker.inverse(Eigen::Isometry);
        o.pixel = camera.Project(kept_rays_camera[k]);  // the undistorted fit's centre, back in raw pixels
        if (pose.has_covariance) o.pose_covariance = pose.covariance;
        o.timestamp_s = frames[s.frame].timestamp_s;
        if (options.fuse_code_pose) {
          o.range_m = ranges[k].range_m;
          o.range_sigma_m = ranges[k].sigma_m;
        }
        observations.push_back(o);
      }
      const ReprojectionPositionResult reprojected =
          EstimatePositionByReprojection(observations, camera, nearest.position, reprojection_options);
      // When the solve fails (too few frames in front of the camera), the ray estimate stands.
      if (reprojected.valid) {
        estimate.position = reprojected.position;
        estimate.covariance = reprojected.covariance;
        estimate.frames_used -= reprojected.rejected;
      }
    }
    triangulation_ms += Ms(t0, Clock::now());
    finish(InventoryStatus::kOk);
  }

  const Clock::time_point end = Clock::now();
  result.timings.pose_ms = Ms(start, posed);
  result.timings.disambiguation_ms = Ms(posed, disambiguated);
  result.timings.refinement_ms = Ms(disambiguated, refined_at);
  result.timings.dbscan_ms = dbscan_ms;
  result.timings.triangulation_ms = triangulation_ms;
  result.timings.total_ms = Ms(start, end);
  return result;
}

}  // namespace yardstick
