# Launches the Python trainer (train.py, PyTorch) for `yardstick train`.
add_library(yardstick_train trainer_launch.cc)
add_library(yardstick::train ALIAS yardstick_train)
target_link_libraries(yardstick_train PUBLIC yardstick::core)
