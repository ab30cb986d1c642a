#include "estimator/position/dbscan.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "core/error.h"
#include "core/option_error.h"
#include "estimator/position_estimator.h"

namespace yardstick {
namespace {

std::vector<Eigen::Vector3d> OnLine(std::initializer_list<double> xs) {
  std::vector<Eigen::Vector3d> points;
  for (double x : xs) points.emplace_back(x, 0.0, 0.0);
  return points;
}

DbscanOptions Options(double eps, int min_pts) {
  DbscanOptions o;
  o.eps = eps;
  o.min_pts = min_pts;
  return o;
}

// The definition, O(n^2), for comparison: scikit-learn's dbscan_inner on full neighbourhoods.
std::vector<int> ReferenceDbscan(const std::vector<Eigen::Vector3d>& p, double eps, int min_pts) {
  const int n = static_cast<int>(p.size());
  std::vector<std::vector<int>> neighbours(n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const Eigen::Vector3d d = p[i] - p[j];
      if (d.x() * d.x() + d.y() * d.y() + d.z() * d.z() <= eps * eps) neighbours[i].push_back(j);
    }
  }
  std::vector<int> labels(n, -1);
  int label = 0;
  for (int i = 0; i < n; ++i) {
    if (labels[i] != -1 || static_cast<int>(neighbours[i].size()) < min_pts) continue;
    std::vector<int> stack{i};
    while (!stack.empty()) {
      const int q = stack.back();
      stack.pop_back();
      if (labels[q] != -1) continue;
      labels[q] = label;
      if (static_cast<int>(neighbours[q].size()) < min_pts) continue;
      for (int v : neighbours[q]) {
        if (labels[v] == -1) stack.push_back(v);
      }
    }
    ++label;
  }
  return labels;
}

TEST(DbscanTest, EmptyInputHasNoCluster) {
  const DbscanResult r = Dbscan({}, Options(0.2, 3));
  EXPECT_EQ(r.num_clusters, 0);
  EXPECT_EQ(LargestCluster(r), kDbscanNoise);
}

TEST(DbscanTest, NeighbourAtExactlyEpsCounts) {
  // Spacing exactly eps (binary-exact values): the middle point has 3 neighbours with itself.
  const DbscanResult r = Dbscan(OnLine({0.0, 0.5, 1.0}), Options(0.5, 3));
  EXPECT_EQ(r.labels, (std::vector<int>{0, 0, 0}));
  EXPECT_EQ(r.core, (std::vector<char>{0, 1, 0}));
}

TEST(DbscanTest, NeighbourJustBeyondEpsDoesNot) {
  const double beyond = std::nextafter(0.5, 1.0);
  const DbscanResult r = Dbscan(OnLine({0.0, beyond, 2 * beyond}), Options(0.5, 3));
  EXPECT_EQ(r.labels, (std::vector<int>{-1, -1, -1}));
  EXPECT_EQ(LargestCluster(r), kDbscanNoise);
}

TEST(DbscanTest, MinPtsCountsThePointItself) {
  // Two points eps apart: each has 2 neighbours including itself.
  EXPECT_EQ(Dbscan(OnLine({0.0, 0.25}), Options(0.25, 2)).labels, (std::vector<int>{0, 0}));
  EXPECT_EQ(Dbscan(OnLine({0.0, 0.25}), Options(0.25, 3)).labels, (std::vector<int>{-1, -1}));
  // minPts 1: every point is core, an isolated point is its own cluster.
  const DbscanResult single = Dbscan(OnLine({0.0, 10.0}), Options(0.25, 1));
  EXPECT_EQ(single.labels, (std::vector<int>{0, 1}));
}

TEST(DbscanTest, ZeroEpsGroupsOnlyDuplicates) {
  const DbscanResult r = Dbscan(OnLine({1.0, 1.0, 1.0, 2.0}), Options(0.0, 3));
  EXPECT_EQ(r.labels, (std::vector<int>{0, 0, 0, -1}));
}

// Two clusters on a line share the border point x = 0 (eps 1, minPts 4): cores at -1 and +1
// each have 4 neighbours, the border point only 3.
TEST(DbscanTest, BorderPointGoesToTheFirstClusterFound) {
  {
    // Cluster A's core (-1) comes first: A is cluster 0 and takes the border point.
    const DbscanResult r = Dbscan(OnLine({-1.0, -2.0, -1.5, 0.0, 1.0, 1.5, 2.0}), Options(1.0, 4));
    EXPECT_EQ(r.labels, (std::vector<int>{0, 0, 0, 0, 1, 1, 1}));
    EXPECT_EQ(r.core[3], 0);
    EXPECT_EQ(r.cluster_sizes, (std::vector<int>{4, 3}));
  }
  {
    // The border point listed first still joins the cluster whose core point comes first (B).
    const DbscanResult r = Dbscan(OnLine({0.0, 1.0, 1.5, 2.0, -1.0, -2.0, -1.5}), Options(1.0, 4));
    EXPECT_EQ(r.labels, (std::vector<int>{0, 0, 0, 0, 1, 1, 1}));
    EXPECT_EQ(r.cluster_sizes, (std::vector<int>{4, 3}));
  }
}

TEST(DbscanTest, LargestClusterTiesGoToTheLowestLabel) {
  // Two clusters of 3 and a noise point.
  const DbscanResult r = Dbscan(OnLine({10.0, 10.1, 10.2, 0.0, 0.1, 0.2, 5.0}), Options(0.15, 2));
  EXPECT_EQ(r.num_clusters, 2);
  EXPECT_EQ(r.labels[6], kDbscanNoise);
  EXPECT_EQ(LargestCluster(r), 0);
  // A larger second cluster wins.
  const DbscanResult r2 = Dbscan(OnLine({10.0, 10.1, 0.0, 0.1, 0.2}), Options(0.15, 2));
  EXPECT_EQ(r2.labels, (std::vector<int>{0, 0, 1, 1, 1}));
  EXPECT_EQ(LargestCluster(r2), 1);
}

TEST(DbscanTest, NonFinitePointsAreNoise) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<Eigen::Vector3d> points = OnLine({0.0, 0.1, 0.2});
  points.insert(points.begin() + 1, Eigen::Vector3d(nan, 0, 0));
  const DbscanResult r = Dbscan(points, Options(0.15, 2));
  EXPECT_EQ(r.labels, (std::vector<int>{0, -1, 0, 0}));
}

