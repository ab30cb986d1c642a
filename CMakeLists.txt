cmake_minimum_required(VERSION 3.22)
project(yardstick VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(YARDSTICK_BUILD_TESTS "Build the GoogleTest suite" ON)
option(YARDSTICK_BUILD_BENCH "Build the benchmarks in bench/" ON)
option(YARDSTICK_BUILD_RENDERER "Build the renderer (OSMesa) and `yardstick render`" ON)
# `yardstick train` runs train/train.py with Debian's python3-torch; inference (`--segmenter
# model:`) needs only OpenCV's dnn module and is built either way (docs/design/segmentation.md).
option(YARDSTICK_BUILD_TRAINING "Build `yardstick train` (needs /usr/bin/python3 with torch) and its tests" ON)
if(YARDSTICK_BUILD_TRAINING)
  set(YARDSTICK_PYTHON /usr/bin/python3 CACHE FILEPATH "Python interpreter with torch, numpy and PIL for yardstick train")
  execute_process(COMMAND ${YARDSTICK_PYTHON} -c "import torch, numpy, PIL; print(torch.__version__)"
    RESULT_VARIABLE yardstick_torch_rc OUTPUT_VARIABLE yardstick_torch_version ERROR_VARIABLE yardstick_torch_error
    OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(NOT yardstick_torch_rc EQUAL 0)
    message(FATAL_ERROR "YARDSTICK_BUILD_TRAINING is ON but '${YARDSTICK_PYTHON}' cannot import torch, numpy and PIL "
      "(${yardstick_torch_error}). Install python3-torch python3-numpy python3-pil (scripts/install-deps.sh), "
      "point YARDSTICK_PYTHON at such an interpreter, or configure with -DYARDSTICK_BUILD_TRAINING=OFF.")
  endif()
  message(STATUS "yardstick train: ${YARDSTICK_PYTHON} with torch ${yardstick_torch_version}")
endif()

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
# __FILE__ (CV_Assert, ...) relative to the source tree: the binary carries no absolute source
# path, so an installed copy is relocatable (tests/app/install_cli_test.cc checks it).
add_compile_options(-ffile-prefix-map=${PROJECT_SOURCE_DIR}/=)

# Only the OpenCV components a target needs: ${OpenCV_LIBS} would pull in highgui and libGL,
# and libGL loaded before OSMesa breaks OSMesa.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d videoio)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
pkg_check_modules(QRENCODE REQUIRED IMPORTED_TARGET libqrencode)
pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET libdeflate)
find_package(ZXing REQUIRED)
find_package(OpenImageIO REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(TBB REQUIRED)

configure_file(core/version.h.in ${CMAKE_BINARY_DIR}/generated/yardstick/version.h @ONLY)

add_subdirectory(core)
add_subdirectory(generator)
add_subdirectory(detector)
add_subdirectory(estimator)
if(YARDSTICK_BUILD_RENDERER)
  add_subdirectory(renderer)
endif()
add_subdirectory(eval)
add_subdirectory(train)
add_subdirectory(app)

# What ships beside the binary (core/data_dir.h): in the build tree as links to the sources, so
# build/yardstick finds them from any working folder; installed under PREFIX/share/yardstick.
set(yardstick_data_folders scenes models train sweeps)
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/share/yardstick)
foreach(folder ${yardstick_data_folders})
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${folder} ${CMAKE_BINARY_DIR}/share/yardstick/${folder} SYMBOLIC)
  install(DIRECTORY ${folder}/ DESTINATION share/yardstick/${folder}
    PATTERN "__pycache__" EXCLUDE PATTERN "*.pyc" EXCLUDE)
endforeach()
install(TARGETS yardstick RUNTIME DESTINATION bin)

# Synthetic inputs shared by the tests and the benchmarks.
if(YARDSTICK_BUILD_TESTS OR YARDSTICK_BUILD_BENCH)
  add_subdirectory(tests/support)
endif()
if(YARDSTICK_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
# Fuzz targets (fuzz/, docs/design/reliability.md): libFuzzer binaries in a clang build
# (scripts/fuzz.sh); with the tests, their gcc-built replay drivers as FuzzSmokeTest.* ctests.
option(YARDSTICK_BUILD_FUZZERS "Build the libFuzzer targets in fuzz/ (clang only; scripts/fuzz.sh)" OFF)
if(YARDSTICK_BUILD_FUZZERS AND NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "YARDSTICK_BUILD_FUZZERS needs clang (libFuzzer): configure with CXX=clang++ (scripts/fuzz.sh)")
endif()
if(YARDSTICK_BUILD_FUZZERS OR YARDSTICK_BUILD_TESTS)
  add_subdirectory(fuzz)
endif()
if(YARDSTICK_BUILD_BENCH)
  add_subdirectory(bench)
endif()
