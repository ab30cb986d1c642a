add_executable(yardstick
  generate_command.cc
  main.cc
)
target_link_libraries(yardstick PRIVATE yardstick::core yardstick::generator CLI11::CLI11)
# The binary lands at build/yardstick, where README and scripts expect it.
set_target_properties(yardstick PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