TEST(DbscanTest, MatchesTheDefinitionOnRandomAndLatticePoints) {
  std::mt19937_64 rng(42);
  for (int trial = 0; trial < 30; ++trial) {
    std::vector<Eigen::Vector3d> points;
    const int n = 50 + trial * 10;
    if (trial % 2 == 0) {
      // Lattice with spacing eps: many distances exactly eps or eps * sqrt(2).
      std::uniform_int_distribution<int> cell(0, 6);
      for (int i = 0; i < n; ++i) points.emplace_back(0.25 * cell(rng), 0.25 * cell(rng), 0.25 * cell(rng));
    } else {
      std::normal_distribution<double> g(0.0, 0.4);
      for (int i = 0; i < n; ++i) points.emplace_back(g(rng) + (i % 3), g(rng), 0.1 * g(rng));
    }
    const double eps = 0.25;
    for (int min_pts : {1, 3, 5}) {
      const DbscanResult r = Dbscan(points, Options(eps, min_pts));
      EXPECT_EQ(r.labels, ReferenceDbscan(points, eps, min_pts)) << "trial " << trial << " min_pts " << min_pts;
    }
  }
}

TEST(DbscanTest, DenseHoverIsOneCluster) {
  std::vector<Eigen::Vector3d> points(3000, Eigen::Vector3d(1, 2, 3));
  for (size_t i = 0; i < points.size(); ++i) points[i].x() += 1e-5 * static_cast<double>(i);
  const DbscanResult r = Dbscan(points, Options(0.2, 3));
  EXPECT_EQ(r.num_clusters, 1);
  EXPECT_EQ(r.cluster_sizes[0], 3000);
}

TEST(DbscanTest, CheckNamesTheField) {
  try {
    Options(-0.1, 3).Check();
    FAIL();
  } catch (const OptionError& e) {
    EXPECT_EQ(e.field(), "eps");
  }
  try {
    Options(0.2, 0).Check();
    FAIL();
  } catch (const OptionError& e) {
    EXPECT_EQ(e.field(), "min_pts");
  }
  EXPECT_THROW(Options(std::numeric_limits<double>::infinity(), 3).Check(), InputError);
  // EstimatorOptions names its own fields, which the CLI maps to --dbscan-eps.
  EstimatorOptions estimator;
  estimator.dbscan_eps = -1.0;
  try {
    estimator.Check();
    FAIL();
  } catch (const OptionError& e) {
    EXPECT_EQ(e.field(), "dbscan_eps");
  }
}

}  // namespace
}  // namespace yardstick
