#pragma once

// Exact DBSCAN (Ester et al. 1996) with scikit-learn's conventions (docs/design/contract.md §5), on 3D points.

#include <vector>

#include <Eigen/Core>

namespace yardstick {

inline constexpr int kDbscanNoise = -1;

struct DbscanOptions {
  double eps = 0.2;  // metres; q is a neighbour of p when |p - q| <= eps
  int min_pts = 3;   // a core point has >= min_pts neighbours, itself included
  // Throws InputError naming the bad field (`--dbscan-eps`, `--dbscan-min-pts`).
  void Check() const;
};

struct DbscanResult {
  std::vector<int> labels;  // per point: cluster 0, 1, ... or kDbscanNoise
  std::vector<char> core;   // per point: 1 when a core point
  int num_clusters = 0;
  std::vector<int> cluster_sizes;  // per cluster, border points included
};

// Clusters are numbered in the order of their lowest-index core point (scikit-learn's order).
// A border point (not core, within eps of a core point) joins the first cluster that reaches
// it, i.e. the lowest-numbered cluster among its core neighbours. Neighbourhoods come from a
// k-d tree (nanoflann), O(n log n) for bounded density; "within eps" is decided by the exact
// test (dx^2 + dy^2 + dz^2 <= eps^2 in double), not by the tree's strict `<`.
// Non-finite points are noise and nobody's neighbour.
DbscanResult Dbscan(const std::vector<Eigen::Vector3d>& points, const DbscanOptions& options);

// The largest cluster's label; ties go to the first cluster found (the lowest label);
// kDbscanNoise when there is no cluster.
int LargestCluster(const DbscanResult& result);

}  // namespace yardstick
