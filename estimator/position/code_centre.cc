#include "estimator/position/code_centre.h"

#include <cmath>

#include <Eigen/Eigenvalues>

namespace yardstick {
namespace {

// Hartley's conditioning: centroid to the origin, mean distance sqrt(2).
Eigen::Matrix3d Conditioning(const std::vector<Eigen::Vector2d>& points) {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const Eigen::Vector2d& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  double spread = 0.0;
  for (const Eigen::Vector2d& p : points) spread += (p - mean).norm();
  spread /= static_cast<double>(points.size());
  const double s = spread > 0.0 ? std::sqrt(2.0) / spread : 1.0;
  Eigen::Matrix3d t;
  t << s, 0, -s * mean.x(), 0, s, -s * mean.y(), 0, 0, 1;
  return t;
}

}  // namespace

bool FitHomography(const std::vector<Eigen::Vector2d>& plane, const std::vector<Eigen::Vector2d>& image,
                   Eigen::Matrix3d* image_from_plane) {
  if (plane.size() < 4 || plane.size() != image.size()) return false;
  for (size_t i = 0; i < plane.size(); ++i) {
    if (!plane[i].allFinite() || !image[i].allFinite()) return false;
  }
  const Eigen::Matrix3d t_plane = Conditioning(plane), t_image = Conditioning(image);
  // Normal equations of the 2n x 9 DLT system: the 9 x 9 matrix's least eigenvector.
  Eigen::Matrix<double, 9, 9> ata = Eigen::Matrix<double, 9, 9>::Zero();
  for (size_t i = 0; i < plane.size(); ++i) {
    const Eigen::Vector3d p = t_plane * plane[i].homogeneous();
    const Eigen::Vector3d q = t_image * image[i].homogeneous();
    Eigen::Matrix<double, 9, 1> row_u, row_v;
    row_u << p, Eigen::Vector3d::Zero(), -q.x() * p;
    row_v << Eigen::Vector3d::Zero(), p, -q.y() * p;
    ata.noalias() += row_u * row_u.transpose() + row_v * row_v.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 9, 9>> solver(ata);
  if (solver.info() != Eigen::Success) return false;
  // Collinear points leave two (near) null directions: no unique homography.
  const auto& values = solver.eigenvalues();
  if (!(values(1) > 1e-12 * std::max(values(8), 1e-300))) return false;
  const Eigen::Matrix<double, 9, 1> h = solver.eigenvectors().col(0);
  Eigen::Matrix3d conditioned;
  conditioned << h(0), h(1), h(2), h(3), h(4), h(5), h(6), h(7), h(8);
  const Eigen::Matrix3d result = t_image.inverse() * conditioned * t_plane;
  if (!result.allFinite() || std::abs(result(2, 2)) < 1e-300) return false;
  *image_from_plane = result / result(2, 2);
  return true;
}

Eigen::Vector3d CodeCentreRay(const CameraModel& camera, const CodeDetection& code, KeypointSet keypoints) {
  // The data zone for quad and data zone alike: the detection's centre always came from it.
  const KeypointSet points = keypoints == KeypointSet::kPatterns ? KeypointSet::kPatterns : KeypointSet::kDataZone;
  const Correspondences c = KeypointCorrespondences(code, points, 1.0);
  std::vector<Eigen::Vector2d> plane, normalised;
  plane.reserve(c.object.size());
  normalised.reserve(c.image.size());
  for (size_t i = 0; i < c.object.size(); ++i) {
    plane.push_back(c.object[i].head<2>());
    normalised.push_back(camera.PixelToRay(c.image[i]).head<2>());
  }
  Eigen::Matrix3d image_from_marker;
  if (!FitHomography(plane, normalised, &image_from_marker)) return camera.PixelToRay(code.centre);
  // The marker origin is the symbol centre.
  const Eigen::Vector3d centre = image_from_marker.col(2);
  if (!(std::abs(centre.z()) > 0.0)) return camera.PixelToRay(code.centre);
  const Eigen::Vector3d ray = centre / centre.z();
  return ray.allFinite() ? ray : camera.PixelToRay(code.centre);
}

}  // namespace yardstick
