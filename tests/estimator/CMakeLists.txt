yardstick_add_test(estimator_test
  SOURCES
    best_estimator_test.cc
    code_centre_test.cc
    dbscan_test.cc
    detections_io_test.cc
    drone_pose_test.cc
    estimate_io_test.cc
    pnp_test.cc
    position_estimator_test.cc
    reprojection_position_test.cc
    references_test.cc
    synthetic_detections.cc
    triangulation_test.cc
  LIBS yardstick::estimator yardstick::core)
target_include_directories(estimator_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

yardstick_add_test(detector_test
  SOURCES detector_test.cc dihedral_views_test.cc
  LIBS yardstick::detector yardstick::core opencv_core opencv_imgproc)

yardstick_add_test(pattern_points_test
  SOURCES pattern_points_test.cc synthetic_code_view.cc
  LIBS yardstick::detector yardstick::core opencv_core opencv_imgproc)
target_include_directories(pattern_points_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

# The learned segmenter (cv::dnn) with the shipped model under models/; generates its images
# with `yardstick generate`.
yardstick_add_test(onnx_segmenter_test
  SOURCES onnx_segmenter_test.cc
  LIBS yardstick::detector yardstick::eval yardstick::core opencv_core opencv_imgproc opencv_imgcodecs)
add_dependencies(onnx_segmenter_test yardstick)
