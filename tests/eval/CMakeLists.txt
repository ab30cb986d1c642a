yardstick_add_test(eval_test
  SOURCES regression_check_test.cc score_test.cc segmentation_metrics_test.cc
  LIBS yardstick::eval yardstick::core yardstick::detector opencv_imgproc opencv_imgcodecs)
# The segmentation test runs `yardstick generate` and `yardstick eval segmentation`.
add_dependencies(eval_test yardstick)
