#include "eval/pair_errors.h"

#include <map>

#include "core/rng.h"
#include "estimator/pose/drone_pose.h"
#include "estimator/position/code_centre.h"
#include "estimator/position/triangulation.h"

namespace yardstick {

std::vector<PairError> TriangulationPairErrors(const DetectionsHeader& header,
                                               const std::vector<FrameDetections>& frames, const EstimateResult& result,
                                               const EstimatorOptions& options, const std::vector<TruthMarker>& truth,
                                               const PairErrorOptions& sampling) {
  std::map<std::string, Eigen::Vector3d> truth_position;
  for (const TruthMarker& m : truth) {
    if (!m.ground) truth_position.emplace(m.payload, m.T_world_marker.translation());
  }
  // The rays of each payload in frame order, built as EstimatePositions builds them: from the
  // drone position along the code's centre pixel turned into the world.
  std::map<std::string, std::vector<Ray>> rays;
  const size_t n_frames = std::min(frames.size(), result.frames.size());
  for (size_t f = 0; f < n_frames; ++f) {
    const FrameEstimate& estimate = result.frames[f];
    if (estimate.pose.status != FramePoseStatus::kOk) continue;
    bool any_kept = false;
    for (const FrameCodeEstimate& code : estimate.codes) any_kept = any_kept || code.kept;
    if (!any_kept) continue;
    const ClassifiedCodes classified = ClassifyCodes(frames[f]);
    for (const FrameCodeEstimate& code : estimate.codes) {
      if (!code.kept) continue;
      for (const ClassifiedCodes::Inventory& inventory : classified.inventory) {
        if (inventory.payload != code.payload) continue;
        const Eigen::Vector3d ray_camera =
            CodeCentreRay(header.camera, frames[f].codes[inventory.code], options.keypoints);
        Ray ray;
        ray.origin = estimate.pose.drone_position;
        ray.direction = (estimate.pose.T_world_camera.linear() * ray_camera).normalized();
        if (ray.direction.allFinite() && ray.origin.allFinite()) rays[code.payload].push_back(ray);
        break;
      }
    }
  }
  TriangulationOptions triangulation;
  triangulation.min_sin_angle = options.min_sin_angle;
  triangulation.min_baseline_m = options.min_baseline_m;
  std::vector<PairError> out;
  for (size_t c = 0; c < result.inventory.size(); ++c) {
    const InventoryEstimate& code = result.inventory[c];
    if (code.status != InventoryStatus::kOk) continue;
    const auto at = truth_position.find(code.payload);
    const auto ray_list = rays.find(code.payload);
    if (at == truth_position.end() || ray_list == rays.end()) continue;
    const std::vector<Ray>& r = ray_list->second;
    const int64_t n = static_cast<int64_t>(r.size());
    const int64_t pairs = n * (n - 1) / 2;
    const bool subsample = sampling.max_pairs_per_code > 0 && pairs > sampling.max_pairs_per_code;
    const uint64_t code_seed = ItemSeed(sampling.seed, code.payload, 0);
    for (int64_t a = 0; a < n; ++a) {
      for (int64_t b = a + 1; b < n; ++b) {
        if (subsample && ItemSeed(code_seed, "pair", static_cast<uint64_t>(a * n + b)) % static_cast<uint64_t>(pairs) >=
                             static_cast<uint64_t>(sampling.max_pairs_per_code)) {
          continue;
        }
        const PairMidpoint pair = RayPairMidpoint(r[a], r[b], triangulation);
        if (!pair.valid) continue;
        PairError e;
        e.code = static_cast<int>(c);
        e.ray_a = static_cast<int>(a);
        e.ray_b = static_cast<int>(b);
        e.sin_angle = pair.sin_angle;
        e.midpoint = pair.midpoint;
        e.error_m = (pair.midpoint - at->second).norm();
        out.push_back(e);
      }
    }
  }
  return out;
}

}  // namespace yardstick
