# Synthetic inputs shared by the tests and the benchmarks: detections of a simulated flight
# (no images) and rendered views of one code. cli_runner.h is header-only (it needs the test's
# YARDSTICK_BINARY).
add_library(yardstick_testing STATIC synthetic_code_view.cc synthetic_detections.cc)
add_library(yardstick::testing ALIAS yardstick_testing)
target_link_libraries(yardstick_testing PUBLIC yardstick::estimator yardstick::core opencv_core PRIVATE opencv_imgproc)
