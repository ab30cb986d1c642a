add_executable(yardstick
  check_command.cc
  estimate_command.cc
  eval_command.cc
  generate_command.cc
  main.cc
  option_flags.cc
  train_command.cc
)
target_link_libraries(yardstick PRIVATE
  yardstick::core yardstick::generator yardstick::detector yardstick::estimator yardstick::eval yardstick::train CLI11::CLI11)
# `render` and `sweep` need the render pipeline (scene and sensor models) and a GL backend.
if(TARGET yardstick::render_pipeline AND TARGET yardstick::renderer_gl)
  target_sources(yardstick PRIVATE render_command.cc sweep_command.cc)
  target_link_libraries(yardstick PRIVATE yardstick::renderer yardstick::render_pipeline yardstick::renderer_gl)
  target_compile_definitions(yardstick PRIVATE YARDSTICK_HAVE_RENDER=1)
endif()
if(YARDSTICK_BUILD_TRAINING)
  target_compile_definitions(yardstick PRIVATE YARDSTICK_HAVE_TRAINING=1
    YARDSTICK_PYTHON="${YARDSTICK_PYTHON}")
endif()
# The binary lands at build/yardstick, where README and scripts expect it.
set_target_properties(yardstick PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
