// The least-squares point nearest to a set of rays (estimator/position/ray_least_squares.h):
// exact on exact rays, as accurate as the pairwise mean, robust to outliers, and a calibrated
// covariance. Seeded.
#include "estimator/position/ray_least_squares.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include "core/error.h"
#include "estimator/position/triangulation.h"

namespace yardstick {
namespace {

constexpr double kChi2_3dof_95 = 7.815;

std::vector<Ray> RaysAt(const Eigen::Vector3d& target, int n, double angle_noise, std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<Ray> rays;
  for (int i = 0; i < n; ++i) {
    const double a = -0.6 + 1.2 * i / std::max(1, n - 1);
    Ray ray;
    ray.origin = Eigen::Vector3d(0.8 * std::cos(a), 0.8 * std::sin(a), 1.3);
    Eigen::Vector3d d = (target - ray.origin).normalized();
    // Perturb perpendicular to d by angle_noise radians per axis.
    const Eigen::Vector3d u = d.unitOrthogonal(), v = d.cross(u);
    d = (d + angle_noise * (g(rng) * u + g(rng) * v)).normalized();
    ray.direction = d;
    rays.push_back(ray);
  }
  return rays;
}

TEST(RayLeastSquaresTest, ExactOnExactRays) {
  std::mt19937_64 rng(1);
  const Eigen::Vector3d target(-2.2, 0.3, 0.8);
  const RayLeastSquaresResult r = NearestPointToRays(RaysAt(target, 50, 0.0, rng));
  ASSERT_TRUE(r.valid);
  EXPECT_LT((r.position - target).norm(), 1e-12);
  EXPECT_LT(r.covariance.norm(), 1e-20);
}

TEST(RayLeastSquaresTest, AgreesWithPairwiseOnNoisyRays) {
  std::mt19937_64 rng(2);
  const Eigen::Vector3d target(-2.2, 0.3, 0.8);
  double ls = 0.0, pairwise = 0.0;
  for (int trial = 0; trial < 50; ++trial) {
    const std::vector<Ray> rays = RaysAt(target, 100, 1e-3, rng);
    const RayLeastSquaresResult r = NearestPointToRays(rays);
    const TriangulationResult t = TriangulateRays(rays, {});
    ASSERT_TRUE(r.valid && t.valid);
    EXPECT_LT((r.position - t.position).norm(), 0.02);
    ls += (r.position - target).norm();
    pairwise += (t.position - target).norm();
  }
  EXPECT_LE(ls, 1.05 * pairwise);  // equal or better accuracy on average
}

TEST(RayLeastSquaresTest, DegenerateAndHuberAgainstOutliers) {
  std::vector<Ray> parallel(5);
  for (int i = 0; i < 5; ++i) parallel[i] = {Eigen::Vector3d(0, i, 0), Eigen::Vector3d::UnitX()};
  EXPECT_FALSE(NearestPointToRays(parallel).valid);
  EXPECT_FALSE(NearestPointToRays({}).valid);
  std::mt19937_64 rng(3);
  const Eigen::Vector3d target(-2.2, 0.3, 0.8);
  std::vector<Ray> rays = RaysAt(target, 60, 5e-4, rng);
  for (int i = 0; i < 6; ++i)
    rays[i * 10].direction = (rays[i * 10].direction + Eigen::Vector3d(0, 0.02, 0)).normalized();
  EXPECT_LT((NearestPointToRays(rays).position - target).norm(), 0.01);
  RayLeastSquaresOptions bad;
  bad.iterations = -1;
  EXPECT_THROW(NearestPointToRays(rays, bad), InputError);
}

// The covariance is calibrated: Monte Carlo over seeded noisy rays, the share of true errors
// inside the 95% ellipsoid lies in a band around 95%.
TEST(RayLeastSquaresTest, CovarianceCoverage) {
  std::mt19937_64 rng(4);
  const Eigen::Vector3d target(-2.2, 0.3, 0.8);
  int inside = 0;
  const int trials = 400;
  for (int trial = 0; trial < trials; ++trial) {
    const RayLeastSquaresResult r = NearestPointToRays(RaysAt(target, 40, 2e-3, rng));
    ASSERT_TRUE(r.valid);
    const Eigen::Vector3d e = r.position - target;
    inside += e.dot(r.covariance.ldlt().solve(e)) <= kChi2_3dof_95;
  }
  const double share = static_cast<double>(inside) / trials;
  EXPECT_GT(share, 0.90);
  EXPECT_LT(share, 0.99);
}

}  // namespace
}  // namespace yardstick
