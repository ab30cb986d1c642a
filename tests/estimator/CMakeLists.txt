yardstick_add_test(estimator_test
  SOURCES
    code_centre_test.cc
    dbscan_test.cc
    detections_io_test.cc
    drone_pose_test.cc
    estimate_io_test.cc
    estimate_stages_test.cc
    pnp_test.cc
    pose_ambiguity_test.cc
    pose_refinement_test.cc
    position_estimator_test.cc
    ray_least_squares_test.cc
    reference_check_test.cc
    reference_prior_test.cc
    reprojection_position_test.cc
    rolling_shutter_test.cc
    self_calibration_test.cc
    site_map_test.cc
    triangulation_test.cc
  LIBS yardstick::testing yardstick::estimator yardstick::core)

# ParsePnpMethodList: `--pnp LIST`, empty items skipped, bad solvers named.
yardstick_add_test(pnp_method_list_test SOURCES pnp_method_list_test.cc LIBS yardstick::estimator yardstick::core)
# EstimateSummary: the counts `estimate` prints, the schema line only when it applies.
yardstick_add_test(estimate_summary_test SOURCES estimate_summary_test.cc LIBS yardstick::estimator yardstick::core)
# Detections, estimate and site map readers: a device or FIFO is refused by name, never read.
yardstick_add_test(input_caps_test SOURCES input_caps_test.cc LIBS yardstick::estimator yardstick::core)
