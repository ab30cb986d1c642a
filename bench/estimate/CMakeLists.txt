# Printed figures, not pass/fail. The synthetic detections are the tests' own generator.
set(estimate_bench_support ${PROJECT_SOURCE_DIR}/tests/estimator/synthetic_detections.cc)

add_executable(estimate_bench estimate_bench.cc ${estimate_bench_support})
target_include_directories(estimate_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/estimator)
target_link_libraries(estimate_bench PRIVATE yardstick::estimator yardstick::core)

add_executable(pnp_accuracy_bench pnp_accuracy_bench.cc ${estimate_bench_support})
target_include_directories(pnp_accuracy_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/estimator)
target_link_libraries(pnp_accuracy_bench PRIVATE yardstick::estimator yardstick::core)

add_executable(front_half_bench front_half_bench.cc)
target_link_libraries(front_half_bench PRIVATE yardstick::detector yardstick::core TBB::tbb)

# Synthetic code views are the pattern-point tests' own generator.
add_executable(pattern_points_bench pattern_points_bench.cc ${PROJECT_SOURCE_DIR}/tests/estimator/synthetic_code_view.cc)
target_include_directories(pattern_points_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/estimator)
target_link_libraries(pattern_points_bench PRIVATE yardstick::detector yardstick::eval yardstick::core opencv_calib3d
  opencv_imgproc)
