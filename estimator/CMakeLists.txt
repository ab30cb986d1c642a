# The back half: detections -> drone poses (pose/) -> DBSCAN, rays, positions (position/).
# One file per line, sorted.
add_library(yardstick_estimator
  calibration/self_calibration.cc
  detections_io.cc
  estimate_io.cc
  estimate_stages.cc
  pose/drone_pose.cc
  pose/pnp.cc
  pose/pose_ambiguity.cc
  pose/pose_refinement.cc
  pose/reference_check.cc
  pose/rolling_shutter.cc
  pose/site_map.cc
  position/code_centre.cc
  position/dbscan.cc
  position/ray_least_squares.cc
  position/reference_prior.cc
  position/reprojection_position.cc
  position/triangulation.cc
  position_estimator.cc
)
add_library(yardstick::estimator ALIAS yardstick_estimator)
find_package(Threads REQUIRED)
# Ceres (self-calibration, pose refinement, reprojection position): only
# calibration/self_calibration.cc, pose/pose_refinement.cc and position/reprojection_position.cc
# include its headers.
find_package(Ceres REQUIRED)
target_link_libraries(yardstick_estimator
  PUBLIC yardstick::core Eigen3::Eigen nlohmann_json::nlohmann_json opencv_core
  PRIVATE opencv_calib3d Threads::Threads Ceres::ceres)
