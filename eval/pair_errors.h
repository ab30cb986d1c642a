#pragma once

// The data of the paper's Fig. 13: for each located inventory code, every pair of rays its
// triangulation averaged (the rays of the frames the variant kept), with sin of the angle
// between the two rays and the distance of the pair's midpoint from the code's true position.
// Pure: detections, the back half's result and the truth in, samples out.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "estimator/detection.h"
#include "estimator/position_estimator.h"
#include "eval/run_truth.h"

namespace yardstick {

struct PairError {
  int code = 0;              // index into EstimateResult::inventory
  int ray_a = 0, ray_b = 0;  // ray indices among the code's kept frames, in frame order, a < b
  double sin_angle = 0.0;
  double error_m = 0.0;  // |midpoint - true position|
  Eigen::Vector3d midpoint = Eigen::Vector3d::Zero();
};

struct PairErrorOptions {
  // A code with more valid pairs than this keeps a deterministic pseudo-random subset of about
  // this size (a hash of seed, payload and pair decides), so big codes stay plottable.
  int64_t max_pairs_per_code = 4000;
  uint64_t seed = 0;
};

// Over the codes with status ok that have a marker with the same payload in `truth`; codes
// without one are skipped. `result` must come from EstimatePositions(header, frames, options)
// (it rebuilds the rays from the frames marked kept, exactly as the estimator built them).
std::vector<PairError> TriangulationPairErrors(const DetectionsHeader& header,
                                               const std::vector<FrameDetections>& frames, const EstimateResult& result,
                                               const EstimatorOptions& options, const std::vector<TruthMarker>& truth,
                                               const PairErrorOptions& sampling = {});

}  // namespace yardstick
