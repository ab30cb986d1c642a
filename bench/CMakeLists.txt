find_package(benchmark REQUIRED)

add_executable(generate_bench generate_bench.cc)
target_link_libraries(generate_bench PRIVATE yardstick::core yardstick::generator)

set(bench_dirs estimate)
if(YARDSTICK_BUILD_RENDERER)
  list(APPEND bench_dirs render)
endif()
foreach(dir ${bench_dirs})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
