// Back-half time (detections -> positions) for one inventory code seen with the ground code in
// 50, 250, 1,000 and 5,000 frames, and the pair loop alone (5,000 rays = 12.5 M pairs) at 1 and
// 2 threads. Synthetic detections: the paper_yard orbit over a 60 degree arc, exact projections;
// for `best_calibrated` every code also carries pattern points (0.15 px noise) and the camera is
// supplied 3% off, so --method best self-calibrates (on its 500 keyframe views) as on real video;
// `best_rolling_shutter` is that with a 27 ms rolling shutter (paper_field's) and the readout
// given (--readout 0.027: the arc is the same for every frame count, so the slow flights of many
// frames barely move during a readout and their calibrated one is not told from zero).
// Usage: estimate_bench [REPEATS]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "core/pose.h"
#include "estimator/position/triangulation.h"
#include "estimator/position_estimator.h"
#include "tests/support/synthetic_detections.h"

using namespace yardstick;
using Clock = std::chrono::steady_clock;

namespace {

double Ms(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::max(1, std::atoi(argv[1])) : 5;
  for (const char* method : {"paper", "rays", "best", "best_calibrated", "best_rolling_shutter"}) {
    const bool rolling_shutter = std::string(method) == "best_rolling_shutter";
    const bool calibrated = std::string(method) == "best_calibrated" || rolling_shutter;
    std::printf("back half, one code, method %s (pnp ippe, keypoints %s, DBSCAN 0.2/3)\n", method,
                calibrated ? "patterns" : "quad");
    std::printf("%8s %10s %10s %10s %10s %10s %12s %10s %12s\n", "frames", "pairs", "pose_ms", "calib_ms", "refine_ms",
                "dbscan_ms", "position_ms", "total_ms", "error_m");
    for (int n : {50, 250, 1000, 5000}) {
      testing::SyntheticScene scene;
      scene.T_world_camera = testing::OrbitPoses(n, 0.8, 1.3, -30.0, 60.0, 1.6);
      scene.inventory = {{"YS1:I:BENCH", Eigen::Vector3d(-2.2, 0.0, 0.8)}};
      if (rolling_shutter) scene.readout_s = 0.027;
      DetectionsHeader header = testing::SyntheticHeader(scene);
      std::vector<FrameDetections> frames = testing::SyntheticDetections(scene);
      if (calibrated) {
        std::mt19937_64 noise(3);
        for (size_t f = 0; f < frames.size(); ++f) {
          for (CodeDetection& code : frames[f].codes) {
            const Pose T_world_marker = code.payload == scene.inventory[0].payload
                                            ? testing::InventoryMarkerPose(scene.inventory[0].position)
                                            : GroundMarkerPose(scene.ground);
            testing::AddPatternPointsInFrame(scene, f, T_world_marker, 0.2, 0.15, noise, code);
          }
        }
        header.camera.fx *= 1.03;
        header.camera.fy *= 1.03;
      }
      EstimatorOptions options;
      if (std::string(method) == "rays") options.position = PositionMethod::kRays;
      if (std::string(method) == "best") {
        ApplyMethodPreset("best", options);
        options.keypoints = KeypointSet::kQuad;  // these synthetic codes carry no pattern points
      }
      if (calibrated) ApplyMethodPreset("best", options);
      if (rolling_shutter) options.rolling_shutter_readout_s = scene.readout_s;
      EstimateResult best;
      double best_total = 1e300;
      for (int r = 0; r < repeats; ++r) {
        const Clock::time_point t0 = Clock::now();
        EstimateResult result = EstimatePositions(header, frames, options);
        const double total = Ms(t0, Clock::now());
        if (total < best_total) {
          best_total = total;
          best = std::move(result);
        }
      }
      const InventoryEstimate& e = best.inventory.at(0);
      std::printf("%8d %10lld %10.2f %10.2f %10.2f %10.2f %12.2f %10.2f %12.3g   (%s, %d frames used)\n", n,
                  static_cast<long long>(e.pairs_used), best.timings.pose_ms + best.timings.disambiguation_ms,
                  best.timings.calibration_ms, best.timings.refinement_ms, best.timings.dbscan_ms,
                  best.timings.triangulation_ms, best_total, (e.position - scene.inventory[0].position).norm(),
                  std::string(ToString(e.status)).c_str(), e.frames_used);
    }
  }

  // The pair loop alone on 5,000 random rays.
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<Ray> rays(5000);
  for (Ray& ray : rays) {
    ray.origin = Eigen::Vector3d(g(rng), g(rng), 1.3 + 0.1 * g(rng));
    ray.direction =
        (Eigen::Vector3d(-2.2, 0, 0.8) - ray.origin + 0.01 * Eigen::Vector3d(g(rng), g(rng), g(rng))).normalized();
  }
  for (int threads : {1, 2}) {
    TriangulationOptions options;
    options.num_threads = threads;
    double best = 1e300;
    TriangulationResult result;
    for (int r = 0; r < repeats; ++r) {
      const Clock::time_point t0 = Clock::now();
      result = TriangulateRays(rays, options);
      best = std::min(best, Ms(t0, Clock::now()));
    }
    std::printf("pair loop: 5000 rays, %lld pairs, %d thread(s): %.1f ms (%.2f ns/pair)\n",
                static_cast<long long>(result.pairs_used), threads, best, best * 1e6 / result.pairs_used);
  }
  return 0;
}
