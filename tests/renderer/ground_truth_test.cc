#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include "core/marker_geometry.h"
#include "renderer/ground_truth.h"
#include "renderer/scene_layout.h"
#include "renderer/trajectory.h"

namespace yardstick {
namespace {

CameraModel DistortedCamera() {
  CameraModel camera = CameraModel::FromFieldOfView(1440, 1440, 70.0);
  camera.distortion = {-0.08, 0.02, 0.001, -0.0005, 0.003};
  return camera;
}

MarkerSpec WallMarker() {
  MarkerSpec marker;
  marker.id = "I001";
  marker.side_m = 0.2;
  ObjectSpec object;
  object.size_m = {0.6, 0.8, 1.2};
  object.T_world_object.linear() = Eigen::AngleAxisd(M_PI * 0.9, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  object.T_world_object.translation() = Eigen::Vector3d(2.2, 0.3, 0.0);
  marker.T_world_marker = object.T_world_object * FaceMarkerPose(object.size_m, Face::kPlusX, {0.1, 0.25});
  return marker;
}

void ToCv(const CameraModel& camera, cv::Mat* k, cv::Mat* d) {
  *k = (cv::Mat_<double>(3, 3) << camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1);
  *d = cv::Mat(1, 5, CV_64F);
  for (int i = 0; i < 5; ++i) d->at<double>(i) = camera.distortion[i];
}

TEST(GroundTruthTest, ProjectionMatchesOpenCv) {
  const CameraModel camera = DistortedCamera();
  const MarkerSpec marker = WallMarker();
  const Pose T_world_camera = LookAtPose({-0.5, 0.2, 1.4}, {2.0, 0.3, 0.6});
  const MarkerView view = ProjectMarker(marker, T_world_camera, camera);
  ASSERT_TRUE(view.in_front);
  ASSERT_TRUE(view.facing);
  ASSERT_TRUE(view.in_image);
  const Pose T_camera_world = T_world_camera.inverse();
  std::vector<cv::Point3d> points;
  for (const auto& p : MarkerQuadInWorld(marker)) points.emplace_back(p.x(), p.y(), p.z());
  for (const auto& p : MarkerDataZoneInWorld(marker)) points.emplace_back(p.x(), p.y(), p.z());
  cv::Mat rotation, k, d;
  const Eigen::Matrix3d r = T_camera_world.linear();
  cv::Mat r_cv =
      (cv::Mat_<double>(3, 3) << r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2), r(2, 0), r(2, 1), r(2, 2));
  cv::Rodrigues(r_cv, rotation);
  const Eigen::Vector3d t = T_camera_world.translation();
  const cv::Mat translation = (cv::Mat_<double>(3, 1) << t.x(), t.y(), t.z());
  ToCv(camera, &k, &d);
  std::vector<cv::Point2d> projected;
  cv::projectPoints(points, rotation, translation, k, d, projected);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(view.quad[i].x(), projected[i].x, 1e-6);
    EXPECT_NEAR(view.quad[i].y(), projected[i].y, 1e-6);
    EXPECT_NEAR(view.datazone[i].x(), projected[4 + i].x, 1e-6);
    EXPECT_NEAR(view.datazone[i].y(), projected[4 + i].y, 1e-6);
  }
  // Quad order seen by the camera: TL is left of TR and above BL (the code is upright).
  EXPECT_LT(view.quad[0].x(), view.quad[1].x());
  EXPECT_LT(view.quad[0].y(), view.quad[3].y());
  EXPECT_GT(view.min_side_px, 40.0);
  EXPECT_NEAR(view.distance_m, (T_world_camera.translation() - marker.T_world_marker.translation()).norm(), 1e-12);
}

TEST(GroundTruthTest, SolvePnpOnTheQuadRecoversThePose) {
  const CameraModel camera = DistortedCamera();
  const MarkerSpec marker = WallMarker();
  for (const Eigen::Vector3d& position :
       {Eigen::Vector3d(-0.5, 0.2, 1.4), Eigen::Vector3d(0.4, -0.6, 1.0), Eigen::Vector3d(0.9, 0.9, 0.6)}) {
    const Pose T_world_camera = LookAtPose(position, marker.T_world_marker.translation());
    const MarkerView view = ProjectMarker(marker, T_world_camera, camera);
    ASSERT_TRUE(view.in_image);
    std::vector<cv::Point3d> object;
    for (const auto& p : QuadCornersInMarker(marker.side_m)) object.emplace_back(p.x(), p.y(), p.z());
    std::vector<cv::Point2d> image;
    for (const auto& q : view.quad) image.emplace_back(q.x(), q.y());
    cv::Mat k, d, rvec, tvec;
    ToCv(camera, &k, &d);
    ASSERT_TRUE(cv::solvePnP(object, image, k, d, rvec, tvec, false, cv::SOLVEPNP_IPPE_SQUARE));
    cv::Mat r;
    cv::Rodrigues(rvec, r);
    Eigen::Matrix3d rotation;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) rotation(i, j) = r.at<double>(i, j);
    const Eigen::Vector3d translation(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2));
    // Drone position in the marker frame is -R^T t, in the world T_world_marker * that.
    const Eigen::Vector3d drone = marker.T_world_marker * (-rotation.transpose() * translation);
    EXPECT_LT((drone - T_world_camera.translation()).norm(), 1e-3);
  }
}

TEST(GroundTruthTest, BehindAndBackFacingAndOutside) {
  const CameraModel camera = DistortedCamera();
  const MarkerSpec marker = WallMarker();  // faces roughly -x, towards the origin
  const MarkerView behind = ProjectMarker(marker, LookAtPose({-0.5, 0.2, 1.4}, {-3, 0.2, 1.0}), camera);
  EXPECT_FALSE(behind.in_front);
  EXPECT_FALSE(MayBeVisible(behind));
  const MarkerView back = ProjectMarker(marker, LookAtPose({5.0, 0.5, 1.0}, {2.0, 0.3, 0.5}), camera);
  EXPECT_FALSE(back.facing);
  EXPECT_GT(back.viewing_angle_deg, 90.0);
  const Eigen::Vector3d c = marker.T_world_marker.translation();
  const Eigen::Vector3d n = marker.T_world_marker.linear().col(2);
  const MarkerView frontal = ProjectMarker(marker, LookAtPose(c + 2.0 * n, c), camera);
  EXPECT_NEAR(frontal.viewing_angle_deg, 0.0, 1e-6);
  EXPECT_NEAR(frontal.centre.x(), camera.cx, 1e-9);
  EXPECT_NEAR(frontal.area_px, std::pow(camera.fx * 0.2 / 2.0, 2), 0.05 * std::pow(camera.fx * 0.2 / 2.0, 2));
  // Looking past the marker: in front but outside the image.
  const MarkerView aside = ProjectMarker(marker, LookAtPose(c + 2.0 * n, c + Eigen::Vector3d(0, 0, 5)), camera);
  EXPECT_TRUE(aside.in_front);
  EXPECT_FALSE(aside.in_image);
}

}  // namespace
}  // namespace yardstick
