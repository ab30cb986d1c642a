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
# `render` needs the render pipeline (scene model + sensor model); the OSMesa backend is linked
# when renderer/gl provides it.
if(TARGET yardstick::render_pipeline)
  target_sources(yardstick PRIVATE render_command.cc)
  target_link_libraries(yardstick PRIVATE yardstick::renderer yardstick::render_pipeline)
  target_compile_definitions(yardstick PRIVATE YARDSTICK_HAVE_RENDER=1)
  if(TARGET yardstick::renderer_gl)
    target_sources(yardstick PRIVATE sweep_command.cc)
    target_link_libraries(yardstick PRIVATE yardstick::renderer_gl)
    target_compile_definitions(yardstick PRIVATE YARDSTICK_HAVE_GL=1)
  endif()
endif()
if(YARDSTICK_BUILD_TRAINING)
  target_compile_definitions(yardstick PRIVATE YARDSTICK_HAVE_TRAINING=1
    YARDSTICK_PYTHON="${YARDSTICK_PYTHON}")
endif()
# The binary lands at build/yardstick, where README and scripts expect it.
set_target_properties(yardstick PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
