#include "estimator/position/dbscan.h"

#include <cmath>
#include <limits>
#include <string>

#include <nanoflann.hpp>

#include "core/error.h"
#include "core/option_error.h"

namespace yardstick {

void DbscanOptions::Check() const {
  if (!(eps >= 0.0) || !std::isfinite(eps)) {
    throw OptionError("eps", "= " + std::to_string(eps) + ": must be a finite distance >= 0 (metres)");
  }
  if (min_pts < 1) throw OptionError("min_pts", "= " + std::to_string(min_pts) + ": must be >= 1");
}

namespace {

// nanoflann's dataset adaptor over the finite points (indices map back to the input).
struct PointCloud {
  std::vector<Eigen::Vector3d> points;
  size_t kdtree_get_point_count() const { return points.size(); }
  double kdtree_get_pt(size_t i, size_t dim) const { return points[i][static_cast<int>(dim)]; }
  template <class BBox>
  bool kdtree_get_bbox(BBox&) const {
    return false;
  }
};

using KdTree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, PointCloud>, PointCloud, 3, uint32_t>;

double SquaredDistance(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double dx = a.x() - b.x(), dy = a.y() - b.y(), dz = a.z() - b.z();
  return dx * dx + dy * dy + dz * dz;
}

// A nanoflann result set that calls `visit(index)` for every point at squared distance
// <= eps^2. nanoflann keeps a point only when its distance is strictly below worstDist() and
// prunes cells the same way, so the tree is asked for a slightly larger radius and the exact
// `<=` test is made here on the point itself: the answer does not depend on the tree's
// rounding or on its `<`.
template <class Visit>
class ClosedBallResultSet {
 public:
  ClosedBallResultSet(const PointCloud& cloud, const Eigen::Vector3d& query, double eps_squared, Visit& visit)
      : cloud_(cloud),
        query_(query),
        eps_squared_(eps_squared),
        visit_(visit),
        search_radius_squared_(eps_squared * (1.0 + 1e-6) + std::numeric_limits<double>::min()) {}
  void init() {}
  void clear() {}
  size_t size() const { return 0; }
  bool full() const { return true; }
  bool addPoint(double /*tree_distance*/, uint32_t index) {
    if (SquaredDistance(cloud_.points[index], query_) <= eps_squared_) visit_(index);
    return true;
  }
  double worstDist() const { return search_radius_squared_; }

 private:
  const PointCloud& cloud_;
  const Eigen::Vector3d& query_;
  double eps_squared_;
  Visit& visit_;
  double search_radius_squared_;
};

template <class Visit>
void ForEachNeighbour(const KdTree& tree, const PointCloud& cloud, uint32_t query, double eps_squared, Visit&& visit) {
  const Eigen::Vector3d& q = cloud.points[query];
  ClosedBallResultSet<std::remove_reference_t<Visit>> results(cloud, q, eps_squared, visit);
  tree.findNeighbors(results, q.data(), nanoflann::SearchParams(32, 0.0f, false));
}

}  // namespace

DbscanResult Dbscan(const std::vector<Eigen::Vector3d>& points, const DbscanOptions& options) {
  options.Check();
  const int n = static_cast<int>(points.size());
  DbscanResult result;
  result.labels.assign(n, kDbscanNoise);
  result.core.assign(n, 0);
  if (n == 0) return result;

  PointCloud cloud;
  std::vector<int> original;  // cloud index -> input index
  cloud.points.reserve(n);
  for (int i = 0; i < n; ++i) {
    if (!points[i].allFinite()) continue;
    cloud.points.push_back(points[i]);
    original.push_back(i);
  }
  const uint32_t m = static_cast<uint32_t>(cloud.points.size());
  if (m == 0) return result;
  KdTree tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  tree.buildIndex();
  const double eps_squared = options.eps * options.eps;

  // Pass 1: core points. Neighbourhoods are not stored (a hovering drone makes them O(n) each);
  // pass 2 asks the tree again for the core points only, each once.
  std::vector<char> core(m, 0);
  for (uint32_t i = 0; i < m; ++i) {
    int count = 0;
    ForEachNeighbour(tree, cloud, i, eps_squared, [&](uint32_t) { ++count; });
    core[i] = count >= options.min_pts;
  }

  // Pass 2: scikit-learn's dbscan_inner — in index order, each unlabelled core point starts a
  // cluster that grows depth-first through core points; a point's label is set once, so a
  // border point keeps the first cluster that reached it.
  std::vector<int> labels(m, kDbscanNoise);
  std::vector<uint32_t> stack;
  int label = 0;
  for (uint32_t seed = 0; seed < m; ++seed) {
    if (labels[seed] != kDbscanNoise || !core[seed]) continue;
    labels[seed] = label;
    stack.push_back(seed);
    while (!stack.empty()) {
      const uint32_t p = stack.back();
      stack.pop_back();
      ForEachNeighbour(tree, cloud, p, eps_squared, [&](uint32_t q) {
        if (labels[q] != kDbscanNoise) return;
        labels[q] = label;
        if (core[q]) stack.push_back(q);
      });
    }
    ++label;
  }

  result.num_clusters = label;
  result.cluster_sizes.assign(label, 0);
  for (uint32_t i = 0; i < m; ++i) {
    result.labels[original[i]] = labels[i];
    result.core[original[i]] = core[i];
    if (labels[i] != kDbscanNoise) ++result.cluster_sizes[labels[i]];
  }
  return result;
}

int LargestCluster(const DbscanResult& result) {
  int best = kDbscanNoise;
  for (int c = 0; c < result.num_clusters; ++c) {
    if (best == kDbscanNoise || result.cluster_sizes[c] > result.cluster_sizes[best]) best = c;
  }
  return best;
}

}  // namespace yardstick
