// The Fig. 13 pair data (eval/pair_errors.h) on synthetic detections: every pair reproduces the
// estimator's weighted triangulation, and big codes keep a deterministic subset.
#include "eval/pair_errors.h"

#include <gtest/gtest.h>

#include <map>
#include <string>
#include <vector>

#include "tests/eval/synthetic_flight.h"
#include "tests/support/synthetic_detections.h"

namespace yardstick {
namespace {

using eval_testing::Scene;
using eval_testing::Truth;

struct Flight {
  DetectionsHeader header;
  std::vector<FrameDetections> frames;
  std::vector<TruthMarker> truth;
};

Flight MakeFlight(const testing::SyntheticScene& scene) {
  return {testing::SyntheticHeader(scene), testing::SyntheticDetections(scene), Truth(scene)};
}

TEST(PairErrorsTest, AllPairsReproduceTheWeightedTriangulation) {
  const testing::SyntheticScene scene = Scene(30, 0.3);
  const Flight run = MakeFlight(scene);
  EstimatorOptions options;
  options.keypoints = KeypointSet::kDataZone;
  const EstimateResult result = EstimatePositions(run.header, run.frames, options);
  PairErrorOptions all;
  all.max_pairs_per_code = 0;  // no subsampling
  const std::vector<PairError> pairs = TriangulationPairErrors(run.header, run.frames, result, options, run.truth, all);
  std::map<int, int64_t> count;
  std::map<int, Eigen::Vector3d> weighted;
  std::map<int, double> weights;
  for (const PairError& p : pairs) {
    ++count[p.code];
    if (!weighted.count(p.code)) weighted[p.code] = Eigen::Vector3d::Zero();
    weighted[p.code] += p.sin_angle * p.midpoint;
    weights[p.code] += p.sin_angle;
    EXPECT_GT(p.sin_angle, 0.0);
    EXPECT_LT(p.ray_a, p.ray_b);
    const Eigen::Vector3d truth = scene.inventory[p.code].position;  // inventory sorted by payload: A, B, C
    EXPECT_NEAR(p.error_m, (p.midpoint - truth).norm(), 1e-12);
  }
  ASSERT_EQ(result.inventory.size(), 3u);
  for (int c = 0; c < 3; ++c) {
    const InventoryEstimate& e = result.inventory[c];
    ASSERT_EQ(e.status, InventoryStatus::kOk);
    EXPECT_EQ(count[c], e.pairs_used);
    EXPECT_LT((weighted[c] / weights[c] - e.position).norm(), 1e-9) << e.payload;
  }
}

TEST(PairErrorsTest, BigCodesKeepADeterministicSubset) {
  const testing::SyntheticScene scene = Scene(40, 0.3);  // 780 pairs per code
  const Flight run = MakeFlight(scene);
  EstimatorOptions options;
  const EstimateResult result = EstimatePositions(run.header, run.frames, options);
  PairErrorOptions some;
  some.max_pairs_per_code = 100;
  const std::vector<PairError> a = TriangulationPairErrors(run.header, run.frames, result, options, run.truth, some);
  const std::vector<PairError> b = TriangulationPairErrors(run.header, run.frames, result, options, run.truth, some);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].midpoint, b[i].midpoint);
  std::map<int, int> per_code;
  for (const PairError& p : a) ++per_code[p.code];
  for (int c = 0; c < 3; ++c) {
    EXPECT_GT(per_code[c], 50);
    EXPECT_LT(per_code[c], 170);
  }
  // A code without a marker of its payload in the truth is skipped.
  std::vector<TruthMarker> partial = run.truth;
  partial.pop_back();
  for (const PairError& p : TriangulationPairErrors(run.header, run.frames, result, options, partial, some)) {
    EXPECT_NE(p.code, 2);
  }
}

}  // namespace
}  // namespace yardstick
