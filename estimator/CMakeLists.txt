# The estimator: detections -> drone poses -> DBSCAN -> rays -> inventory positions (back half),
# and frames -> detections (front half). One file per line, sorted.
add_library(yardstick_estimator
  code_centre.cc
  dbscan.cc
  detections_io.cc
  drone_pose.cc
  estimate_io.cc
  pnp.cc
  pose_ambiguity.cc
  pose_refinement.cc
  position_estimator.cc
  ray_least_squares.cc
  reprojection_position.cc
  site_map.cc
  triangulation.cc
)
add_library(yardstick::estimator ALIAS yardstick_estimator)
find_package(Threads REQUIRED)
# Ceres (pose refinement, reprojection position): only pose_refinement.cc and
# reprojection_position.cc include its headers.
find_package(Ceres REQUIRED)
target_link_libraries(yardstick_estimator
  PUBLIC yardstick::core Eigen3::Eigen nlohmann_json::nlohmann_json opencv_core
  PRIVATE opencv_calib3d Threads::Threads Ceres::ceres)

# The front half (frames -> detections): segmenters, quad fit, decoding, keypoints, frame
# sources. Apart from the back half, which runs on a detections file alone.
add_library(yardstick_detector
  classical_segmenter.cc
  code_reader.cc
  dihedral_views.cc
  finder_patterns.cc
  frame_sources.cc
  front_half.cc
  onnx_segmenter.cc
  oracle_segmenter.cc
  pattern_points.cc
  quad_fit.cc
)
add_library(yardstick::detector ALIAS yardstick_detector)
target_link_libraries(yardstick_detector
  PUBLIC yardstick::core opencv_core
  PRIVATE opencv_imgproc opencv_imgcodecs opencv_calib3d opencv_videoio opencv_dnn TBB::tbb)
