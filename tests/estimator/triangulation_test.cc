#include "estimator/position/triangulation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>
#include <random>

namespace yardstick {
namespace {

Ray MakeRay(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) {
  return {origin, direction.normalized()};
}

TEST(TriangulationTest, PerpendicularSkewLines) {
  // x axis, and the line through (2, -1, 1) along y: closest points (2, 0, 0) and (2, 0, 1).
  const PairMidpoint m = RayPairMidpoint(MakeRay({0, 0, 0}, {1, 0, 0}), MakeRay({2, -1, 1}, {0, 1, 0}), {});
  ASSERT_TRUE(m.valid);
  EXPECT_NEAR((m.midpoint - Eigen::Vector3d(2, 0, 0.5)).norm(), 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(m.sin_angle, 1.0);
}

TEST(TriangulationTest, ThirtyDegreeLinesInParallelPlanes) {
  // Lines in the planes z = 0 and z = 2 whose projections cross at the origin.
  const double c = std::cos(std::numbers::pi / 6), s = std::sin(std::numbers::pi / 6);
  const PairMidpoint m =
      RayPairMidpoint(MakeRay({-3, 0, 0}, {1, 0, 0}), MakeRay(Eigen::Vector3d(2 * c, 2 * s, 2), {c, s, 0}), {});
  ASSERT_TRUE(m.valid);
  EXPECT_NEAR((m.midpoint - Eigen::Vector3d(0, 0, 1)).norm(), 0.0, 1e-14);
  EXPECT_NEAR(m.sin_angle, 0.5, 1e-15);
}

TEST(TriangulationTest, ParallelRaysAndSameOriginAreNoPair) {
  EXPECT_FALSE(RayPairMidpoint(MakeRay({0, 0, 0}, {1, 1, 0}), MakeRay({0, 0, 1}, {1, 1, 0}), {}).valid);
  EXPECT_FALSE(RayPairMidpoint(MakeRay({0, 0, 0}, {1, 1, 0}), MakeRay({0, 0, 1}, {-1, -1, 0}), {}).valid);
  EXPECT_FALSE(RayPairMidpoint(MakeRay({1, 2, 3}, {1, 0, 0}), MakeRay({1, 2, 3}, {0, 1, 0}), {}).valid);
  TriangulationOptions wide;
  wide.min_baseline_m = 0.5;
  EXPECT_FALSE(RayPairMidpoint(MakeRay({0, 0, 0}, {1, 0, 0}), MakeRay({0, 0, 0.4}, {0, 1, 0}), wide).valid);
  EXPECT_TRUE(RayPairMidpoint(MakeRay({0, 0, 0}, {1, 0, 0}), MakeRay({0, 0, 0.6}, {0, 1, 0}), wide).valid);
}

// Three rays at heights 0, 1, 2 whose projections all cross at the origin: pair midpoints
// (0,0,0.5) with sin 1 (x vs y), (0,0,1) with sin 1/2 (x vs 30 deg), (0,0,1.5) with sin(60 deg).
std::vector<Ray> ThreeRays() {
  const double c = std::cos(std::numbers::pi / 6), s = std::sin(std::numbers::pi / 6);
  return {MakeRay({-1, 0, 0}, {1, 0, 0}), MakeRay({0, -1, 1}, {0, 1, 0}), MakeRay({-c, -s, 2}, {c, s, 0})};
}

TEST(TriangulationTest, PlainMeanOfMidpoints) {
  TriangulationOptions options;
  options.weighted = false;
  const TriangulationResult r = TriangulateRays(ThreeRays(), options);
  ASSERT_TRUE(r.valid);
  EXPECT_EQ(r.pairs_used, 3);
  EXPECT_NEAR((r.position - Eigen::Vector3d(0, 0, 1.0)).norm(), 0.0, 1e-14);
  EXPECT_DOUBLE_EQ(r.weight_sum, 3.0);
}

TEST(TriangulationTest, SinWeightedMeanNormalisedToOne) {
  const double w1 = 1.0, w2 = 0.5, w3 = std::sqrt(3.0) / 2;
  const double z = (w1 * 0.5 + w2 * 1.0 + w3 * 1.5) / (w1 + w2 + w3);  // equations 6-8
  const TriangulationResult r = TriangulateRays(ThreeRays(), {});
  ASSERT_TRUE(r.valid);
  EXPECT_EQ(r.pairs_used, 3);
  EXPECT_NEAR(r.weight_sum, w1 + w2 + w3, 1e-15);
  EXPECT_NEAR((r.position - Eigen::Vector3d(0, 0, z)).norm(), 0.0, 1e-14);
}

TEST(TriangulationTest, InvalidPairsAreLeftOutOfTheMean) {
  std::vector<Ray> rays = ThreeRays();
  rays.push_back(MakeRay({-5, 0, 0}, {1, 0, 0}));  // parallel to ray 0 (and collinear)
  rays.push_back(rays[1]);                         // same origin as ray 1
  TriangulationOptions options;
  options.weighted = false;
  const TriangulationResult r = TriangulateRays(rays, options);
  // Valid pairs: the 3 above, ray 3 with rays 1, 2, 4 (3 more), ray 4 with 0, 2 (2 more).
  EXPECT_EQ(r.pairs_used, 8);
  ASSERT_TRUE(r.valid);
  EXPECT_TRUE(r.position.allFinite());
}

TEST(TriangulationTest, DegenerateInputsAreInvalidNotNaN) {
  EXPECT_FALSE(TriangulateRays({}, {}).valid);
  EXPECT_FALSE(TriangulateRays({MakeRay({0, 0, 0}, {1, 0, 0})}, {}).valid);
  std::vector<Ray> parallel;
  for (int i = 0; i < 10; ++i) parallel.push_back(MakeRay({0, 0.1 * i, 0}, {1, 0, 0}));
  const TriangulationResult r = TriangulateRays(parallel, {});
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.pairs_used, 0);
  EXPECT_TRUE(r.position.allFinite());
}

TEST(TriangulationTest, RaysThroughOnePointRecoverIt) {
  const Eigen::Vector3d target(-2.2, 0.3, 0.9);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<Ray> rays;
  for (int i = 0; i < 300; ++i) {
    const Eigen::Vector3d origin(g(rng), g(rng), 1.3 + 0.1 * g(rng));
    rays.push_back(MakeRay(origin, target - origin));
  }
  for (bool weighted : {false, true}) {
    TriangulationOptions options;
    options.weighted = weighted;
    const TriangulationResult r = TriangulateRays(rays, options);
    ASSERT_TRUE(r.valid);
    EXPECT_EQ(r.pairs_used, 300 * 299 / 2);
    EXPECT_LT((r.position - target).norm(), 1e-12);
  }
}

TEST(TriangulationTest, PairLoopMatchesTheSinglePairBitForBit) {
  const Ray a = MakeRay({0.3, -1.2, 1.1}, {-1, 0.2, -0.3});
  const Ray b = MakeRay({-0.4, 0.9, 1.4}, {-1, -0.25, -0.2});
  const PairMidpoint m = RayPairMidpoint(a, b, {});
  const TriangulationResult r = TriangulateRays({a, b}, {});
  ASSERT_TRUE(m.valid && r.valid);
  // One pair: sum w*m / sum w may round once; compare against the same operations.
  const Eigen::Vector3d expected = (m.sin_angle * m.midpoint) / m.sin_angle;
  EXPECT_EQ(std::memcmp(r.position.data(), expected.data(), sizeof(double) * 3), 0);
  TriangulationOptions plain;
  plain.weighted = false;
  const TriangulationResult p = TriangulateRays({a, b}, plain);
  EXPECT_EQ(std::memcmp(p.position.data(), m.midpoint.data(), sizeof(double) * 3), 0);
}

TEST(TriangulationTest, ByteIdenticalForEveryThreadCount) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<Ray> rays;
  for (int i = 0; i < 2500; ++i) {
    rays.push_back(MakeRay({g(rng), g(rng), 1.3 + g(rng)}, {-2.0 + 0.1 * g(rng), 0.1 * g(rng), -0.5 + 0.1 * g(rng)}));
  }
  TriangulationOptions options;
  options.num_threads = 1;
  const TriangulationResult one = TriangulateRays(rays, options);
  for (int threads : {2, 3, 8}) {
    options.num_threads = threads;
    const TriangulationResult r = TriangulateRays(rays, options);
    EXPECT_EQ(r.pairs_used, one.pairs_used);
    EXPECT_EQ(std::memcmp(r.position.data(), one.position.data(), sizeof(double) * 3), 0) << threads;
    EXPECT_EQ(std::memcmp(&r.weight_sum, &one.weight_sum, sizeof(double)), 0) << threads;
  }
}

}  // namespace
}  // namespace yardstick
