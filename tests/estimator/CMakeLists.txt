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
    triangulation_test.cc
  LIBS yardstick::testing yardstick::estimator yardstick::core)
