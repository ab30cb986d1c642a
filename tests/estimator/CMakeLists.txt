yardstick_add_test(estimator_test
  SOURCES
    dbscan_test.cc
    detections_io_test.cc
    drone_pose_test.cc
    estimate_io_test.cc
    pnp_test.cc
    position_estimator_test.cc
    synthetic_detections.cc
    triangulation_test.cc
  LIBS yardstick::estimator yardstick::core)
target_include_directories(estimator_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

yardstick_add_test(detector_test
  SOURCES detector_test.cc
  LIBS yardstick::detector yardstick::core opencv_core opencv_imgproc)
