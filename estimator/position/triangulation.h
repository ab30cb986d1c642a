#pragma once

// Inventory position from the rays of many frames (paper §3.4, equations 6-8, docs/design/contract.md §5):
// every pair of rays gives the midpoint of their closest points; the estimate is the mean of
// the midpoints, plain (Base) or weighted by sin(theta) of the angle between the rays and
// normalised to sum 1 (the correction).

#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace yardstick {

struct Ray {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();      // drone position D, world
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();  // unit length, world
};

struct TriangulationOptions {
  // sin(theta)-weighted mean (true) or plain mean (false) of the pair midpoints.
  bool weighted = true;
  // Rays with sin(theta) <= this are parallel. A ray direction of unit length carries ~1e-16 of
  // rounding, so below ~1e-12 the closest points are noise; 1e-9 rad is a millionth of a pixel
  // at f = 1000 px, far below what any detection resolves, so only numerically undefined pairs go.
  double min_sin_angle = 1e-9;
  // Drone positions closer than this (metres) are the same position; 0 = exactly equal only.
  double min_baseline_m = 0.0;
  // Worker threads for the O(n^2) pair loop; 0 = all cores (core/parallel_for.h). The
  // result is byte-identical for every value (fixed blocks, reduced in a fixed order).
  int num_threads = 0;
  // Throws InputError naming the bad field.
  void Check() const;
};

struct PairMidpoint {
  bool valid = false;  // false: parallel rays or the same origin
  Eigen::Vector3d midpoint = Eigen::Vector3d::Zero();
  double sin_angle = 0.0;  // |d_a x d_b|
};

// Closest points of the two lines o_a + s d_a and o_b + t d_b (lines, not half-lines: the
// paper intersects lines), and the midpoint between them.
PairMidpoint RayPairMidpoint(const Ray& a, const Ray& b, const TriangulationOptions& options);

struct TriangulationResult {
  bool valid = false;  // false: no valid pair (all parallel / same position) or fewer than 2 rays
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  int64_t pairs_used = 0;   // valid pairs i < j
  double weight_sum = 0.0;  // sum of sin(theta) (weighted) or the pair count (plain)
};

// Over all pairs i < j. O(n^2) time, O(n) memory, no allocation per pair.
TriangulationResult TriangulateRays(const std::vector<Ray>& rays, const TriangulationOptions& options);

}  // namespace yardstick
