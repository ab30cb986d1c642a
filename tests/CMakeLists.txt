include(GoogleTest)

# yardstick_add_test(NAME SOURCES a.cc b.cc LIBS target...)
function(yardstick_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    YARDSTICK_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    YARDSTICK_BINARY="$<TARGET_FILE:yardstick>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

set(test_dirs core generator estimator eval app)
if(YARDSTICK_BUILD_RENDERER)
  list(APPEND test_dirs renderer renderer_gl)
endif()
foreach(dir ${test_dirs})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
