# `yardstick train` for a few steps (Python + PyTorch; only with YARDSTICK_BUILD_TRAINING).
yardstick_add_test(train_cli_test
  SOURCES train_cli_test.cc
  LIBS yardstick::detector yardstick::core opencv_core opencv_imgcodecs)
add_dependencies(train_cli_test yardstick)

# TrainOptions::Check's fields and TrainerCommand's argv (no Python run).
yardstick_add_test(trainer_launch_test SOURCES trainer_launch_test.cc LIBS yardstick::train yardstick::core)
