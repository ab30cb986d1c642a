# `yardstick train` for a few steps (Python + PyTorch; only with YARDSTICK_BUILD_TRAINING).
yardstick_add_test(train_cli_test
  SOURCES train_cli_test.cc
  LIBS yardstick::detector yardstick::core opencv_core opencv_imgcodecs)
add_dependencies(train_cli_test yardstick)
