// The inventory code's centre ray (estimator/code_centre.h): the homography is fitted in
// undistorted coordinates, so the centre is exact under lens distortion, where a fit in raw
// pixels is not.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "core/camera.h"
#include "core/marker_geometry.h"
#include "estimator/position/code_centre.h"

namespace yardstick {
namespace {

constexpr double kSideM = 0.2;

CameraModel DistortedCamera() {
  CameraModel camera = CameraModel::FromFieldOfView(1440, 1440, 70.0);
  camera.distortion = {-0.05, 0.01, 0.0, 0.0, 0.0};  // paper_yard's lens
  return camera;
}

// A code 1.2 m away, far off the optical axis and tilted, where distortion bends it most.
Eigen::Isometry3d CameraFromMarker() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitY()) * Eigen::AngleAxisd(-0.4, Eigen::Vector3d::UnitX()) *
                Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(0.55, 0.45, 1.2);
  return T;
}

Eigen::Vector2d ProjectMarkerPoint(const CameraModel& camera, const Eigen::Vector3d& point_marker) {
  return camera.Project(CameraFromMarker() * point_marker);
}

// The data zone and a ring of finder and timing module centres, projected exactly.
CodeDetection ExactDetection(const CameraModel& camera) {
  CodeDetection code;
  const auto zone = DataZoneInMarker(kSideM);
  for (int i = 0; i < 4; ++i) code.datazone[i] = ProjectMarkerPoint(camera, zone[i]);
  // As the reader finds them: finder corners, the timing row and column, the alignment pattern.
  std::vector<Eigen::Vector2d> modules;
  for (const auto& [c0, r0] : {std::pair{0, 0}, std::pair{22, 0}, std::pair{0, 22}}) {
    for (int c : {c0, c0 + 6}) {
      for (int r : {r0, r0 + 6}) modules.emplace_back(c, r);
    }
  }
  for (int k = 8; k <= 20; k += 2) {
    modules.emplace_back(k, 6);
    modules.emplace_back(6, k);
  }
  for (int c : {20, 24}) {
    for (int r : {20, 24}) modules.emplace_back(c, r);
  }
  for (const Eigen::Vector2d& m : modules) {
    PatternPoint p;
    p.module = m;
    p.pixel = ProjectMarkerPoint(camera, ModuleCentreInMarker(kSideM, m.x(), m.y()));
    code.pattern_points.push_back(p);
  }
  Eigen::Matrix3d raw;
  std::vector<Eigen::Vector2d> plane, image;
  for (int i = 0; i < 4; ++i) {
    plane.push_back(zone[i].head<2>());
    image.push_back(code.datazone[i]);
  }
  EXPECT_TRUE(FitHomography(plane, image, &raw));
  code.centre = (raw.col(2) / raw(2, 2)).head<2>();  // what the reader does: a raw-pixel fit
  return code;
}

Eigen::Vector2d TrueCentrePixel(const CameraModel& camera) {
  return ProjectMarkerPoint(camera, Eigen::Vector3d::Zero());
}

TEST(CodeCentreTest, FitHomographyRecoversAKnownHomographyFromFourAndFromManyPoints) {
  Eigen::Matrix3d truth;
  truth << 800.0, 40.0, 700.0, -30.0, 760.0, 650.0, 0.3, -0.2, 1.0;
  for (int n : {4, 25}) {
    std::vector<Eigen::Vector2d> plane, image;
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector2d p(std::cos(2.1 * i) * 0.3 + 0.01 * i, std::sin(1.3 * i + 0.4) * 0.25);
      plane.push_back(p);
      image.push_back((truth * p.homogeneous()).hnormalized());
    }
    Eigen::Matrix3d fitted;
    ASSERT_TRUE(FitHomography(plane, image, &fitted)) << n;
    EXPECT_LT((fitted - truth).norm() / truth.norm(), 1e-9) << n;
  }
}

TEST(CodeCentreTest, FitHomographyRefusesTooFewCollinearAndNonFinitePoints) {
  Eigen::Matrix3d h;
  const std::vector<Eigen::Vector2d> three = {{0, 0}, {1, 0}, {0, 1}};
  EXPECT_FALSE(FitHomography(three, three, &h));
  const std::vector<Eigen::Vector2d> line = {{0, 0}, {1, 1}, {2, 2}, {3, 3}, {4, 4}};
  EXPECT_FALSE(FitHomography(line, line, &h));
  std::vector<Eigen::Vector2d> square = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  std::vector<Eigen::Vector2d> bad = square;
  bad[2].x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(FitHomography(square, bad, &h));
  EXPECT_TRUE(FitHomography(square, square, &h));
}

TEST(CodeCentreTest, CentreRayIsExactUnderDistortionWhereTheRawPixelFitIsNot) {
  const CameraModel camera = DistortedCamera();
  const CodeDetection code = ExactDetection(camera);
  const Eigen::Vector2d truth = TrueCentrePixel(camera);
  ASSERT_GT((truth - Eigen::Vector2d(camera.cx, camera.cy)).norm(), 400.0);  // far off axis
  // The raw-pixel fit misses by a measurable amount here (this is why code_centre exists).
  EXPECT_GT((code.centre - truth).norm(), 0.02);
  for (KeypointSet keypoints : {KeypointSet::kQuad, KeypointSet::kDataZone, KeypointSet::kPatterns}) {
    const Eigen::Vector3d ray = CodeCentreRay(camera, code, keypoints);
    EXPECT_DOUBLE_EQ(ray.z(), 1.0);
    EXPECT_LT((camera.Project(ray) - truth).norm(), 1e-6) << static_cast<int>(keypoints);
  }
}

TEST(CodeCentreTest, CentreRayUsesThePatternPointsWithPatternKeypoints) {
  const CameraModel camera = DistortedCamera();
  CodeDetection code = ExactDetection(camera);
  // Push one data-zone point 2 px off: four points carry it fully, 4 + 30 points dilute it.
  code.datazone[3] += Eigen::Vector2d(2.0, 0.0);
  const Eigen::Vector2d truth = TrueCentrePixel(camera);
  const double zone_error = (camera.Project(CodeCentreRay(camera, code, KeypointSet::kDataZone)) - truth).norm();
  const double pattern_error = (camera.Project(CodeCentreRay(camera, code, KeypointSet::kPatterns)) - truth).norm();
  EXPECT_GT(zone_error, 0.3);
  EXPECT_LT(pattern_error, zone_error / 3.0);
}

TEST(CodeCentreTest, CentreRayFallsBackToTheDetectionsCentreWhenTheFitFails) {
  const CameraModel camera = DistortedCamera();
  CodeDetection code = ExactDetection(camera);
  code.pattern_points.clear();
  for (Eigen::Vector2d& p : code.datazone) p = Eigen::Vector2d(700.0, 700.0);  // all one point
  const Eigen::Vector3d ray = CodeCentreRay(camera, code, KeypointSet::kDataZone);
  EXPECT_LT((ray - camera.PixelToRay(code.centre)).norm(), 1e-12);
}

}  // namespace
}  // namespace yardstick
