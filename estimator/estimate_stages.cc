#include "estimator/estimate_stages.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include "core/parallel_for.h"
#include "estimator/pose/pose_ambiguity.h"
#include "estimator/pose/pose_refinement.h"
#include "estimator/pose/rolling_shutter.h"
#include "estimator/position/code_centre.h"
#include "estimator/position/dbscan.h"
#include "estimator/position/ray_least_squares.h"
#include "estimator/position/reprojection_position.h"
#include "estimator/position/triangulation.h"

namespace yardstick {

namespace {

using Clock = std::chrono::steady_clock;
double Ms(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

}  // namespace

PosedFrames PoseFrames(const std::vector<FrameDetections>& detections, const CameraModel& camera,
                       const EstimatorOptions& options) {
  PosedFrames posed;
  posed.frames.resize(detections.size());
  posed.classified.resize(detections.size());
  const std::set<std::string>& rejected = options.references.rejected_payloads;
  ParallelFor(detections.size(), options.num_threads, [&](size_t f) {
    posed.classified[f] = ClassifyCodes(detections[f]);
    std::erase_if(posed.classified[f].ground, [&](const ClassifiedCodes::Ground& g) {
      return rejected.count(detections[f].codes[g.code].payload) > 0;
    });
    posed.frames[f].pose =
        EstimateFramePose(detections[f], posed.classified[f], camera, options.keypoints, options.pnp,
                          options.disambiguate_pose || options.keep_pose_alternatives, options.references);
  });
  for (size_t f = 0; f < detections.size(); ++f) {
    FrameEstimate& out = posed.frames[f];
    out.frame_index = detections[f].frame_index;
    const ClassifiedCodes& codes = posed.classified[f];
    out.outside_schema = codes.outside_schema;
    out.mirrored = codes.mirrored;
    posed.payloads_outside_schema += codes.outside_schema;
    posed.mirrored_codes += codes.mirrored;
    posed.duplicate_detections += codes.duplicates;
    const bool counted = out.pose.status == FramePoseStatus::kOk;
    posed.frames_with_pose += counted;
    for (const ClassifiedCodes::Inventory& inventory : codes.inventory) {
      FrameCodeEstimate code;
      code.payload = inventory.payload;
      code.counted = counted;
      const auto [it, first_sighting] = posed.sightings.try_emplace(inventory.payload);
      if (first_sighting) it->second.item = inventory.item;
      it->second.seen.push_back({static_cast<int>(f), static_cast<int>(out.codes.size()), inventory.code});
      out.codes.push_back(std::move(code));
    }
  }
  return posed;
}

namespace {

// The camera's angular and linear velocity at frame f in its own frame, from the posed frames
// beside it; false when neither neighbour is posed.
bool CameraMotion(const std::vector<FrameDetections>& detections, const std::vector<FrameEstimate>& frames, size_t f,
                  Eigen::Vector3d* angular, Eigen::Vector3d* linear) {
  auto posed = [&](size_t i) { return i < frames.size() && frames[i].pose.status == FramePoseStatus::kOk; };
  const size_t a = f > 0 && posed(f - 1) ? f - 1 : f;
  const size_t b = posed(f + 1) ? f + 1 : f;
  const double dt = detections[b].timestamp_s - detections[a].timestamp_s;
  if (a == b || !posed(a) || !posed(b) || !(dt > 0.0)) return false;
  const Pose& Ta = frames[a].pose.T_world_camera;
  const Pose& Tb = frames[b].pose.T_world_camera;
  const Eigen::AngleAxisd rotation(Eigen::Matrix3d(Ta.linear().transpose() * Tb.linear()));
  *angular = rotation.angle() * rotation.axis() / dt;
  *linear = frames[f].pose.T_world_camera.linear().transpose() * (Tb.translation() - Ta.translation()) / dt;
  return angular->allFinite() && linear->allFinite();
}

}  // namespace

std::vector<CalibrationView> CalibrationViews(const std::vector<FrameDetections>& detections, const PosedFrames& posed,
                                              const EstimatorOptions& options) {
  const std::vector<ClassifiedCodes>& classified = posed.classified;
  // One sheet per payload, numbered in payload order (deterministic, whatever the frame order).
  std::map<std::string, int> sheet_of;
  for (size_t f = 0; f < detections.size(); ++f) {
    for (const ClassifiedCodes::Ground& g : classified[f].ground)
      sheet_of.emplace(detections[f].codes[g.code].payload, 0);
    for (const ClassifiedCodes::Inventory& i : classified[f].inventory) sheet_of.emplace(i.payload, 0);
  }
  int next_sheet = 0;
  for (auto& [payload, sheet] : sheet_of) sheet = next_sheet++;
  std::vector<CalibrationView> views;
  for (size_t f = 0; f < detections.size(); ++f) {
    Eigen::Vector3d angular = Eigen::Vector3d::Zero(), linear = Eigen::Vector3d::Zero();
    if (!CameraMotion(detections, posed.frames, f, &angular, &linear)) angular = linear = Eigen::Vector3d::Zero();
    std::vector<std::pair<int, double>> codes;  // (detection index, side in metres)
    for (const ClassifiedCodes::Ground& g : classified[f].ground)
      codes.emplace_back(g.code, g.payload.side_mm / 1000.0);
    for (const ClassifiedCodes::Inventory& i : classified[f].inventory)
      codes.emplace_back(i.code, options.inventory_side_m);
    std::sort(codes.begin(), codes.end());
    for (const auto& [code, side_m] : codes) {
      const CodeDetection& detection = detections[f].codes[code];
      if (detection.pattern_points.empty()) continue;
      Correspondences points = KeypointCorrespondences(detection, KeypointSet::kPatterns, side_m);
      CalibrationView view;
      view.frame_index = detections[f].frame_index;
      view.object = std::move(points.object);
      view.image = std::move(points.image);
      view.sheet = sheet_of.at(detection.payload);
      view.angular_velocity = angular;
      view.linear_velocity = linear;
      views.push_back(std::move(view));
    }
  }
  return views;
}

void SetRollingShutterMotion(const std::vector<FrameDetections>& detections, double readout_s, int image_height,
                             std::vector<FrameEstimate>& frames) {
  std::vector<RollingShutterMotion> motions(frames.size());
  for (size_t f = 0; f < frames.size(); ++f) {
    RollingShutterMotion& m = motions[f];
    if (frames[f].pose.status != FramePoseStatus::kOk ||
        !CameraMotion(detections, frames, f, &m.angular_velocity, &m.linear_velocity))
      continue;
    m.readout_s = readout_s;
    m.image_height = image_height;
  }
  for (size_t f = 0; f < frames.size(); ++f) frames[f].pose.rolling_shutter = motions[f];
}

DisambiguationCounts DisambiguatePoses(std::vector<FrameEstimate>& frames) {
  DisambiguationCounts counts;
  std::vector<PoseChoiceFrame> choice_frames(frames.size());
  for (size_t f = 0; f < frames.size(); ++f) {
    const FramePose& pose = frames[f].pose;
    PoseChoiceFrame& c = choice_frames[f];
    c.frame_index = frames[f].frame_index;
    if (pose.status != FramePoseStatus::kOk) continue;
    c.correspondences = pose.correspondences;
    c.T_world_camera.push_back(pose.T_world_camera);
    c.rms_px.push_back(pose.rms_reprojection_px);
    if (pose.has_alternative) {
      c.T_world_camera.push_back(pose.T_world_camera_alternative);
      c.rms_px.push_back(pose.rms_alternative_px);
      ++counts.frames_with_alternative;
    }
  }
  const std::vector<int> chosen = ChoosePoseSolutions(choice_frames, PoseAmbiguityOptions{});
  for (size_t f = 0; f < frames.size(); ++f) {
    if (chosen[f] == 1) {
      SwapWithAlternative(frames[f].pose);
      ++counts.alternatives_chosen;
    }
  }
  return counts;
}

double RefinePoses(const std::vector<FrameDetections>& detections, const std::vector<ClassifiedCodes>& classified,
                   const CameraModel& camera, PnpMethod pnp_used, const EstimatorOptions& options,
                   std::vector<FrameEstimate>& frames) {
  PoseRefinementOptions refine;
  refine.max_iterations = options.refine_pose ? 20 : 0;
  std::vector<PoseRefinement> refined(frames.size());
  double chi2 = 0.0;
  int64_t dof = 0;
  // Frames are independent: refined on all threads; the pooled chi-square is summed in order.
  ParallelFor(frames.size(), options.num_threads, [&](size_t f) {
    FramePose& pose = frames[f].pose;
    if (pose.status != FramePoseStatus::kOk) return;
    size_t primary = 0;
    for (size_t g = 0; g < classified[f].ground.size(); ++g) {
      if (classified[f].ground[g].code == pose.ground_code) primary = g;
    }
    // The points the pose was solved from (gated, every reference code with --all-references).
    const Correspondences points = ReferenceCorrespondences(detections[f], classified[f], primary, camera,
                                                            options.keypoints, pnp_used, options.references);
    refined[f] =
        RefineMarkerPose(points.object, points.image, camera, pose.T_camera_marker, refine, pose.rolling_shutter);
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
  for (size_t f = 0; f < frames.size(); ++f) {
    if (frames[f].pose.status != FramePoseStatus::kOk || !refined[f].ok) continue;
    chi2 += refined[f].chi2_px2;
    dof += refined[f].dof;
  }
  const double sigma2 = dof > 0 ? chi2 / static_cast<double>(dof) : 0.0;
  for (size_t f = 0; f < frames.size(); ++f) {
    FramePose& pose = frames[f].pose;
    if (pose.status != FramePoseStatus::kOk || !refined[f].ok || !(sigma2 > 0.0)) continue;
    pose.has_covariance = true;
    pose.covariance = sigma2 * refined[f].information_inverse;
  }
  return std::sqrt(sigma2);
}

ReadoutFit EstimateReadoutFromPoses(const std::vector<FrameDetections>& detections,
                                    const std::vector<ClassifiedCodes>& classified, const CameraModel& camera,
                                    PnpMethod pnp_used, const EstimatorOptions& options,
                                    const std::vector<FrameEstimate>& frames) {
  ReadoutFit fit;
  std::vector<double> intervals;
  int64_t dof = 0;
  for (size_t f = 0; f < frames.size(); ++f) {
    if (frames[f].pose.status == FramePoseStatus::kOk) dof += std::max(0, 2 * frames[f].pose.correspondences - 6);
    if (f > 0) intervals.push_back(detections[f].timestamp_s - detections[f - 1].timestamp_s);
  }
  if (dof <= 0 || intervals.empty()) return fit;
  std::nth_element(intervals.begin(), intervals.begin() + intervals.size() / 2, intervals.end());
  const double max_readout_s = std::min(0.06, intervals[intervals.size() / 2]);
  if (!(max_readout_s > 0.0)) return fit;
  EstimatorOptions refine = options;
  refine.refine_pose = true;
  // The pooled pixel variance of the poses refined under a readout.
  auto variance = [&](double readout_s) {
    std::vector<FrameEstimate> trial = frames;
    if (readout_s > 0.0) SetRollingShutterMotion(detections, readout_s, camera.height, trial);
    const double sigma = RefinePoses(detections, classified, camera, pnp_used, refine, trial);
    return sigma * sigma;
  };
  constexpr double kStepS = 0.005;
  std::vector<double> grid, cost;
  for (double r = 0.0; r <= max_readout_s + 1e-12; r += kStepS) {
    grid.push_back(r);
    cost.push_back(variance(r));
  }
  const size_t best = std::min_element(cost.begin(), cost.end()) - cost.begin();
  if (!(cost[best] > 0.0)) return fit;
  fit.ok = true;
  fit.readout_s = grid[best];
  if (best == 0 || best + 1 == grid.size()) {
    fit.sd_s = kStepS;  // at an end of the grid: no curvature to read
    return fit;
  }
  // Parabola through the three: vertex and curvature (per s^2).
  const double c0 = cost[best - 1], c1 = cost[best], c2 = cost[best + 1];
  const double curvature = (c0 - 2.0 * c1 + c2) / (kStepS * kStepS);
  if (!(curvature > 0.0)) {
    fit.sd_s = kStepS;
    return fit;
  }
  fit.readout_s = grid[best] + 0.5 * kStepS * (c0 - c2) / (c0 - 2.0 * c1 + c2);
  // dof (s^2(r) - s^2_min) / s^2_min = 1 at one sd, with s^2(r) = s^2_min + (curvature / 2) dr^2.
  fit.sd_s = std::sqrt(2.0 * c1 / (static_cast<double>(dof) * curvature));
  return fit;
}

namespace {

// The sightings in the largest DBSCAN cluster of their drone positions (none when every
// position is noise); each sighting's label goes into `frames`.
struct Clustered {
  std::vector<Sighting> kept;
  int clusters = 0;
  bool all_noise = false;
};

Clustered LargestClusterOfDronePositions(const std::vector<Sighting>& counted, const EstimatorOptions& options,
                                         std::vector<FrameEstimate>& frames) {
  DbscanOptions dbscan_options;
  dbscan_options.eps = options.dbscan_eps;
  dbscan_options.min_pts = options.dbscan_min_pts;
  std::vector<Eigen::Vector3d> positions;
  positions.reserve(counted.size());
  for (const Sighting& s : counted) positions.push_back(frames[s.frame].pose.drone_position);
  const DbscanResult clusters = Dbscan(positions, dbscan_options);
  const int largest = LargestCluster(clusters);
  Clustered out;
  out.clusters = clusters.num_clusters;
  out.all_noise = largest == kDbscanNoise;
  for (size_t k = 0; k < counted.size(); ++k) {
    FrameCodeEstimate& code = frames[counted[k].frame].codes[counted[k].entry];
    code.label = clusters.labels[k];
    if (largest != kDbscanNoise && clusters.labels[k] == largest) out.kept.push_back(counted[k]);
  }
  return out;
}

// The camera's pose when the row of the code's centre (the ray `ray_camera`) was exposed: the
// frame's pose under a global shutter.
Pose CentreTimePose(const FramePose& pose, const CameraModel& camera, const Eigen::Vector3d& ray_camera) {
  if (!pose.rolling_shutter.active()) return pose.T_world_camera;
  const double dt = pose.rolling_shutter.RowTime(camera.Project(ray_camera).y());
  return CameraPoseAtTime(pose.T_world_camera, pose.rolling_shutter, dt);
}

// World rays from each kept sighting's drone position through the code's centre; a sighting
// whose ray is not finite is left out, the others are marked kept in `frames`.
struct CodeRays {
  std::vector<Ray> rays;
  std::vector<Sighting> sightings;              // per ray
  std::vector<Eigen::Vector3d> rays_in_camera;  // per ray, not normalised
};

CodeRays RaysThroughTheCentre(const std::vector<Sighting>& kept, const std::vector<FrameDetections>& detections,
                              const CameraModel& camera, KeypointSet keypoints, std::vector<FrameEstimate>& frames) {
  CodeRays out;
  out.rays.reserve(kept.size());
  for (const Sighting& s : kept) {
    const FramePose& pose = frames[s.frame].pose;
    const Eigen::Vector3d ray_camera = CodeCentreRay(camera, detections[s.frame].codes[s.code], keypoints);
    const Pose T_world_camera = CentreTimePose(pose, camera, ray_camera);
    Ray ray;
    ray.origin = T_world_camera.translation();
    ray.direction = (T_world_camera.linear() * ray_camera).normalized();
    if (!ray.direction.allFinite() || !ray.origin.allFinite()) continue;  // a non-finite centre
    out.rays.push_back(ray);
    out.sightings.push_back(s);
    out.rays_in_camera.push_back(ray_camera);
    frames[s.frame].codes[s.entry].kept = true;
  }
  return out;
}

struct CodeRange {
  double range_m = 0.0;
  double sigma_m = 0.0;  // 0: none
};

// Camera-to-centre distance of an inventory code from its own PnP (IPPE, then Ceres), with the
// standard deviation of that distance from the refinement's covariance scaled by the code's own
// residual variance (the solver calibrates it further: range_variance_scale).
// With a rolling shutter, the code's pose is the camera's at the frame time and the distance
// is from where the camera was at the centre's row time `centre_dt_s` (the ray's origin).
CodeRange OwnRange(const CodeDetection& code, const CameraModel& camera, const EstimatorOptions& options,
                   const RollingShutterMotion& rolling_shutter, double centre_dt_s) {
  CodeRange out;
  const Correspondences points = KeypointCorrespondences(code, options.keypoints, options.inventory_side_m);
  const PnpResult pnp = SolveMarkerPose(points.object, points.image, camera, PnpMethod::kIppe);
  if (pnp.status != PnpStatus::kOk) return out;
  const PoseRefinement refined =
      RefineMarkerPose(points.object, points.image, camera, pnp.T_camera_marker, {}, rolling_shutter);
  if (!refined.ok || refined.dof <= 0) return out;
  const Eigen::Vector3d t = PointAtTime(rolling_shutter, refined.T_camera_marker.translation(), centre_dt_s);
  const Eigen::Vector3d u = t.normalized();
  const double sigma2_px = std::max(refined.chi2_px2 / refined.dof, 1e-4);
  const double variance = sigma2_px * u.dot(refined.information_inverse.block<3, 3>(3, 3) * u);
  if (!(variance > 0.0) || !std::isfinite(variance) || !t.allFinite()) return out;
  out.range_m = t.norm();
  out.sigma_m = std::sqrt(variance);
  return out;
}

// --position reprojection: the centre's reprojection error over the frames of `rays`, from the
// ray estimate, with each pose's covariance and (--fuse-code-pose) the code's own range.
ReprojectionPositionResult ReprojectedPosition(const CodeRays& rays, const Eigen::Vector3d& initial_position,
                                               const std::vector<FrameDetections>& detections,
                                               const CameraModel& camera, const EstimatorOptions& options,
                                               const std::vector<FrameEstimate>& frames) {
  ReprojectionPositionOptions reprojection_options;
  if (options.reprojection_consensus) reprojection_options.consensus_chi2 = 13.82;
  std::vector<CodeRange> ranges(options.fuse_code_pose ? rays.sightings.size() : 0);
  auto centre_dt = [&](size_t k) {
    const RollingShutterMotion& motion = frames[rays.sightings[k].frame].pose.rolling_shutter;
    return motion.RowTime(camera.Project(rays.rays_in_camera[k]).y());
  };
  ParallelFor(ranges.size(), options.num_threads, [&](size_t k) {
    const Sighting& s = rays.sightings[k];
    ranges[k] = OwnRange(detections[s.frame].codes[s.code], camera, options, frames[s.frame].pose.rolling_shutter,
                         centre_dt(k));
  });
  std::vector<PositionObservation> observations;
  observations.reserve(rays.sightings.size());
  for (size_t k = 0; k < rays.sightings.size(); ++k) {
    const Sighting& s = rays.sightings[k];
    const FramePose& pose = frames[s.frame].pose;
    PositionObservation o;
    // The camera when the centre's row was exposed (the frame's pose under a global shutter);
    // T_camera_world = T_camera_marker T_marker_world keeps holding with T_marker_world as is.
    o.T_camera_world =
        CameraPoseAtTime(pose.T_world_camera, pose.rolling_shutter, centre_dt(k)).inverse(Eigen::Isometry);
    o.T_marker_world = pose.T_world_marker.inverse(Eigen::Isometry);
    o.pixel = camera.Project(rays.rays_in_camera[k]);  // the undistorted fit's centre, back in raw pixels
    if (pose.has_covariance) o.pose_covariance = pose.covariance;
    o.timestamp_s = detections[s.frame].timestamp_s;
    if (options.fuse_code_pose) {
      o.range_m = ranges[k].range_m;
      o.range_sigma_m = ranges[k].sigma_m;
    }
    observations.push_back(o);
  }
  return EstimatePositionByReprojection(observations, camera, initial_position, reprojection_options);
}

// The position from the rays by options.position; the status is kOk or kDegenerate.
InventoryStatus PositionFromRays(const CodeRays& rays, const std::vector<FrameDetections>& detections,
                                 const CameraModel& camera, const EstimatorOptions& options,
                                 const std::vector<FrameEstimate>& frames, InventoryEstimate& estimate) {
  if (options.position == PositionMethod::kPairwise) {
    TriangulationOptions triangulation_options;
    triangulation_options.weighted = options.use_correction;
    triangulation_options.min_sin_angle = options.min_sin_angle;
    triangulation_options.min_baseline_m = options.min_baseline_m;
    triangulation_options.num_threads = options.num_threads;
    const TriangulationResult triangulated = TriangulateRays(rays.rays, triangulation_options);
    estimate.pairs_used = triangulated.pairs_used;
    if (!triangulated.valid) return InventoryStatus::kDegenerate;
    estimate.position = triangulated.position;
    return InventoryStatus::kOk;
  }
  const RayLeastSquaresResult nearest = NearestPointToRays(rays.rays);
  if (!nearest.valid) return InventoryStatus::kDegenerate;
  estimate.position = nearest.position;
  estimate.covariance = nearest.covariance;
  estimate.has_covariance = true;
  if (options.position == PositionMethod::kReprojection) {
    const ReprojectionPositionResult reprojected =
        ReprojectedPosition(rays, nearest.position, detections, camera, options, frames);
    // When the solve fails (too few frames in front of the camera), the ray estimate stands.
    if (reprojected.valid) {
      estimate.position = reprojected.position;
      estimate.covariance = reprojected.covariance;
      estimate.frames_used -= reprojected.rejected;
    }
  }
  return InventoryStatus::kOk;
}

}  // namespace

InventoryEstimate LocateCode(const std::string& payload, const CodeSightings& sightings,
                             const std::vector<FrameDetections>& detections, const CameraModel& camera,
                             const EstimatorOptions& options, std::vector<FrameEstimate>& frames,
                             EstimateTimings& timings) {
  InventoryEstimate estimate;
  estimate.payload = payload;
  estimate.item = sightings.item;
  estimate.frames_seen = static_cast<int>(sightings.seen.size());
  std::vector<Sighting> counted;
  for (const Sighting& s : sightings.seen) {
    if (frames[s.frame].pose.status == FramePoseStatus::kOk) counted.push_back(s);
  }
  estimate.frames_counted = static_cast<int>(counted.size());
  auto finish = [&](InventoryStatus status) {
    estimate.status = status;
    return estimate;
  };
  if (counted.empty()) return finish(InventoryStatus::kNoGroundFrames);
  if (counted.size() < 2) return finish(InventoryStatus::kTooFewFrames);

  std::vector<Sighting> kept;
  if (options.use_dbscan) {
    const Clock::time_point t0 = Clock::now();
    Clustered clustered = LargestClusterOfDronePositions(counted, options, frames);
    estimate.clusters = clustered.clusters;
    timings.dbscan_ms += Ms(t0, Clock::now());
    if (clustered.all_noise) return finish(InventoryStatus::kNoCluster);
    kept = std::move(clustered.kept);
  } else {
    kept = counted;
  }
  estimate.frames_used = static_cast<int>(kept.size());
  if (kept.size() < 2) return finish(InventoryStatus::kTooFewFrames);

  const Clock::time_point t0 = Clock::now();
  const CodeRays rays = RaysThroughTheCentre(kept, detections, camera, options.keypoints, frames);
  estimate.frames_used = static_cast<int>(rays.rays.size());
  const InventoryStatus status = PositionFromRays(rays, detections, camera, options, frames, estimate);
  timings.triangulation_ms += Ms(t0, Clock::now());
  return finish(status);
}

void AddCalibrationCovariance(const std::vector<FrameDetections>& detections, const SelfCalibration& calibration,
                              const EstimatorOptions& options, std::vector<InventoryEstimate>& inventory) {
  if (!calibration.ok()) return;
  const Eigen::LLT<Matrix6d> llt(calibration.covariance);
  if (llt.info() != Eigen::Success) return;
  const Matrix6d L = llt.matrixL();
  EstimatorOptions rays = options;
  rays.position = PositionMethod::kRays;
  rays.refine_pose = false;
  rays.disambiguate_pose = false;
  rays.fuse_code_pose = false;
  rays.reprojection_consensus = false;
  rays.keep_pose_alternatives = false;
  // Positions by the ray solve under a camera: the nominal one and one per column of L.
  auto solve = [&](const CameraModel& camera) {
    PosedFrames again = PoseFrames(detections, camera, rays);
    EstimateTimings unused;
    std::map<std::string, Eigen::Vector3d> positions;
    for (const InventoryEstimate& code : inventory) {
      if (code.status != InventoryStatus::kOk || !code.has_covariance) continue;
      const auto sightings = again.sightings.find(code.payload);
      if (sightings == again.sightings.end()) continue;
      const InventoryEstimate e =
          LocateCode(code.payload, sightings->second, detections, camera, rays, again.frames, unused);
      if (e.status == InventoryStatus::kOk) positions[code.payload] = e.position;
    }
    return positions;
  };
  const std::map<std::string, Eigen::Vector3d> nominal = solve(calibration.camera);
  std::map<std::string, Eigen::Matrix3d> added;
  for (int k = 0; k < 6; ++k) {
    const CameraModel camera = WithIntrinsics(calibration.camera, IntrinsicsVector(calibration.camera) + L.col(k));
    for (const auto& [payload, p] : solve(camera)) {
      const auto base = nominal.find(payload);
      if (base == nominal.end()) continue;
      const Eigen::Vector3d J = p - base->second;
      auto [it, inserted] = added.try_emplace(payload, Eigen::Matrix3d::Zero());
      it->second += J * J.transpose();
    }
  }
  for (InventoryEstimate& code : inventory) {
    const auto it = added.find(code.payload);
    if (it != added.end() && code.status == InventoryStatus::kOk && code.has_covariance && it->second.allFinite())
      code.covariance += it->second;
  }
}

}  // namespace yardstick
