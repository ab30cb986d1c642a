#include "estimator/position_estimator.h"

#include <chrono>
#include <cmath>
#include <map>

#include "core/error.h"
#include "estimator/dbscan.h"
#include "estimator/triangulation.h"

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
}

std::string_view VariantName(const EstimatorOptions& options) {
  if (options.use_dbscan) return options.use_correction ? "proposed" : "without_correction";
  return options.use_correction ? "without_dbscan" : "base";
}

std::string_view ToString(InventoryStatus status) {
  switch (status) {
    case InventoryStatus::kOk: return "ok";
    case InventoryStatus::kNoGroundFrames: return "no_ground_frames";
    case InventoryStatus::kTooFewFrames: return "too_few_frames";
    case InventoryStatus::kNoCluster: return "no_cluster";
    case InventoryStatus::kDegenerate: return "degenerate";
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
  for (size_t f = 0; f < frames.size(); ++f) {
    const FrameDetections& frame = frames[f];
    FrameEstimate& out = result.frames[f];
    out.frame_index = frame.frame_index;
    const ClassifiedCodes codes = ClassifyCodes(frame);
    out.outside_schema = codes.outside_schema;
    result.payloads_outside_schema += codes.outside_schema;
    result.duplicate_detections += codes.duplicates;
    out.pose = EstimateFramePose(frame, codes, camera, options.keypoints, options.pnp);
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
    rays.reserve(kept.size());
    for (const Sighting& s : kept) {
      const FramePose& pose = result.frames[s.frame].pose;
      const Eigen::Vector3d ray_camera = camera.PixelToRay(frames[s.frame].codes[s.code].centre);
      Ray ray;
      ray.origin = pose.drone_position;
      ray.direction = (pose.T_world_camera.linear() * ray_camera).normalized();
      if (!ray.direction.allFinite() || !ray.origin.allFinite()) continue;  // a non-finite centre
      rays.push_back(ray);
      result.frames[s.frame].codes[s.entry].kept = true;
    }
    estimate.frames_used = static_cast<int>(rays.size());
    const TriangulationResult triangulated = TriangulateRays(rays, triangulation_options);
    triangulation_ms += Ms(t0, Clock::now());
    estimate.pairs_used = triangulated.pairs_used;
    if (!triangulated.valid) {
      finish(InventoryStatus::kDegenerate);
      continue;
    }
    estimate.position = triangulated.position;
    finish(InventoryStatus::kOk);
  }

  const Clock::time_point end = Clock::now();
  result.timings.pose_ms = Ms(start, posed);
  result.timings.dbscan_ms = dbscan_ms;
  result.timings.triangulation_ms = triangulation_ms;
  result.timings.total_ms = Ms(start, end);
  return result;
}

}  // namespace yardstick
