yardstick_add_test(generate_cli_test
  SOURCES generate_cli_test.cc
  LIBS yardstick::core opencv_core opencv_imgproc opencv_imgcodecs opencv_calib3d)

yardstick_add_test(check_cli_test
  SOURCES check_cli_test.cc
  LIBS yardstick::core)

# `yardstick train`'s usage errors, with or without YARDSTICK_BUILD_TRAINING.
yardstick_add_test(train_usage_cli_test
  SOURCES train_usage_cli_test.cc
  LIBS yardstick::core)
add_dependencies(train_usage_cli_test yardstick)

if(TARGET yardstick::renderer_gl)
  yardstick_add_test(estimate_cli_test
    SOURCES estimate_cli_test.cc
    LIBS yardstick::core)
  add_dependencies(estimate_cli_test yardstick)
endif()

# A throw inside a parallel loop reaches the CLI with its type: exit 2 for bad input, 3 otherwise.
if(TARGET yardstick::renderer_gl)
  yardstick_add_test(worker_errors_cli_test
    SOURCES worker_errors_cli_test.cc
    LIBS yardstick::core)
  add_dependencies(worker_errors_cli_test yardstick)
endif()

if(TARGET yardstick::renderer_gl)
  yardstick_add_test(sweep_cli_test
    SOURCES sweep_cli_test.cc
    LIBS yardstick::core)
  add_dependencies(sweep_cli_test yardstick)
endif()

# Seeds, frame rates and scene paths that CLI11 alone would take: exit 2 naming the flag.
if(TARGET yardstick::renderer_gl)
  yardstick_add_test(flag_checks_cli_test SOURCES flag_checks_cli_test.cc LIBS yardstick::core)
  add_dependencies(flag_checks_cli_test yardstick)
endif()

# The options-field -> flag table of the CLI, against the subcommands' --help.
yardstick_add_test(option_flags_test
  SOURCES option_flags_test.cc ${PROJECT_SOURCE_DIR}/app/option_flags.cc
  LIBS yardstick::core)
add_dependencies(option_flags_test yardstick)

# `cmake --install` into a temporary prefix; the installed binary renders and estimates from
# another working folder.
if(TARGET yardstick::renderer_gl)
  yardstick_add_test(install_cli_test
    SOURCES install_cli_test.cc
    LIBS yardstick::core)
  target_compile_definitions(install_cli_test PRIVATE YARDSTICK_BUILD_DIR="${CMAKE_BINARY_DIR}")
  add_dependencies(install_cli_test yardstick)
endif()

# Outputs never clobber: devices, FIFOs, inputs, concurrent writers, signals (issue 19).
if(TARGET yardstick::renderer_gl)
  yardstick_add_test(output_safety_cli_test
    SOURCES output_safety_cli_test.cc
    LIBS yardstick::core)
  add_dependencies(output_safety_cli_test yardstick)
endif()

# Rendered flights past codes of QR versions 2, 4 and 6: the oracle geometry check at each.
if(TARGET yardstick::renderer_gl)
  yardstick_add_test(any_version_flight_test SOURCES any_version_flight_test.cc LIBS yardstick::core)
  add_dependencies(any_version_flight_test yardstick)
endif()
