# Fuzz targets for the parsers of untrusted input (docs/design/reliability.md). Each NAME_fuzzer.cc
# defines LLVMFuzzerTestOneInput; it is linked two ways:
#   YARDSTICK_BUILD_FUZZERS (clang, scripts/fuzz.sh): NAME_fuzzer, a libFuzzer binary;
#   YARDSTICK_BUILD_TESTS (any compiler): NAME_fuzz_replay with replay_main.cc, run by ctest as
#   FuzzSmokeTest.NAME over corpus/NAME/ and a few thousand deterministic mutations of it.

# LoadSweepConfig alone, without the rest of eval (which pulls in the detector): the fuzz build
# compiles only what its targets reach.
add_library(yardstick_fuzz_sweep_config STATIC ${PROJECT_SOURCE_DIR}/eval/sweep_config.cc)
target_link_libraries(yardstick_fuzz_sweep_config PUBLIC yardstick::core yardstick::estimator PRIVATE yaml-cpp)

set(yardstick_fuzz_targets payload camera_yaml detections estimate_json site_map sweep_yaml)
set(yardstick_fuzz_libs_payload yardstick::core)
set(yardstick_fuzz_libs_camera_yaml yardstick::core)
set(yardstick_fuzz_libs_detections yardstick::estimator)
set(yardstick_fuzz_libs_estimate_json yardstick::estimator)
set(yardstick_fuzz_libs_site_map yardstick::estimator)
set(yardstick_fuzz_libs_sweep_yaml yardstick_fuzz_sweep_config)
if(TARGET yardstick::renderer)
  list(APPEND yardstick_fuzz_targets scene_yaml)
  set(yardstick_fuzz_libs_scene_yaml yardstick::renderer)
endif()

foreach(target ${yardstick_fuzz_targets})
  if(YARDSTICK_BUILD_FUZZERS)
    add_executable(${target}_fuzzer ${target}_fuzzer.cc)
    target_link_libraries(${target}_fuzzer PRIVATE ${yardstick_fuzz_libs_${target}})
    target_compile_definitions(${target}_fuzzer PRIVATE YARDSTICK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    target_link_options(${target}_fuzzer PRIVATE -fsanitize=fuzzer)
  endif()
  if(YARDSTICK_BUILD_TESTS)
    add_executable(${target}_fuzz_replay ${target}_fuzzer.cc replay_main.cc)
    target_link_libraries(${target}_fuzz_replay PRIVATE ${yardstick_fuzz_libs_${target}})
    target_compile_definitions(${target}_fuzz_replay PRIVATE YARDSTICK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    add_test(NAME FuzzSmokeTest.${target}
      COMMAND ${target}_fuzz_replay ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target} 3000)
    set_tests_properties(FuzzSmokeTest.${target} PROPERTIES TIMEOUT 120
      ENVIRONMENT "YARDSTICK_DATA_DIR=${PROJECT_SOURCE_DIR}")
  endif()
endforeach()
