# Printed figures, not pass/fail. Synthetic inputs come from the tests' yardstick::testing.
add_executable(estimate_bench estimate_bench.cc)
target_link_libraries(estimate_bench PRIVATE yardstick::testing yardstick::estimator yardstick::core)

add_executable(pnp_accuracy_bench pnp_accuracy_bench.cc)
target_link_libraries(pnp_accuracy_bench PRIVATE yardstick::testing yardstick::estimator yardstick::core)

add_executable(front_half_bench front_half_bench.cc)
target_link_libraries(front_half_bench PRIVATE yardstick::detector yardstick::core)

add_executable(pattern_points_bench pattern_points_bench.cc)
target_link_libraries(pattern_points_bench PRIVATE yardstick::testing yardstick::detector yardstick::eval yardstick::core
  opencv_calib3d opencv_imgproc)
