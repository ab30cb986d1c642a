include(GoogleTest)

# yardstick_add_test(NAME SOURCES a.cc b.cc LIBS target...)
function(yardstick_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    YARDSTICK_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    YARDSTICK_BINARY="$<TARGET_FILE:yardstick>")
  # NO_PRETTY_VALUES: a test name ends in the instantiation's own name (Methods/PnpTest.Name/epnp),
  # never in the printed parameter (raw bytes, addresses that change between runs).
  # Test executables live outside build/ and PREFIX/bin: they find scenes/ and models/ through
  # YARDSTICK_DATA_DIR (core/data_dir.h).
  # SKIP_REGULAR_EXPRESSION: CMake's default ("[  SKIPPED ]") also matches a suite whose
  # SetUpTestSuite failed (gtest then marks its tests skipped and exits 1), so a broken fixture
  # read as "not run"; only a deliberate skip prints the marker (YARDSTICK_SKIP in test_skip.h).
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES
    PROPERTIES TIMEOUT 600 ENVIRONMENT "YARDSTICK_DATA_DIR=${PROJECT_SOURCE_DIR}"
               SKIP_REGULAR_EXPRESSION "yardstick-skip:")
endfunction()

set(test_dirs core generator detector estimator eval app tree realdata)
if(YARDSTICK_BUILD_RENDERER)
  list(APPEND test_dirs renderer renderer_gl slurm)
endif()
if(YARDSTICK_BUILD_TRAINING)
  list(APPEND test_dirs train)
endif()
foreach(dir ${test_dirs})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
